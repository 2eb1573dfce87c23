/* Status code names of the drive_ library (as gsl_strerror). */
#include <drive/status.h>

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
