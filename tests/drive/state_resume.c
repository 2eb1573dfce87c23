/* Checkpoint and resume of the drive (drive/state.h): a run that restarts its history at
 * t_c and goes on, and a run resumed at t_c from drive_state_get into a fresh context of the
 * same machine, agree bit for bit at the end (== is the claim), with the KLU and the GMRES
 * linear solvers. The restart itself is checked against the run that never restarts: the two
 * integrate the same equations and must agree within the integrator's tolerance (an
 * independent check that the restored state is the state, not just a repeatable one). The
 * state of another machine (another bucket count) is refused with a message that says so. */
#include "drive_test.h"
#include "check.h"

#include <math.h>
#include <string.h>

enum { K = 12 };
static const double TC = 0.36, T_END = 0.72;

static void schedule(drive_ctx *c)
{
    const double ts[] = {0, 0.3, 0.4, 0.4}, fs[] = {0, 40, 40, 60};
    drive_set_schedule(c, 4, ts, fs);
    drive_set_effect(c, "air_drag", 1);
}

/* The bucket loads of interval k (as a coupled run sets them before each advance). */
static void advance_loaded(drive_ctx *c, int k0, int k1)
{
    for (int k = k0 + 1; k <= k1; k++) {
        const double F[3] = {0.1 * k, 0, -1 - 0.05 * k}, M[3] = {0, 0.002, 0};
        drive_set_bucket_load(c, k % 18, F, M);
        drive_set_drum_loads(c, 0.01 * k, 0.002 * k);
        dt_advance(c, T_END * k / K);
    }
}

static double *grab(drive_ctx *c, size_t *n)
{
    drive_state_size(c, n);
    double *b = malloc(*n * sizeof *b);
    drive_state_get(c, b, *n);
    return b;
}

/* mode 0: never restarts; 1: restarts at TC and goes on; 2: resumed at TC in a fresh ctx */
static double *run(const drive_params *p, int mode, size_t *n)
{
    drive_ctx *c = dt_create(p);
    schedule(c);
    const int kc = (int)lround(TC / T_END * K);
    advance_loaded(c, 0, kc);
    if (mode == 1) EXPECT_TRUE(drive_restart_history(c) == DRIVE_OK, "restart history");
    if (mode == 2) {
        size_t m;
        double *b = grab(c, &m);
        drive_ctx_free(&c);
        c = dt_create(p);
        schedule(c);
        EXPECT_TRUE(drive_state_set(c, b, m) == DRIVE_OK, "state restored");
        free(b);
    }
    advance_loaded(c, kc, K);
    double *out = grab(c, n);
    drive_ctx_free(&c);
    return out;
}

static void solver(drive_linsol ls)
{
    drive_params p = dt_machine();
    p.linsol = ls;
    size_t n0, n1, n2;
    double *a = run(&p, 0, &n0), *b = run(&p, 1, &n1), *c = run(&p, 2, &n2);
    char what[160];
    snprintf(what, sizeof what, "%s: resumed run bit-identical to the run that restarts in place",
             drive_linsol_name(ls));
    EXPECT_TRUE(n1 == n2 && memcmp(b, c, n1 * sizeof *b) == 0, what);
    /* the restart against the uninterrupted integration, measured by the integration error
     * itself: the same run at rtol / 100 (belt node offsets and speeds, motor, drums) */
    drive_params q = p;
    q.rtol = p.rtol / 100;
    size_t nf;
    double *f = run(&q, 0, &nf);
    double d_restart = 0, d_tol = 0;
    const size_t y0 = n0 - (size_t)a[1];
    for (size_t i = y0; i < n0; i++) {
        const double sc = 1 + fabs(f[i]);
        d_restart = fmax(d_restart, fabs(a[i] - b[i]) / sc);
        d_tol = fmax(d_tol, fabs(a[i] - f[i]) / sc);
    }
    printf("%s: %zu doubles of state; largest difference (relative to 1 + |y|): restart vs none "
           "%.3g, rtol %g vs rtol / 100 %.3g\n", drive_linsol_name(ls), n0, d_restart, p.rtol, d_tol);
    snprintf(what, sizeof what, "%s: the restart's change is within the integration error", drive_linsol_name(ls));
    EXPECT_TRUE(d_restart <= 2 * d_tol, what);
    free(f);
    free(a), free(b), free(c);
}

int main(void)
{
    solver(DRIVE_LS_KLU);
    solver(DRIVE_LS_GMRES_BANDPRE);
    /* another machine's state is refused */
    drive_params p = dt_machine();
    drive_ctx *c = dt_create(&p);
    size_t n;
    double *b = grab(c, &n);
    drive_ctx_free(&c);
    p.n_buckets -= 2;
    c = dt_create(&p);
    EXPECT_TRUE(drive_state_set(c, b, n) == DRIVE_E_INPUT, "state of another bucket count refused");
    printf("refusal: %s\n", drive_ctx_errmsg(c));
    EXPECT_HAS(drive_ctx_errmsg(c), "bucket count", "the message names the bucket count");
    drive_ctx_free(&c);
    free(b);
    return check_summary();
}
