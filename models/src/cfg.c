/* YAML configuration tree on top of libyaml's document loader.
 *
 * libyaml does the parsing (yaml_parser_parse); we build from its events a small tree that
 * keeps each node's line and, for maps, which keys a reader asked for, so that unknown keys can
 * be rejected after reading (a misspelt key must never fall back to a default silently).
 * Building from events, not from libyaml's document loader, lets every limit (size, nodes after
 * alias expansion, nesting, one document, no NUL, no duplicate key) be checked as the text is
 * read, with the line of the offending event. */
#include <mdl/cfg.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <yaml.h>

struct mdl_node {
    mdl_node_kind kind;
    int line, col;
    char *text;        /* scalar text */
    size_t tlen;       /* its length */
    size_t n, cap;     /* entries, allocated entries */
    char **keys;       /* map keys */
    mdl_node **items;  /* map values / sequence items */
    unsigned char *known; /* map: key asked for */
    char **asked;         /* map: every key a reader asked for, present or not */
    size_t nasked;
    const mdl_cfg *doc;
};

struct mdl_cfg {
    char *name;
    mdl_node *root;
};

static void node_free(mdl_node *n)
{
    if (!n) return;
    for (size_t i = 0; i < n->n; i++) {
        node_free(n->items[i]);
        if (n->keys) free(n->keys[i]);
    }
    free(n->items);
    free(n->keys);
    free(n->known);
    for (size_t i = 0; i < n->nasked; i++) free(n->asked[i]);
    free(n->asked);
    free(n->text);
    free(n);
}

/* Limits of the reader. A case, machine or material file is a few kB with a few hundred nodes;
 * these bounds are orders of magnitude above that and keep a hostile file (an alias bomb, deep
 * nesting, a huge file) from taking more than milliseconds and a few MB before it is refused. */
#define CFG_MAX_BYTES (16u << 20)  /* file size */
#define CFG_MAX_NODES 200000       /* nodes after alias expansion */
#define CFG_MAX_DEPTH 64           /* nesting of maps and sequences */
#define CFG_MAX_ANCHORS 4096
#define CFG_MAX_KEYS 4096          /* keys of one map (bounds the duplicate-key scan) */

typedef struct {
    char *name;
    mdl_node *node;
} anchor;

/* One open map or sequence while the events are read. */
typedef struct {
    mdl_node *node;
    char *key;    /* map: key waiting for its value */
    int key_line;
} frame;

typedef struct {
    mdl_ctx *ctx;
    const char *name;
    const unsigned char *text; /* the input, for positions given as byte offsets */
    size_t len;
    mdl_cfg *cfg;
    size_t nodes;
    anchor anchors[CFG_MAX_ANCHORS];
    size_t nanchors;
    frame stack[CFG_MAX_DEPTH + 1];
    int depth;
    int too_deep; /* an alias' copy would exceed CFG_MAX_DEPTH */
} builder;

/* 1-based line and column of byte `off` of the input. libyaml's reader errors (bad encoding,
 * control characters) give only an offset, their marks stay at 1:1. */
static void offset_pos(const builder *b, size_t off, size_t *line, size_t *col)
{
    *line = 1;
    *col = 1;
    for (size_t i = 0; i < off && i < b->len; i++) {
        if (b->text[i] == '\n') {
            (*line)++;
            *col = 1;
        } else if ((b->text[i] & 0xC0) != 0x80) {
            (*col)++;
        }
    }
}

static int syntax_error(builder *b, yaml_parser_t *p)
{
    size_t line, col;
    if (p->error == YAML_READER_ERROR) {
        offset_pos(b, p->problem_offset, &line, &col);
        if (p->problem_value != -1)
            return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%zu:%zu: YAML reader error: %s (#%X)",
                            b->name, line, col, p->problem ? p->problem : "?",
                            (unsigned)p->problem_value);
        return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%zu:%zu: YAML reader error: %s", b->name, line,
                        col, p->problem ? p->problem : "?");
    }
    if (p->error == YAML_MEMORY_ERROR)
        return MDL_FAIL(b->ctx, MDL_E_NOMEM, "%s: out of memory while parsing", b->name);
    line = p->problem_mark.line + 1;
    col = p->problem_mark.column + 1;
    if (p->problem_mark.index == 0 && p->context_mark.index > 0) {
        line = p->context_mark.line + 1;
        col = p->context_mark.column + 1;
    }
    return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%zu:%zu: YAML syntax error: %s%s%s", b->name, line,
                    col, p->problem ? p->problem : "?", p->context ? " " : "",
                    p->context ? p->context : "");
}

