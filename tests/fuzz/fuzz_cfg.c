/* Fuzz harness: the YAML configuration reader (mdl/cfg.h) and its typed look-ups on every
 * node of whatever it accepts. */
#include <mdl/cfg.h>

#include "fuzz_common.h"

static void walk(mdl_ctx *ctx, mdl_node *n, int depth)
{
    size_t len = mdl_node_len(n);
    for (size_t i = 0; i < len; i++) {
        const char *key = NULL;
        mdl_node *c = mdl_node_at(n, i, &key);
        if (!c) continue;
        if (key) {
            double d;
            long l;
            const char *s;
            int b;
            double v3[3];
            mdl_node_get_double(ctx, n, key, 0, -1e300, 1e300, &d);
            mdl_node_get_int(ctx, n, key, 0, 0, -1000000, 1000000, &l);
            mdl_node_get_string(ctx, n, key, "", &s);
            mdl_node_get_bool(ctx, n, key, 0, &b);
            mdl_node_get_vec(ctx, n, key, 3, 0, v3);
        } else {
            double d;
            mdl_node_as_double(ctx, c, "item", &d);
        }
        char where[256];
        mdl_node_where(c, where, sizeof where);
        walk(ctx, c, depth + 1);
    }
    mdl_node_check_known(ctx, n, "");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 0;
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open_mem(ctx, "fuzz.yaml", data, size, &cfg);
    fuzz_note(rc, mdl_ctx_errmsg(ctx));
    if (rc == MDL_OK) {
        walk(ctx, mdl_cfg_root(cfg), 0);
        mdl_cfg_close(&cfg);
    }
    mdl_ctx_free(&ctx);
    return 0;
}
