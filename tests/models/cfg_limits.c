/* Configuration reader limits: hostile YAML (alias bomb, deep nesting, several documents, hex
 * floats, NUL in strings, duplicate keys, a directory, bad bytes) is refused quickly, with file,
 * line and cause; long decimal numbers are read exactly. */
#include <mdl/cfg.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* Open `text` as a document, expect MDL_E_INPUT and `msg` in the message. */
static void refused(mdl_ctx *ctx, const char *name, const char *text, const char *msg)
{
    mdl_cfg *cfg = NULL;
    EXPECT_CODE(mdl_cfg_open_string(ctx, name, text, &cfg), MDL_E_INPUT, name);
    EXPECT_HAS(mdl_ctx_errmsg(ctx), msg, name);
    EXPECT_TRUE(cfg == NULL, "nothing returned on refusal");
}

int main(void)
{
    mdl_ctx *ctx;
    mdl_ctx_create(&ctx);
    mdl_cfg *cfg = NULL;

    /* Alias bomb: nine levels of nine aliases (9^9 nodes expanded) in about 360 bytes. */
    char bomb[1024];
    size_t len = (size_t)snprintf(bomb, sizeof bomb, "l0: &l0 [x, x, x, x, x, x, x, x, x]\n");
    for (int i = 1; i < 9; i++) {
        len += (size_t)snprintf(bomb + len, sizeof bomb - len, "l%d: &l%d [", i, i);
        for (int j = 0; j < 9; j++)
            len += (size_t)snprintf(bomb + len, sizeof bomb - len, "*l%d%s", i - 1,
                                    j < 8 ? ", " : "]\n");
    }
    double t0 = now_s();
    refused(ctx, "bomb.yaml", bomb, "bomb.yaml:");
    double dt = now_s() - t0;
    printf("alias bomb (%zu bytes) refused in %.1f ms: %s\n", len, 1e3 * dt, mdl_ctx_errmsg(ctx));
    EXPECT_HAS(mdl_ctx_errmsg(ctx), "more than 200000 nodes", "bomb: the cause");
    EXPECT_HAS(mdl_ctx_errmsg(ctx), "alias '*l", "bomb: the alias");
    EXPECT_TRUE(dt < 10.0, "bomb refused in seconds at most (44 ms plain, ~1 s under valgrind)");

    /* A few aliases within the limit are expanded; each copy has its own known-key marks. */
    EXPECT_CODE(mdl_cfg_open_string(ctx, "ok.yaml", "a: &m {x_m: 1}\nb: *m\n", &cfg), MDL_OK,
                "small alias");
    mdl_node *b = mdl_node_child(mdl_cfg_root(cfg), "b");
    double x = 0;
    EXPECT_TRUE(b && mdl_node_get_double(ctx, b, "x_m", 0, 0, 9, &x) == MDL_OK && x == 1,
                "alias value read");
    EXPECT_TRUE(mdl_node_line(b) == 2, "alias node carries the alias' line");
    mdl_cfg_close(&cfg);
    refused(ctx, "rec.yaml", "a: &r [1, *r]\n", "rec.yaml:1:11: alias '*r' refers to a node that "
                                               "contains it");
    /* aliases that stack nesting: each copy lands deeper, so the nesting limit holds for them */
    {
        char t[4096];
        size_t n = (size_t)snprintf(t, sizeof t, "a: &a ");
        for (int i = 0; i < 40; i++) n += (size_t)snprintf(t + n, sizeof t - n, "[");
        for (int i = 0; i < 40; i++) n += (size_t)snprintf(t + n, sizeof t - n, "]");
        n += (size_t)snprintf(t + n, sizeof t - n, "\nb: ");
        for (int i = 0; i < 30; i++) n += (size_t)snprintf(t + n, sizeof t - n, "[");
        n += (size_t)snprintf(t + n, sizeof t - n, "*a");
        for (int i = 0; i < 30; i++) n += (size_t)snprintf(t + n, sizeof t - n, "]");
        snprintf(t + n, sizeof t - n, "\n");
        refused(ctx, "stack.yaml", t, "stack.yaml:2:34: alias '*a' would nest deeper than 64 "
                                      "levels");
    }
    /* an anchor on a key (found by fuzzing: the alias used the freed key node) */
    refused(ctx, "keyanchor.yaml", "a: &r [&r a: [1, *r]]\n", "keyanchor.yaml:1:18: alias '*r' "
                                                            "refers to a map key");
    refused(ctx, "undef.yaml", "a: 1\nb: *nope\n", "undef.yaml:2:4: alias '*nope' has no anchor");

    /* Deep flow nesting: refused at level 65, before libyaml's quadratic scan of the rest. */
    size_t deep = 100000;
    char *d = malloc(deep + 8);
    memcpy(d, "a: ", 3);
    memset(d + 3, '[', deep);
    d[3 + deep] = '\0';
    t0 = now_s();
    refused(ctx, "deep.yaml", d, "deep.yaml:1:");
    dt = now_s() - t0;
    printf("100000 '[' refused in %.1f ms: %s\n", 1e3 * dt, mdl_ctx_errmsg(ctx));
    EXPECT_HAS(mdl_ctx_errmsg(ctx), "nesting deeper than 64 levels", "deep: the cause");
    EXPECT_TRUE(dt < 10.0, "deep nesting refused in seconds at most (1 ms plain)");
    free(d);

    /* Exactly one document. */
    refused(ctx, "two.yaml", "a: 1\n---\nb: 2\n", "two.yaml:2: a second YAML document");
    EXPECT_CODE(mdl_cfg_open_string(ctx, "one.yaml", "---\na: 1\n...\n", &cfg), MDL_OK,
                "one explicit document");
    mdl_cfg_close(&cfg);

    /* Duplicate keys are named as duplicates, with both lines. */
    refused(ctx, "dup.yaml", "a: 1\nb:\n  c: 1\n  c: 2\n", "dup.yaml:4: duplicate key 'c' (first "
                                                          "at line 3)");

    /* NUL inside a string (YAML escape \0) and as a raw byte. */
    refused(ctx, "nul.yaml", "a: 1\nname: \"clo\\0ud\"\n", "nul.yaml:2:7: text 'clo...' holds a "
                                                          "NUL character");
    EXPECT_CODE(mdl_cfg_open_mem(ctx, "raw.yaml", "a: 1\nb: x\0y\n", 12, &cfg), MDL_E_INPUT,
                "raw NUL");
    EXPECT_HAS(mdl_ctx_errmsg(ctx), "raw.yaml:2:5: YAML reader error: control characters are not "
               "allowed", "raw NUL located from its offset");

    /* Strict decimal numbers. */
    const char *nums = "hex: 0x1p-10\nhexi: 0x10\nblank: ' 1'\nunit: 2mm\nexp: 1e\ndot: .\n"
                       "huge: 1e400\ntiny: 1e-400\nint_hex: 0x10\nint_plus: +12\nint_dot: 3.0\n"
                       "long: 0.2";
    char text[1024];
    snprintf(text, sizeof text, "%s%0130de-1\nlong_bad: 0.02%0130dabc\n", nums, 0, 0);
    EXPECT_CODE(mdl_cfg_open_string(ctx, "num.yaml", text, &cfg), MDL_OK, "numbers parse");
    mdl_node *r = mdl_cfg_root(cfg);
    static const struct { const char *key, *msg; } bad[] = {
        {"hex", "num.yaml:1: hex = '0x1p-10': not a number"},
        {"hexi", "num.yaml:2: hexi = '0x10': not a number"},
        {"blank", "num.yaml:3: blank = ' 1': not a number"},
        {"unit", "num.yaml:4: unit = '2mm': not a number"},
        {"exp", "num.yaml:5: exp = '1e': not a number"},
        {"dot", "num.yaml:6: dot = '.': not a number"},
        {"huge", "num.yaml:7: huge = '1e400': out of the range"},
        {"tiny", "num.yaml:8: tiny = '1e-400': out of the range"},
        {"long_bad", "num.yaml:13: long_bad = '0.02000"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        EXPECT_CODE(mdl_node_get_double(ctx, r, bad[i].key, 0, -1e300, 1e300, &x), MDL_E_INPUT,
                    bad[i].key);
        EXPECT_HAS(mdl_ctx_errmsg(ctx), bad[i].msg, bad[i].key);
    }
    EXPECT_CODE(mdl_node_get_double(ctx, r, "long", 0, -1, 1, &x), MDL_OK, "long number");
    EXPECT_TRUE(x == 0.02, "0.2 + 130 zeros + e-1 is read as exactly 0.02");
    long iv = 0;
    EXPECT_CODE(mdl_node_get_int(ctx, r, "int_hex", 0, 1, -100, 100, &iv), MDL_E_INPUT, "int hex");
    EXPECT_HAS(mdl_ctx_errmsg(ctx), "num.yaml:9: int_hex = '0x10': not an integer", "int hex");
    EXPECT_CODE(mdl_node_get_int(ctx, r, "int_dot", 0, 1, -100, 100, &iv), MDL_E_INPUT, "int dot");
    EXPECT_CODE(mdl_node_get_int(ctx, r, "int_plus", 0, 1, -100, 100, &iv), MDL_OK, "int +12");
    EXPECT_TRUE(iv == 12, "+12");
    mdl_cfg_close(&cfg);

    /* A directory is named as one. */
    EXPECT_CODE(mdl_cfg_open(ctx, ".", &cfg), MDL_E_IO, "directory");
    EXPECT_HAS(mdl_ctx_errmsg(ctx), ".: is a directory", "directory msg");

    /* Non-scalar keys and an empty file. */
    refused(ctx, "key.yaml", "a: 1\n[x]: 2\n", "key.yaml:2:1: a key must be a plain name");
    refused(ctx, "empty.yaml", "", "empty.yaml:1: empty document");
    refused(ctx, "scalar.yaml", "just text\n", "scalar.yaml:1: top level must be a map");

    mdl_ctx_free(&ctx);
    return check_summary();
}