static mdl_node *node_new(builder *b, mdl_node_kind kind, int line, int col)
{
    if (b->nodes >= CFG_MAX_NODES) return NULL;
    mdl_node *n = calloc(1, sizeof *n);
    if (!n) return NULL;
    b->nodes++;
    n->kind = kind;
    n->line = line;
    n->col = col;
    n->doc = b->cfg;
    return n;
}

/* Append `item` (with `key` for maps, ownership passes) to `parent`. */
static int node_append(mdl_node *parent, char *key, mdl_node *item)
{
    size_t cap = parent->cap;
    if (parent->n == cap) {
        cap = cap ? 2 * cap : 4;
        mdl_node **items = realloc(parent->items, cap * sizeof *items);
        if (!items) return -1;
        parent->items = items;
        if (parent->kind == MDL_NODE_MAP) {
            char **keys = realloc(parent->keys, cap * sizeof *keys);
            if (!keys) return -1;
            parent->keys = keys;
            unsigned char *known = realloc(parent->known, cap);
            if (!known) return -1;
            parent->known = known;
        }
        parent->cap = cap;
    }
    parent->items[parent->n] = item;
    if (parent->kind == MDL_NODE_MAP) {
        parent->keys[parent->n] = key;
        parent->known[parent->n] = 0;
    }
    parent->n++;
    return 0;
}

/* Deep copy of `src` for an alias: each alias gets its own nodes because look-ups mark keys
 * known per node. Every copied node counts against CFG_MAX_NODES, so an alias bomb stops at the
 * limit instead of expanding exponentially. */
static mdl_node *node_clone(builder *b, const mdl_node *src, int level)
{
    /* the copy lands `level` containers deep: the nesting limit holds for it too, so that no
     * chain of aliases builds a tree deeper than the readers' recursion expects */
    if (src->kind != MDL_NODE_SCALAR && level >= CFG_MAX_DEPTH) {
        b->too_deep = 1;
        return NULL;
    }
    mdl_node *n = node_new(b, src->kind, src->line, src->col);
    if (!n) return NULL;
    if (src->kind == MDL_NODE_SCALAR) {
        n->text = malloc(src->tlen + 1);
        if (!n->text) goto fail;
        memcpy(n->text, src->text, src->tlen + 1);
        n->tlen = src->tlen;
        return n;
    }
    for (size_t i = 0; i < src->n; i++) {
        char *key = NULL;
        if (src->kind == MDL_NODE_MAP && !(key = strdup(src->keys[i]))) goto fail;
        mdl_node *c = node_clone(b, src->items[i], level + 1);
        if (!c || node_append(n, key, c)) {
            free(key);
            node_free(c);
            goto fail;
        }
    }
    return n;
fail:
    node_free(n);
    return NULL;
}

static int limit_error(builder *b, int line, const char *what)
{
    if (b->nodes >= CFG_MAX_NODES)
        return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d: %s: the document would hold more than %d "
                        "nodes (aliases are expanded; an alias bomb is refused here)", b->name,
                        line, what, CFG_MAX_NODES);
    return MDL_FAIL(b->ctx, MDL_E_NOMEM, "%s:%d: out of memory", b->name, line);
}

