/* mdl/cfg.h: configuration files (YAML, parsed by libyaml) as a tree of nodes that remember
 * their file and line, with typed, range-checked look-ups. Every case, machine and material
 * file of elevsim is read through this (docs/case-format.md).
 *
 * Keys carry their SI unit in the name (`takeup_force_N`). A map's look-ups record which keys
 * the reader knows; mdl_node_check_known() then rejects any other key with file, line and the
 * list of known keys, so a misspelt key is never silently ignored. */
#ifndef ELEVSIM_MDL_CFG_H
#define ELEVSIM_MDL_CFG_H

#include <stddef.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mdl_cfg mdl_cfg;   /* a loaded document; owns all its nodes */
typedef struct mdl_node mdl_node; /* a node, borrowed from its mdl_cfg */

typedef enum { MDL_NODE_SCALAR, MDL_NODE_MAP, MDL_NODE_SEQ } mdl_node_kind;

/* Parse the YAML file at path. Syntax errors give MDL_E_INPUT naming file, line, column.
 * The reader is bounded (docs/case-format.md, "Limits of the readers"): at most 16 MB, 200 000
 * nodes after alias expansion, 64 levels of nesting, one document, no NUL in a string, no
 * duplicate key; a directory is refused as such. */
int mdl_cfg_open(mdl_ctx *ctx, const char *path, mdl_cfg **out);
/* Parse YAML text; `name` stands for the file name in messages. */
int mdl_cfg_open_string(mdl_ctx *ctx, const char *name, const char *text, mdl_cfg **out);
/* Parse `len` bytes of YAML (may hold NUL bytes, which are refused with their position). */
int mdl_cfg_open_mem(mdl_ctx *ctx, const char *name, const void *data, size_t len,
                     mdl_cfg **out);
/* Free the document and all its nodes (NULL-safe). */
void mdl_cfg_close(mdl_cfg **cfg);
/* Root node (a map, for elevsim files). */
mdl_node *mdl_cfg_root(const mdl_cfg *cfg);
/* File name given at open. */
const char *mdl_cfg_name(const mdl_cfg *cfg);

mdl_node_kind mdl_node_get_kind(const mdl_node *n);
/* 1-based source line (and column) of the node. */
int mdl_node_line(const mdl_node *n);
/* Scalar text (NULL for maps and sequences). */
const char *mdl_node_text(const mdl_node *n);
/* Number of entries of a map or sequence (0 for a scalar). */
size_t mdl_node_len(const mdl_node *n);
/* i-th entry of a sequence or map value; for maps, *key (if key) gets the key. */
mdl_node *mdl_node_at(const mdl_node *n, size_t i, const char **key);
/* "file:line" of a node, for messages; written into buf, returned. */
const char *mdl_node_where(const mdl_node *n, char *buf, size_t len);

/* Child of a map by key, or NULL when absent; records the key as known. */
mdl_node *mdl_node_child(mdl_node *map, const char *key);
/* Declare a key known without reading it (for keys read elsewhere). */
void mdl_node_know(mdl_node *map, const char *key);

/* Typed look-ups in a map. A missing key takes `def`; pass MDL_REQUIRED (NaN) to make it
 * required. Values must be finite and in [lo, hi]; the message names file, line, key, value and
 * the range. NaN/inf in a file is always an error. */
#define MDL_REQUIRED (__builtin_nan(""))
int mdl_node_get_double(mdl_ctx *ctx, mdl_node *map, const char *key, double def, double lo,
                        double hi, double *out);
int mdl_node_get_int(mdl_ctx *ctx, mdl_node *map, const char *key, long def_or_required,
                     int required, long lo, long hi, long *out);
/* Strings: def NULL means required. *out borrows from the document. */
int mdl_node_get_string(mdl_ctx *ctx, mdl_node *map, const char *key, const char *def,
                        const char **out);
/* Booleans: true/false/yes/no/on/off. */
int mdl_node_get_bool(mdl_ctx *ctx, mdl_node *map, const char *key, int def, int *out);
/* A sequence of exactly n numbers, e.g. `position_m: [0, 0, 1.6]`. required: no default. */
int mdl_node_get_vec(mdl_ctx *ctx, mdl_node *map, const char *key, size_t n, int required,
                     double *out);
/* 1 when the whole of s is a decimal number: [+-] digits [. digits] [(e|E) [+-] digits] (the
 * mantissa may start with '.'); integer: [+-] digits only. No hex, inf, nan or blanks: the
 * syntax every elevsim reader accepts for numbers. */
int mdl_text_is_decimal(const char *s, int integer);
/* Parse a scalar node as a finite double (error names file, line, `what`). */
int mdl_node_as_double(mdl_ctx *ctx, const mdl_node *n, const char *what, double *out);

/* The keys of `map` as "a, b, c" into buf (cut at len; "" for NULL or a non-map), for a
 * message that lists the known names. */
void mdl_node_keys(const mdl_node *map, char *buf, size_t len);

/* Reject the first key of `map` that no look-up asked for: MDL_E_INPUT with file, line, key and
 * the known keys. `section` names the map in the message ("" for the top level). */
int mdl_node_check_known(mdl_ctx *ctx, const mdl_node *map, const char *section);

#ifdef __cplusplus
}
#endif
#endif
