/* The pouring tests give physical bulk values and respond to the particles' friction the way
 * granular piles do (ctest -L long: four pours of 1000 spheres).
 *   Bulk density: the settled solid fraction of frictional spheres poured loose lies between
 *   random loose packing at high friction (~0.55, Onoda & Liniger 1990) and random close
 *   packing (0.64), here minus the wall zone of a 10 R cylinder: 0.50 .. 0.64. More friction
 *   packs looser: phi(mu_s = 0.8) < phi(mu_s = 0.1).
 *   Angle of repose: more sliding friction gives a steeper pile: angle(mu_s = 0.8) exceeds
 *   angle(mu_s = 0.1) by more than 3 standard errors of the two slopes (the pile is 10-15
 *   diameters across: each slope's standard error is ~2 deg). Rolling friction alone is not
 *   resolved on such a pile (measured: mu_r 0.005 -> 0.1 at mu_s 0.4 steepens it by 2.5 deg,
 *   standard error 3.3 deg; docs/material-calibration.md), so it is not asserted. */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>

#include <mdl/ctx.h>

#include "check.h"
#include "lab_setup.h"

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_lab_setup s = lab_book_setup(m);
    mdl_lab_pour_opts o = mdl_lab_pour_default();
    o.n_particles = 1000;
    mdl_lab_bulk_result b[2];
    const double mus[2] = {0.1, 0.8};
    for (int i = 0; i < 2; i++) {
        s.pp.mu_s = mus[i];
        EXPECT_CODE(mdl_labtest_bulk_eval(m, &s, &o, &b[i]), MDL_OK, mdl_ctx_errmsg(m));
        printf("     bulk mu_s %.1f: core %.1f kg/m3 (phi %.4f), full %.1f kg/m3, height %.4f m\n",
               mus[i], b[i].density_kg_m3, b[i].solid_fraction, b[i].density_full_kg_m3,
               b[i].fill_height_m);
        EXPECT_TRUE(b[i].solid_fraction > 0.50 && b[i].solid_fraction < 0.64,
                    "solid fraction between loose-with-wall and random close packing");
    }
    EXPECT_TRUE(b[1].solid_fraction < b[0].solid_fraction, "more friction packs looser");
    s = lab_book_setup(m);
    mdl_lab_repose_result r[2];
    for (int i = 0; i < 2; i++) {
        s.pp.mu_s = mus[i];
        EXPECT_CODE(mdl_labtest_repose_eval(m, &s, &o, &r[i]), MDL_OK, mdl_ctx_errmsg(m));
        printf("     repose mu_s %.1f: %.2f +- %.2f deg, apex %.4f m, %ld on the tray, %.2f s\n",
               mus[i], r[i].angle_rad * 180 / M_PI, r[i].angle_sd_rad * 180 / M_PI,
               r[i].height_m, r[i].n_on_tray, r[i].sim_s);
    }
    double diff = r[1].angle_rad - r[0].angle_rad;
    double se = hypot(r[0].angle_sd_rad, r[1].angle_sd_rad);
    EXPECT_TRUE(diff > 3 * se, "sliding friction steepens the pile (> 3 standard errors)");
    mdl_ctx_free(&m);
    return check_summary();
}