static int remember_anchor(builder *b, const yaml_char_t *name, mdl_node *n, int line)
{
    if (!name) return MDL_OK;
    /* A later anchor of the same name replaces the earlier one (YAML 1.1, 3.2.2.2). */
    for (size_t i = 0; i < b->nanchors; i++)
        if (strcmp(b->anchors[i].name, (const char *)name) == 0) {
            b->anchors[i].node = n;
            return MDL_OK;
        }
    if (b->nanchors == CFG_MAX_ANCHORS)
        return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d: more than %d anchors", b->name, line,
                        CFG_MAX_ANCHORS);
    if (!(b->anchors[b->nanchors].name = strdup((const char *)name)))
        return MDL_FAIL(b->ctx, MDL_E_NOMEM, "%s:%d: out of memory", b->name, line);
    b->anchors[b->nanchors++].node = n;
    return MDL_OK;
}

/* Place a finished node: the document root, a map key, a map value or a sequence item. */
static int place(builder *b, mdl_node *n, int line, int col)
{
    if (b->depth == 0) {
        b->cfg->root = n;
        return MDL_OK;
    }
    frame *f = &b->stack[b->depth - 1];
    if (f->node->kind == MDL_NODE_SEQ) {
        if (node_append(f->node, NULL, n)) {
            node_free(n);
            return MDL_FAIL(b->ctx, MDL_E_NOMEM, "%s:%d: out of memory", b->name, line);
        }
        return MDL_OK;
    }
    if (!f->key) {
        if (n->kind != MDL_NODE_SCALAR) {
            int code = MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d:%d: a key must be a plain name, not "
                                "a %s", b->name, line, col,
                                n->kind == MDL_NODE_MAP ? "map" : "list");
            node_free(n);
            return code;
        }
        f->key = n->text;
        f->key_line = line;
        n->text = NULL;
        /* the key lives on as text only: an anchor on it must not point at the freed node */
        for (size_t i = 0; i < b->nanchors; i++)
            if (b->anchors[i].node == n) b->anchors[i].node = NULL;
        node_free(n);
        return MDL_OK;
    }
    /* Duplicate keys are refused here, where both lines are known: a reader would see only the
     * first and report the second as unknown. CFG_MAX_KEYS bounds this scan. */
    if (f->node->n >= CFG_MAX_KEYS) {
        node_free(n);
        return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d: map of line %d holds more than %d keys",
                        b->name, f->key_line, f->node->line, CFG_MAX_KEYS);
    }
    for (size_t i = 0; i < f->node->n; i++)
        if (strcmp(f->node->keys[i], f->key) == 0) {
            int code = MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d: duplicate key '%s' (first at line "
                                "%d)", b->name, f->key_line, f->key, f->node->items[i]->line);
            node_free(n);
            return code;
        }
    if (node_append(f->node, f->key, n)) {
        node_free(n);
        return MDL_FAIL(b->ctx, MDL_E_NOMEM, "%s:%d: out of memory", b->name, line);
    }
    f->key = NULL;
    return MDL_OK;
}

static void builder_free(builder *b)
{
    for (int i = b->depth - 1; i >= 0; i--) {
        free(b->stack[i].key);
        node_free(b->stack[i].node);
    }
    b->depth = 0;
    for (size_t i = 0; i < b->nanchors; i++) free(b->anchors[i].name);
    b->nanchors = 0;
}

