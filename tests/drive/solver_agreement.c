/* Linear solvers agree: the sparse direct solver ("klu", default) and the SPGMR + band
 * preconditioner ("gmres-bandpre", the previous default) integrate the same start-up transient -
 * 0 -> 50 Hz in 0.5 s from rest, a side load and a brake on two buckets - to the same state.
 * The linear solver only changes how each Newton iteration is solved; the step sizes, and so the
 * local errors, differ. Both run at the default tolerances (rtol 1e-5, atol 1e-7 m). Tolerance:
 * 0.2 % of each channel's scale over the transient (speeds: the final speed, power and tension:
 * their peaks, take-up travel: its change), measured differences 1e-5 .. 5e-4 of the scale;
 * deflection 1.5 % of its peak: the span is undamped and its phase error grows - each solver is
 * off a tight-tolerance reference (rtol 1e-8) by up to 0.4 % of the peak, their difference
 * measured 0.63 %. */
#include "drive_test.h"
#include "check.h"

#include <math.h>

#define NS 16 /* samples over the transient */
enum { C_BELT, C_MOTOR, C_POWER, C_T1, C_TAKEUP, C_DEFL, NC };

static void run(drive_linsol ls, double out[NS][NC], long *steps)
{
    drive_params p = dt_machine();
    p.linsol = ls;
    drive_ctx *c = dt_create(&p);
    double ts[] = {0, 0.5}, fs[] = {0, 50};
    drive_set_schedule(c, 2, ts, fs);
    double Fs[3] = {0.8, 0, 0}, Ms[3] = {0, 0.01, 0}, Fb[3] = {0, 0, -2}, Z[3] = {0};
    drive_set_bucket_load(c, 13, Fs, Ms); /* z = 0.69 m on the up leg at start: deflects it */
    drive_set_bucket_load(c, 7, Fb, Z);
    for (int k = 0; k < NS; k++) {
        dt_advance(c, 0.05 * (k + 1));
        drive_outputs o;
        drive_get_outputs(c, &o);
        out[k][C_BELT] = o.belt_speed_m_s;
        out[k][C_MOTOR] = o.motor_speed_rad_s;
        out[k][C_POWER] = o.power_W;
        out[k][C_T1] = o.tension_tight_N;
        out[k][C_TAKEUP] = o.takeup_travel_m;
        out[k][C_DEFL] = o.deflection_max_m;
        if (k == NS / 2) drive_set_bucket_load(c, 13, Z, Z); /* released: the span rings */
    }
    drive_get_stats(c, steps, NULL, NULL);
    drive_ctx_free(&c);
}

int main(void)
{
    static double a[NS][NC], b[NS][NC];
    long sa = 0, sb = 0;
    run(DRIVE_LS_KLU, a, &sa);
    run(DRIVE_LS_GMRES_BANDPRE, b, &sb);
    printf("steps: klu %ld, gmres-bandpre %ld\n", sa, sb);
    static const char *name[NC] = {"belt speed m/s", "motor speed rad/s", "power W",
                                   "tight-side tension N", "take-up travel m", "max deflection m"};
    double scale[NC] = {0};
    for (int k = 0; k < NS; k++)
        for (int q = 0; q < NC; q++)
            if (fabs(b[k][q]) > scale[q]) scale[q] = fabs(b[k][q]);
    /* travel: its change over the transient, not its offset (the nominal travel is ~2 mm) */
    double umin = b[0][C_TAKEUP], umax = umin;
    for (int k = 0; k < NS; k++) {
        umin = fmin(umin, b[k][C_TAKEUP]);
        umax = fmax(umax, b[k][C_TAKEUP]);
    }
    scale[C_TAKEUP] = fmax(umax - umin, 1e-6);
    EXPECT_TRUE(scale[C_DEFL] > 1e-4, "the side load deflects the span (> 0.1 mm)");
    for (int q = 0; q < NC; q++) {
        double worst = 0;
        int kw = 0;
        for (int k = 0; k < NS; k++)
            if (fabs(a[k][q] - b[k][q]) > worst) worst = fabs(a[k][q] - b[k][q]), kw = k;
        char what[160];
        snprintf(what, sizeof what, "%s, klu vs gmres-bandpre, worst at t = %.2f s (scale %.4g)",
                 name[q], 0.05 * (kw + 1), scale[q]);
        EXPECT_ABS(a[kw][q], b[kw][q], (q == C_DEFL ? 0.015 : 0.002) * scale[q], what);
    }
    return check_summary();
}
