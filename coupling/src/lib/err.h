/* err.h: the coupling library's error record (docs/style.md §3), private to coupling/src/lib.
 * Every object of the library (cpl_sim, cpl_discharge, cpl_filling, cpl_geom_out) holds one: the
 * last failure's message and the optional handler its owner installed. Failures are recorded by
 * cpl_fail alone, through CPL_FAIL, which adds the function's name. */
#ifndef ELEVSIM_CPL_ERR_H
#define ELEVSIM_CPL_ERR_H

#include <stddef.h>

#include <cpl/status.h>

typedef struct {
    char msg[1024];
    cpl_err_handler fn; /* NULL: store only */
    void *user;
} cpl_err;

/* Store the message, call the handler, return code (for `return CPL_FAIL(...)`). */
int cpl_fail(cpl_err *e, int code, const char *func, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define CPL_FAIL(e, code, ...) cpl_fail((e), (code), __func__, __VA_ARGS__)

/* Install a handler (NULL: store only). */
void cpl_err_set_handler(cpl_err *e, cpl_err_handler fn, void *user);
/* A record that reports to the same handler as from (an observer created from a sim). */
void cpl_err_inherit(cpl_err *e, const cpl_err *from);
/* Copy the message into buf (a caller's buffer of the public interface), if buf is not NULL. */
void cpl_err_copy(const cpl_err *e, char *buf, size_t size);

/* The record of a sim, for the observers made from it (defined in sim.c). */
struct cpl_sim;
cpl_err *cpl_sim_err_(struct cpl_sim *sim);

#endif