static int on_event(builder *b, const yaml_event_t *e, int *docs)
{
    int line = (int)e->start_mark.line + 1, col = (int)e->start_mark.column + 1;
    mdl_node *n = NULL;
    switch (e->type) {
    case YAML_DOCUMENT_START_EVENT:
        if (++*docs > 1)
            return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d: a second YAML document: a file holds "
                            "exactly one (remove the '---' and what follows, or merge them)",
                            b->name, line);
        return MDL_OK;
    case YAML_ALIAS_EVENT: {
        const char *a = (const char *)e->data.alias.anchor;
        const anchor *hit = NULL;
        for (size_t i = b->nanchors; i-- > 0;)
            if (strcmp(b->anchors[i].name, a) == 0) {
                hit = &b->anchors[i];
                break;
            }
        if (!hit)
            return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d:%d: alias '*%s' has no anchor '&%s' "
                            "before it", b->name, line, col, a, a);
        if (!hit->node)
            return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d:%d: alias '*%s' refers to a map key "
                            "(only values can be repeated)", b->name, line, col, a);
        for (int i = 0; i < b->depth; i++)
            if (b->stack[i].node == hit->node)
                return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d:%d: alias '*%s' refers to a node "
                                "that contains it", b->name, line, col, a);
        if (!(n = node_clone(b, hit->node, b->depth))) {
            if (b->too_deep)
                return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d:%d: alias '*%s' would nest deeper "
                                "than %d levels", b->name, line, col, a, CFG_MAX_DEPTH);
            char what[96];
            snprintf(what, sizeof what, "alias '*%.64s'", a);
            return limit_error(b, line, what);
        }
        n->line = line;
        n->col = col;
        return place(b, n, line, col);
    }
    case YAML_SCALAR_EVENT: {
        size_t len = e->data.scalar.length;
        if (memchr(e->data.scalar.value, '\0', len))
            return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d:%d: text '%s...' holds a NUL character "
                            "(\\0), which no key or value may contain", b->name, line, col,
                            (const char *)e->data.scalar.value);
        if (!(n = node_new(b, MDL_NODE_SCALAR, line, col))) return limit_error(b, line, "value");
        if (!(n->text = malloc(len + 1))) {
            node_free(n);
            return MDL_FAIL(b->ctx, MDL_E_NOMEM, "%s:%d: out of memory", b->name, line);
        }
        memcpy(n->text, e->data.scalar.value, len + 1);
        n->tlen = len;
        int rc = remember_anchor(b, e->data.scalar.anchor, n, line);
        if (rc) {
            node_free(n);
            return rc;
        }
        return place(b, n, line, col);
    }
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
        int map = e->type == YAML_MAPPING_START_EVENT;
        /* Refused at the first level too deep, before libyaml reads further: its scanner is
         * quadratic in the flow nesting depth. */
        if (b->depth >= CFG_MAX_DEPTH)
            return MDL_FAIL(b->ctx, MDL_E_INPUT, "%s:%d:%d: nesting deeper than %d levels",
                            b->name, line, col, CFG_MAX_DEPTH);
        if (!(n = node_new(b, map ? MDL_NODE_MAP : MDL_NODE_SEQ, line, col)))
            return limit_error(b, line, map ? "map" : "list");
        const yaml_char_t *a = map ? e->data.mapping_start.anchor : e->data.sequence_start.anchor;
        int rc = remember_anchor(b, a, n, line);
        if (rc) {
            node_free(n);
            return rc;
        }
        b->stack[b->depth++] = (frame){.node = n};
        return MDL_OK;
    }
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: {
        frame f = b->stack[--b->depth];
        free(f.key);
        return place(b, f.node, f.node->line, f.node->col);
    }
    default:
        return MDL_OK;
    }
}

static int load(mdl_ctx *ctx, const char *name, const unsigned char *text, size_t len,
                mdl_cfg **out)
{
    *out = NULL;
    mdl_cfg *cfg = calloc(1, sizeof *cfg);
    if (!cfg || !(cfg->name = strdup(name))) {
        free(cfg);
        return MDL_FAIL(ctx, MDL_E_NOMEM, "%s: out of memory", name);
    }
    builder *b = calloc(1, sizeof *b);
    yaml_parser_t parser;
    if (!b || !yaml_parser_initialize(&parser)) {
        free(b);
        mdl_cfg_close(&cfg);
        return MDL_FAIL(ctx, MDL_E_NOMEM, "%s: cannot initialise the YAML parser", name);
    }
    *b = (builder){.ctx = ctx, .name = name, .text = text, .len = len, .cfg = cfg};
    yaml_parser_set_input_string(&parser, text, len);
    int rc = MDL_OK, docs = 0, done = 0;
    while (!rc && !done) {
        yaml_event_t e;
        if (!yaml_parser_parse(&parser, &e)) {
            rc = syntax_error(b, &parser);
            break;
        }
        done = e.type == YAML_STREAM_END_EVENT;
        rc = on_event(b, &e, &docs);
        yaml_event_delete(&e);
    }
    builder_free(b);
    free(b);
    yaml_parser_delete(&parser);
    if (!rc && !cfg->root) rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:1: empty document", name);
    if (!rc && cfg->root->kind != MDL_NODE_MAP)
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: top level must be a map of keys", name,
                      cfg->root->line);
    if (rc) {
        mdl_cfg_close(&cfg);
        return rc;
    }
    *out = cfg;
    return MDL_OK;
}

