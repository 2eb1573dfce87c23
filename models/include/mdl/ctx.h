/* mdl/ctx.h: the models library's context: last error and error handler (docs/style.md §1, §3). */
#ifndef ELEVSIM_MDL_CTX_H
#define ELEVSIM_MDL_CTX_H

#include <mdl/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mdl_ctx mdl_ctx;

/* Create a context; *out owns what it allocates. MDL_OK or MDL_E_NOMEM. */
int mdl_ctx_create(mdl_ctx **out);
/* Free a context (NULL-safe); sets *ctx = NULL. */
void mdl_ctx_free(mdl_ctx **ctx);
/* Install a handler called on every failure (NULL: store only). */
int mdl_ctx_set_err_handler(mdl_ctx *ctx, mdl_err_handler fn, void *user);
/* The message of the last failure ("" if none). Owned by ctx, valid until the next failure. */
const char *mdl_ctx_errmsg(const mdl_ctx *ctx);
/* Record a failure: store the message, call the handler, return code (for `return mdl_fail(...)`). */
int mdl_fail(mdl_ctx *ctx, int code, const char *func, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define MDL_FAIL(ctx, code, ...) mdl_fail((ctx), (code), __func__, __VA_ARGS__)

#ifdef __cplusplus
}
#endif
#endif
