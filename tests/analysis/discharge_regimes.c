/* Validation (short): the discharge regime of a bucket with 150 g of ABS spheres at three speeds
 * of Table 8.1 against the book's observation (ch. 10: gravity <= 0.69 m/s, mixed at 0.79,
 * centrifugal >= 0.89), and the discharge start angle against eq 4.8.
 *
 * Set-up (kept short for the default suite): the coupling fixture (tests/coupling/cpl_fixture.h:
 * the validation elevator, the sheet's bucket, G of spheres and bucket scaled by 1/100), buckets
 * on the prescribed rigid path, 746 spheres (150 g) on a lattice in the bucket that starts
 * nearest the head; no casing (fates are read from positions only). The full case with casing,
 * drive train and 17 speeds is the long test ana.discharge.sweep_17_speeds_vs_book.
 *
 * Asserted:
 *  - regime from the flow (front-lip fraction) is the book's at 0.59 (gravity), 0.79 (mixed),
 *    1.19 m/s (centrifugal);
 *  - start angle (the 1 % mass point p01, ~7 spheres: the first sphere alone can be jerked off
 *    the heap at the wrap entry) vs eq 4.8 (gamma = asin(g / (r_s omega^2)), r_s the run's
 *    content radius): eq 4.8 has a solution only above the mixed speed (r_s omega^2 > g, here
 *    v > 0.125 sqrt(g / r_s) ~ 1.0 m/s); the discharge then starts before the top dead centre
 *    (< 90 deg), below it after the top. Asserted: 0.79 m/s starts past 90 deg, 1.19 m/s before
 *    90 deg, and at 1.19 m/s p01 - eq 4.8 lies in [0, 50] deg: the first spheres out are the
 *    heap above the rim, which starts to move when the centrifugal pull appears at the wrap
 *    entry and needs ~ sqrt(2 d / (r_s omega^2)) to cover the d ~ 3 cm to the lip: an angle
 *    ~ sqrt(2 d / r_s) ~ 35 deg whatever the speed, so the DEM start levels off while eq 4.8
 *    falls towards 0 (the full sweep: 20-42 deg behind eq 4.8 at 1.09-1.97 m/s). The bulk (10 % point) leaves after the top:
 *    this bucket opens in the running direction, so only gravity past the top empties it;
 *  - the 10 % angle falls from 0.79 to 1.19 m/s (the book: start angle rises up to ~0.87 m/s,
 *    then falls). */
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "lab_bucket.h"
#include "check.h"
#include "lab_casing.h"
#include "../coupling/cpl_fixture.h"

#include <cpl/discharge.h>

static int run(double f, double v, int bucket, cpl_discharge_result *res, double *cpu)
{
    fix_opts o = fix_defaults();
    o.v0_m_s = v, o.f_Hz = f, o.n_particles = 746, o.prescribed = 1, o.fill_bucket = bucket;
    cpl_sim *sim = NULL;
    const clock_t c0 = clock();
    if (fix_sim(&o, &sim)) return -1;
    dem_ctx *d = cpl_sim_get_dem(sim);
    double g3[3];
    dem_ctx_get_gravity(d, g3);
    const mdl_bucket b = lab_bucket();
    cpl_discharge_geom geo;
    cpl_discharge *ob = NULL;
    mdl_casing cas;
    int rc = lab_casing(&cas) || cpl_discharge_geom_default(&b, &cas, 0.125, 1.60, -g3[2], &geo) ||
             cpl_discharge_create(&geo, &ob) || cpl_discharge_set_buckets(ob, 1, &bucket) ||
             cpl_discharge_set_angles(ob, -5, 230, 0.2);
    for (int i = 0; !rc && i < 5000 && !cpl_discharge_done(ob); i++)
        rc = cpl_sim_advance_to(sim, cpl_sim_get_time(sim) + 1e-3) ||
             cpl_discharge_observe(ob, sim);
    if (!rc) rc = cpl_discharge_get_result(ob, 0, res);
    *cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    cpl_discharge_free(&ob);
    cpl_sim_free(&sim);
    return rc;
}

int main(void)
{
    /* the bucket starting highest on the up leg below the wrap */
    fix_opts o = fix_defaults();
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    drive_ctx *tmp = NULL;
    if (fix_drive(m, &o, &tmp) || drive_ctx_init(tmp)) return 1;
    int bucket = 0;
    double zb = -1;
    for (int k = 0; k < drive_get_n_buckets(tmp); k++) {
        double p[3];
        drive_get_bucket_pose(tmp, k, p, NULL, NULL, NULL);
        if (p[0] < 0 && p[2] < 1.50 && p[2] > zb) zb = p[2], bucket = k;
    }
    drive_ctx_free(&tmp);
    mdl_ctx_free(&m);
    const double F[3] = {30, 40, 60}, V[3] = {0.59, 0.79, 1.19};
    const int want[3] = {CPL_REGIME_GRAVITY, CPL_REGIME_MIXED, CPL_REGIME_CENTRIFUGAL};
    cpl_discharge_result r[3];
    for (int i = 0; i < 3; i++) {
        double cpu = 0;
        if (run(F[i], V[i], bucket, &r[i], &cpu)) {
            EXPECT_TRUE(0, "run completes");
            return check_summary();
        }
        printf("v = %.2f m/s: content %.4f kg, r_s %.4f m, front fraction %.2f -> %s (pole: %s, "
               "book: %s); start %.1f, p01 %.1f, p10 %.1f, p50 %.1f, p90 %.1f, end %.1f deg; eq 4.8 %.1f "
               "deg; CPU %.1f s\n", V[i], r[i].mass_kg, r[i].r_s_m, r[i].front_fraction,
               cpl_discharge_regime_name(r[i].regime_flow),
               cpl_discharge_regime_name(r[i].regime_pole), cpl_discharge_regime_name(want[i]),
               r[i].start_deg, r[i].p01_deg, r[i].p10_deg, r[i].p50_deg, r[i].p90_deg, r[i].end_deg,
               r[i].eq48_deg, cpu);
        char what[96];
        snprintf(what, sizeof what, "regime at %.2f m/s is the book's %s", V[i],
                 cpl_discharge_regime_name(want[i]));
        EXPECT_TRUE(r[i].regime_flow == want[i], what);
    }
    EXPECT_TRUE(isfinite(r[2].eq48_deg), "eq 4.8 has a start angle at 1.19 m/s");
    EXPECT_TRUE(r[1].p01_deg > 90, "0.79 m/s (no eq 4.8 solution): 1 % out past the top");
    EXPECT_TRUE(r[2].p01_deg < 90, "1.19 m/s (eq 4.8 solution): 1 % out before the top");
    EXPECT_ABS(r[2].p01_deg - r[2].eq48_deg, 25, 25, "1.19 m/s: p01 - eq 4.8 in [0, 50] deg");
    EXPECT_TRUE(r[2].p10_deg < r[1].p10_deg, "10 % angle falls from 0.79 to 1.19 m/s");
    return check_summary();
}