int mdl_cfg_open(mdl_ctx *ctx, const char *path, mdl_cfg **out)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) return MDL_FAIL(ctx, MDL_E_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        return MDL_FAIL(ctx, MDL_E_IO, "%s: is a directory, not a file", path);
    }
    /* Read whole (bounded): reader errors are located from their byte offset in the text. */
    size_t cap = 4096, len = 0;
    unsigned char *text = malloc(cap);
    int rc = MDL_OK;
    while (text) {
        if (len == cap) {
            if (cap > CFG_MAX_BYTES) break;
            unsigned char *t = realloc(text, 2 * cap);
            if (!t) {
                free(text);
                text = NULL;
                break;
            }
            text = t;
            cap *= 2;
        }
        size_t got = fread(text + len, 1, cap - len, f);
        len += got;
        if (got == 0) break;
    }
    if (!text)
        rc = MDL_FAIL(ctx, MDL_E_NOMEM, "%s: out of memory", path);
    else if (ferror(f))
        rc = MDL_FAIL(ctx, MDL_E_IO, "%s: cannot read: %s", path, strerror(errno));
    else if (len > CFG_MAX_BYTES)
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s: larger than %u MB; a configuration file is refused "
                      "above that size", path, CFG_MAX_BYTES >> 20);
    fclose(f);
    if (!rc) rc = load(ctx, path, text, len, out);
    free(text);
    return rc;
}

int mdl_cfg_open_string(mdl_ctx *ctx, const char *name, const char *text, mdl_cfg **out)
{
    return mdl_cfg_open_mem(ctx, name, text, strlen(text), out);
}

int mdl_cfg_open_mem(mdl_ctx *ctx, const char *name, const void *data, size_t len, mdl_cfg **out)
{
    *out = NULL;
    if (len > CFG_MAX_BYTES)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: larger than %u MB; a configuration file is "
                        "refused above that size", name, CFG_MAX_BYTES >> 20);
    return load(ctx, name, data, len, out);
}

void mdl_cfg_close(mdl_cfg **cfg)
{
    if (!cfg || !*cfg) return;
    node_free((*cfg)->root);
    free((*cfg)->name);
    free(*cfg);
    *cfg = NULL;
}

mdl_node *mdl_cfg_root(const mdl_cfg *cfg) { return cfg->root; }
const char *mdl_cfg_name(const mdl_cfg *cfg) { return cfg->name; }
mdl_node_kind mdl_node_get_kind(const mdl_node *n) { return n->kind; }
int mdl_node_line(const mdl_node *n) { return n->line; }
const char *mdl_node_text(const mdl_node *n) { return n->kind == MDL_NODE_SCALAR ? n->text : NULL; }
size_t mdl_node_len(const mdl_node *n) { return n->kind == MDL_NODE_SCALAR ? 0 : n->n; }

void mdl_node_keys(const mdl_node *map, char *buf, size_t len)
{
    if (!len) return;
    buf[0] = '\0';
    for (size_t i = 0; map && map->kind == MDL_NODE_MAP && i < map->n; i++) {
        const char *k;
        mdl_node_at(map, i, &k);
        size_t used = strlen(buf);
        snprintf(buf + used, len - used, "%s%s", i ? ", " : "", k);
    }
}

mdl_node *mdl_node_at(const mdl_node *n, size_t i, const char **key)
{
    if (n->kind == MDL_NODE_SCALAR || i >= n->n) return NULL;
    if (key) *key = n->keys ? n->keys[i] : NULL;
    return n->items[i];
}

const char *mdl_node_where(const mdl_node *n, char *buf, size_t len)
{
    snprintf(buf, len, "%s:%d", n->doc->name, n->line);
    return buf;
}

static long find_key(const mdl_node *map, const char *key)
{
    if (!map || map->kind != MDL_NODE_MAP) return -1;
    for (size_t i = 0; i < map->n; i++)
        if (strcmp(map->keys[i], key) == 0) return (long)i;
    return -1;
}

