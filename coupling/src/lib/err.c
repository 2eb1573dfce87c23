/* Errors of the coupling library (docs/style.md §3): status names and the one failure record
 * (err.h) every object of the library uses. */
#include <stdarg.h>
#include <stdio.h>

#include "err.h"

const char *cpl_strerror(int code)
{
    switch (code) {
    case CPL_OK: return "success";
    case CPL_E_INPUT: return "bad input";
    case CPL_E_NOMEM: return "out of memory";
    case CPL_E_IO: return "input/output error";
    case CPL_E_UNSTABLE: return "numerically unstable";
    case CPL_E_NOCONV: return "no convergence";
    case CPL_E_INTERNAL: return "internal error";
    default: return code > 0 ? "normal outcome" : "unknown error";
    }
}

int cpl_fail(cpl_err *e, int code, const char *func, const char *fmt, ...)
{
    if (!e) return code;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
    if (e->fn) e->fn(code, func, e->msg, e->user);
    return code;
}

void cpl_err_set_handler(cpl_err *e, cpl_err_handler fn, void *user)
{
    e->fn = fn;
    e->user = user;
}

void cpl_err_inherit(cpl_err *e, const cpl_err *from)
{
    e->fn = from ? from->fn : NULL;
    e->user = from ? from->user : NULL;
}

void cpl_err_copy(const cpl_err *e, char *buf, size_t size)
{
    if (buf && size) snprintf(buf, size, "%s", e->msg);
}
