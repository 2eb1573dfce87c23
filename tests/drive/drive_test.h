/* drive_test.h: helpers for the drive/ tests (public headers only). */
#ifndef ELEVSIM_TESTS_DRIVE_TEST_H
#define ELEVSIM_TESTS_DRIVE_TEST_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI /* not in strict C11 <math.h> */
#define M_PI 3.14159265358979323846
#endif

#include <drive/drive.h>
#include <mdl/machine.h>

/* The shipped validation elevator's parameters; exits the test on failure. */
static inline drive_params dt_machine(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char path[4096];
    drive_params p;
    if (mdl_machine_path(m, "validation-elevator", path, sizeof path) ||
        mdl_machine_load(m, path, &p)) {
        fprintf(stderr, "cannot load the validation elevator: %s\n", mdl_ctx_errmsg(m));
        exit(1);
    }
    mdl_ctx_free(&m);
    return p;
}

/* Create and init a drive; exits the test on failure. */
static inline drive_ctx *dt_create(const drive_params *p)
{
    drive_ctx *c = NULL;
    int rc = drive_ctx_create(p, &c);
    if (!rc) rc = drive_ctx_init(c);
    if (rc) {
        fprintf(stderr, "drive create/init: %s\n", c ? drive_ctx_errmsg(c) : "out of memory");
        exit(1);
    }
    return c;
}

/* The empty drive of p with every effect off, started at the synchronous speed of f_Hz and
 * held there (the steady-running checks); exits the test on failure. */
static inline drive_ctx *dt_empty_at_sync(const drive_params *p, double f_Hz)
{
    drive_ctx *c = NULL;
    int rc = drive_ctx_create(p, &c);
    for (const drive_effect_type *const *t = drive_effect_types(); !rc && *t; t++)
        drive_set_effect(c, (*t)->name, 0);
    const double n_sync = 60 * f_Hz / (p->motor_poles / 2.0) / p->gear_ratio;
    const double ts[1] = {0}, fs[1] = {f_Hz};
    if (!rc) rc = drive_set_initial_speed(c, n_sync / 60 * 2 * M_PI * p->drum_radius_m) ||
                  drive_ctx_init(c) || drive_set_schedule(c, 1, ts, fs);
    if (rc) {
        fprintf(stderr, "drive at %g Hz: %s\n", f_Hz, c ? drive_ctx_errmsg(c) : "out of memory");
        exit(1);
    }
    return c;
}

static inline void dt_advance(drive_ctx *c, double t)
{
    if (drive_advance_to(c, t)) {
        fprintf(stderr, "advance: %s\n", drive_ctx_errmsg(c));
        exit(1);
    }
}

/* Advance c from t0_s in K steps of dt_s and return the mean of every output over them (each
 * read at a step's end); the drive's external work over the window in *ext_J (may be NULL). */
static inline drive_outputs dt_mean_outputs(drive_ctx *c, double t0_s, int K, double dt_s,
                                            double *ext_J)
{
    _Static_assert(sizeof(drive_outputs) % sizeof(double) == 0, "drive_outputs: doubles only");
    enum { NF = sizeof(drive_outputs) / sizeof(double) };
    double sum[NF] = {0};
    drive_energy e0, e1;
    drive_get_energy(c, &e0);
    for (int k = 1; k <= K; k++) {
        dt_advance(c, t0_s + dt_s * k);
        drive_outputs o;
        drive_get_outputs(c, &o);
        const double *f = (const double *)&o;
        for (int i = 0; i < NF; i++) sum[i] += f[i] / K;
    }
    drive_get_energy(c, &e1);
    if (ext_J) *ext_J = e1.external_J - e0.external_J;
    drive_outputs m;
    memcpy(&m, sum, sizeof m);
    return m;
}

#endif