/* Remember that a reader asked for `key` (for the "known keys" list of an error). A failed
 * allocation only shortens that list. */
static void note_asked(mdl_node *map, const char *key)
{
    if (!map || map->kind != MDL_NODE_MAP) return;
    for (size_t i = 0; i < map->nasked; i++)
        if (strcmp(map->asked[i], key) == 0) return;
    char **a = realloc(map->asked, (map->nasked + 1) * sizeof *a);
    if (!a) return;
    map->asked = a;
    if ((a[map->nasked] = strdup(key))) map->nasked++;
}

mdl_node *mdl_node_child(mdl_node *map, const char *key)
{
    note_asked(map, key);
    long i = find_key(map, key);
    if (i < 0) return NULL;
    map->known[i] = 1;
    return map->items[i];
}

void mdl_node_know(mdl_node *map, const char *key)
{
    (void)mdl_node_child(map, key);
}

/* Strict number syntax, checked before strtod (which also takes hex floats, "inf", "nan" and
 * leading blanks): [+-] digits [. digits] [(e|E) [+-] digits], or [+-] . digits [exponent];
 * `integer` allows only [+-] digits. The whole text must match, whatever its length. */
int mdl_text_is_decimal(const char *s, int integer)
{
    const char *p = s;
    if (*p == '+' || *p == '-') p++;
    size_t mant = 0;
    while (*p >= '0' && *p <= '9') p++, mant++;
    if (integer) return mant > 0 && *p == '\0';
    if (*p == '.') {
        p++;
        while (*p >= '0' && *p <= '9') p++, mant++;
    }
    if (mant == 0) return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        size_t ex = 0;
        while (*p >= '0' && *p <= '9') p++, ex++;
        if (ex == 0) return 0;
    }
    return *p == '\0';
}

/* C's spellings of infinity and NaN, for a message that says why they are refused (YAML's
 * .inf and .nan are "not a number" like any other text). */
static int non_finite(const char *s)
{
    if (*s == '+' || *s == '-') s++;
    return strcasecmp(s, "inf") == 0 || strcasecmp(s, "infinity") == 0 ||
           strcasecmp(s, "nan") == 0;
}

int mdl_node_as_double(mdl_ctx *ctx, const mdl_node *n, const char *what, double *out)
{
    if (n->kind != MDL_NODE_SCALAR)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s: expected a number, got a %s", n->doc->name,
                        n->line, what, n->kind == MDL_NODE_MAP ? "map" : "list");
    if (!mdl_text_is_decimal(n->text, 0)) {
        if (non_finite(n->text))
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = '%s': must be finite (NaN/inf "
                            "refused)", n->doc->name, n->line, what, n->text);
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = '%s': not a number (decimal digits, "
                        "optional '.' and exponent; no hex, no units)", n->doc->name, n->line,
                        what, n->text);
    }
    errno = 0;
    double v = strtod(n->text, NULL);
    if (errno == ERANGE || !isfinite(v))
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = '%s': out of the range of a double",
                        n->doc->name, n->line, what, n->text);
    *out = v;
    return MDL_OK;
}

static int map_only(mdl_ctx *ctx, const mdl_node *map, const char *key)
{
    if (map->kind == MDL_NODE_MAP) return MDL_OK;
    return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: expected a map holding '%s'", map->doc->name,
                    map->line, key);
}

int mdl_node_get_double(mdl_ctx *ctx, mdl_node *map, const char *key, double def, double lo,
                        double hi, double *out)
{
    int rc = map_only(ctx, map, key);
    if (rc) return rc;
    mdl_node *n = mdl_node_child(map, key);
    if (!n) {
        if (isnan(def))
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: required key '%s' is missing",
                            map->doc->name, map->line, key);
        *out = def;
        return MDL_OK;
    }
    double v;
    rc = mdl_node_as_double(ctx, n, key, &v);
    if (rc) return rc;
    if (v < lo || v > hi)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = %g: must be in [%g, %g]", n->doc->name,
                        n->line, key, v, lo, hi);
    *out = v;
    return MDL_OK;
}

