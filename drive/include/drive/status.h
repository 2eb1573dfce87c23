/* drive/status.h: status codes of the drive_ library (the scheme shared by all elevsim libraries,
 * docs/style.md §3). 0 is success, negative is failure, positive is a normal outcome worth reporting. */
#ifndef ELEVSIM_DRIVE_STATUS_H
#define ELEVSIM_DRIVE_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

enum {
    DRIVE_OK = 0,
    DRIVE_E_INPUT = -1,    /* bad argument or input file (message names file, line, key) */
    DRIVE_E_NOMEM = -2,    /* allocation failed */
    DRIVE_E_IO = -3,       /* file could not be read or written */
    DRIVE_E_UNSTABLE = -4, /* time step or state would be numerically unstable */
    DRIVE_E_NOCONV = -5,   /* a solver did not converge */
    DRIVE_E_INTERNAL = -6  /* a broken invariant: a bug, please report */
};

/* Handler called with every failure: code, function name, message. The default stores only. */
typedef void (*drive_err_handler)(int code, const char *func, const char *msg, void *user);

/* Static, human-readable name of a status code (as gsl_strerror). Never NULL. */
const char *drive_strerror(int code);

#ifdef __cplusplus
}
#endif
#endif
