/* Errors of the drive library (docs/style.md §3): status names (as gsl_strerror), the failure
 * record every file of the library calls (drive_fail, through DRIVE_FAIL) and the context's
 * message and handler. Kept apart from ctx.c so that the solver files call down into this
 * module, never back into the context's lifecycle. */
#include <drive/status.h>

#include <stdarg.h>
#include <stdio.h>

#include "drive_impl.h"

const char *drive_strerror(int code)
{
    switch (code) {
    case DRIVE_OK: return "success";
    case DRIVE_E_INPUT: return "bad input";
    case DRIVE_E_NOMEM: return "out of memory";
    case DRIVE_E_IO: return "input/output error";
    case DRIVE_E_UNSTABLE: return "numerically unstable";
    case DRIVE_E_NOCONV: return "solver did not converge";
    case DRIVE_E_INTERNAL: return "internal error";
    default: return code > 0 ? "normal outcome" : "unknown error";
    }
}

int drive_fail(drive_ctx *ctx, int code, const char *func, const char *fmt, ...)
{
    if (!ctx) return code;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx->errmsg, sizeof ctx->errmsg, fmt, ap);
    va_end(ap);
    if (ctx->err_fn) ctx->err_fn(code, func, ctx->errmsg, ctx->err_user);
    return code;
}

int drive_ctx_set_err_handler(drive_ctx *ctx, drive_err_handler fn, void *user)
{
    ctx->err_fn = fn;
    ctx->err_user = user;
    return DRIVE_OK;
}

const char *drive_ctx_errmsg(const drive_ctx *ctx) { return ctx ? ctx->errmsg : ""; }