int mdl_node_get_int(mdl_ctx *ctx, mdl_node *map, const char *key, long def, int required,
                     long lo, long hi, long *out)
{
    int rc = map_only(ctx, map, key);
    if (rc) return rc;
    mdl_node *n = mdl_node_child(map, key);
    if (!n) {
        if (required)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: required key '%s' is missing",
                            map->doc->name, map->line, key);
        *out = def;
        return MDL_OK;
    }
    if (n->kind != MDL_NODE_SCALAR)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s: expected an integer", n->doc->name,
                        n->line, key);
    errno = 0;
    long v = mdl_text_is_decimal(n->text, 1) ? strtol(n->text, NULL, 10) : 0;
    if (!mdl_text_is_decimal(n->text, 1) || errno == ERANGE)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = '%s': not an integer%s", n->doc->name,
                        n->line, key, n->text, errno == ERANGE ? " in range" : "");
    if (v < lo || v > hi)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = %ld: must be in [%ld, %ld]", n->doc->name,
                        n->line, key, v, lo, hi);
    *out = v;
    return MDL_OK;
}

int mdl_node_get_string(mdl_ctx *ctx, mdl_node *map, const char *key, const char *def,
                        const char **out)
{
    int rc = map_only(ctx, map, key);
    if (rc) return rc;
    mdl_node *n = mdl_node_child(map, key);
    if (!n) {
        if (!def)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: required key '%s' is missing",
                            map->doc->name, map->line, key);
        *out = def;
        return MDL_OK;
    }
    if (n->kind != MDL_NODE_SCALAR)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s: expected a string", n->doc->name, n->line,
                        key);
    *out = n->text;
    return MDL_OK;
}

int mdl_node_get_bool(mdl_ctx *ctx, mdl_node *map, const char *key, int def, int *out)
{
    const char *s;
    int rc = mdl_node_get_string(ctx, map, key, def ? "true" : "false", &s);
    if (rc) return rc;
    static const char *yes[] = {"true", "yes", "on", "1"}, *no[] = {"false", "no", "off", "0"};
    for (int i = 0; i < 4; i++) {
        if (strcasecmp(s, yes[i]) == 0) { *out = 1; return MDL_OK; }
        if (strcasecmp(s, no[i]) == 0) { *out = 0; return MDL_OK; }
    }
    mdl_node *n = mdl_node_child(map, key);
    return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = '%s': expected true or false", n->doc->name,
                    n->line, key, s);
}

int mdl_node_get_vec(mdl_ctx *ctx, mdl_node *map, const char *key, size_t n, int required,
                     double *out)
{
    int rc = map_only(ctx, map, key);
    if (rc) return rc;
    mdl_node *v = mdl_node_child(map, key);
    if (!v) {
        if (required)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: required key '%s' is missing",
                            map->doc->name, map->line, key);
        return MDL_OK;
    }
    if (v->kind != MDL_NODE_SEQ || v->n != n)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s: expected a list of %zu numbers",
                        v->doc->name, v->line, key, n);
    for (size_t i = 0; i < n; i++) {
        rc = mdl_node_as_double(ctx, v->items[i], key, &out[i]);
        if (rc) return rc;
    }
    return MDL_OK;
}

int mdl_node_check_known(mdl_ctx *ctx, const mdl_node *map, const char *section)
{
    if (map->kind != MDL_NODE_MAP) return MDL_OK;
    for (size_t i = 0; i < map->n; i++) {
        if (map->known[i]) continue;
        char known[512] = "";
        size_t len = 0;
        for (size_t j = 0; j < map->nasked && len < sizeof known - 64; j++)
            len += (size_t)snprintf(known + len, sizeof known - len, "%s%s", len ? ", " : "",
                                    map->asked[j]);
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: unknown key '%s'%s%s%s (known: %s)",
                        map->doc->name, map->items[i]->line, map->keys[i],
                        *section ? " in '" : "", section, *section ? "'" : "",
                        len ? known : "none");
    }
    return MDL_OK;
}
