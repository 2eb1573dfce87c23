/* Errors of the dem library (docs/style.md §3): status names, the failure record every file of
 * the library calls (dem_fail, through DEM_FAIL) and the context's message and handler. Kept
 * apart from ctx.c so that the solver files call down into this module, never back into the
 * context's lifecycle. */
#include <dem/ctx.h>

#include <stdarg.h>
#include <stdio.h>

#include "dem_impl.h"

const char *dem_strerror(int code)
{
    switch (code) {
    case DEM_OK: return "success";
    case DEM_E_INPUT: return "bad input";
    case DEM_E_NOMEM: return "out of memory";
    case DEM_E_IO: return "input/output error";
    case DEM_E_UNSTABLE: return "numerically unstable";
    case DEM_E_NOCONV: return "no convergence";
    case DEM_E_INTERNAL: return "internal error";
    default: return code > 0 ? "normal outcome" : "unknown error";
    }
}

int dem_fail(dem_ctx *ctx, int code, const char *func, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->msg, sizeof ctx->msg, fmt, ap);
    va_end(ap);
    if (ctx->handler) ctx->handler(code, func, ctx->msg, ctx->handler_user);
    return code;
}

int dem_ctx_set_err_handler(dem_ctx *ctx, dem_err_handler fn, void *user)
{
    ctx->handler = fn;
    ctx->handler_user = user;
    return DEM_OK;
}

const char *dem_ctx_errmsg(const dem_ctx *ctx) { return ctx->msg; }
