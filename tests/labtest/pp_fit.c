/* calibrate-material recovers the particle-particle mu_s and mu_r from synthetic "measured"
 * repose angle and bulk density, inside its reported 95 % intervals (ctest -L long).
 *
 * Truth: ABS spheres (6 mm, Table 6.1, G scaled 1/100 as the machine cases run them, dt 0.19
 * T_R) with mu_s = 0.40, mu_r = 0.05 against each other, on a steel tray / in a steel cylinder
 * (Table 6.2's ABS-steel pair). The "lab": three pours of 1000 spheres at the truth with seeds
 * 101-103 (not the fit's seeds 1-4: the measurement is an independent sample of the pile's
 * chaos, as a real pile is), read to 0.5 deg and 3 kg/m3 per reading; and the book's tilting
 * plane for the pair (a plate of glued spheres on a plate of the spheres' material), read to
 * 0.5 deg. Why the tilt: the angle of repose and the bulk density both respond to mu_s and mu_r
 * in nearly the same ratio (measured planes: repose +25 deg per unit mu_s and +111 per unit
 * mu_r, bulk -137 and -554 kg/m3: gradients 1.3 deg apart), so on their own they fix one
 * combination and leave mu_s - 4.5 mu_r free (a first run went to mu_r = 0). The tilt pins mu_s;
 * repose and bulk then give mu_r. The fit starts from (0.28, 0.025) in the materials file.
 * Asserted: each true value inside the bootstrap's 95 % interval and inside value +- 1.96 sd
 * (Jacobian); the intervals are informative (mu_s half-width < 0.05, mu_r half-width < 0.04);
 * the fitted planes' repose slopes are positive (the angle rises with mu_s and mu_r) and the
 * bulk density falls with mu_s. */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mdl/ctx.h>

#include "check.h"
#include "lab_setup.h"

#define DEG (M_PI / 180.0)

static void on_progress(const char *line, void *user)
{
    (void)user;
    printf("     %s\n", line);
    fflush(stdout);
}

int main(void)
{
    const double mus = 0.40, mur = 0.05;
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    const clock_t c0 = clock();
    /* the lab: pours at the truth */
    mdl_lab_setup s = lab_book_setup(m);
    s.particle.G_Pa = 8.89e6;
    s.wall.G_Pa = 8.08e8;
    s.dt_fraction = 0.19;
    s.pp.mu_s = mus, s.pp.mu_r = mur;
    mdl_lab_pour_opts o = mdl_lab_pour_default();
    o.n_particles = 1000;
    double rep[3], rho[3];
    for (int k = 0; k < 3; k++) {
        s.seed = 101 + (unsigned long)k;
        mdl_lab_repose_result r;
        mdl_lab_bulk_result b;
        EXPECT_CODE(mdl_labtest_repose_eval(m, &s, &o, &r), MDL_OK, mdl_ctx_errmsg(m));
        EXPECT_CODE(mdl_labtest_bulk_eval(m, &s, &o, &b), MDL_OK, mdl_ctx_errmsg(m));
        rep[k] = r.angle_rad / DEG, rho[k] = b.density_kg_m3;
        printf("     lab pour seed %lu: repose %.3f +- %.3f deg, bulk %.2f kg/m3\n", s.seed,
               rep[k], r.angle_sd_rad / DEG, rho[k]);
    }
    /* the book's tilting plane for the pair itself: a plate of glued spheres on a plate of the
     * spheres' material (Table 6.2's ABS-ABS row was measured so) */
    mdl_lab_setup sp = s;
    sp.wall = s.particle;
    sp.pw = s.pp;
    mdl_lab_tilt_opts to = mdl_lab_tilt_default();
    to.tan_lo = 0.3, to.tan_hi = 0.5;
    mdl_lab_tilt_result sl;
    EXPECT_CODE(mdl_labtest_slide_eval(m, &sp, &to, &sl), MDL_OK, mdl_ctx_errmsg(m));
    printf("     lab tilt, plate of spheres on the spheres' material: %.4f deg (tan %.5f)\n",
           sl.angle_rad / DEG, sl.tan_angle);
    FILE *f = fopen("pp-materials.yaml", "w");
    fprintf(f, "elevsim: materials-1\n"
               "materials:\n"
               "  steel: {poisson: 0.30, shear_modulus_Pa: 8.08e8, density_kg_m3: 7850, "
               "density_certain: true}\n"
               "  abs-particles: {poisson: 0.35, shear_modulus_Pa: 8.89e6, density_kg_m3: 1780, "
               "density_certain: true}\n"
               "interactions:\n"
               "  - {materials: [abs-particles, steel], restitution: 0.76, static_friction: 0.44, "
               "rolling_friction: 0.013}\n"
               "  - {materials: [abs-particles, abs-particles], restitution: 0.49, "
               "static_friction: 0.28, rolling_friction: 0.025}\n");
    fclose(f);
    char lab[2048];
    snprintf(lab, sizeof lab,
             "elevsim: lab-values-1\n"
             "materials_file: pp-materials.yaml\n"
             "particle: abs-particles\n"
             "radius_m: 0.003\n"
             "dt_fraction: 0.19\n"
             "fit: [static_friction, rolling_friction]\n"
             "walls:\n"
             "  - material: steel\n"
             "  - material: abs-particles\n"
             "    sliding: {angles_deg: [%.6f], uncertainty_deg: 0.5}\n"
             "particle_particle:\n"
             "  n_particles: 1000\n"
             "  seeds: [1, 2, 3, 4]\n"
             "  bootstrap: 400\n"
             "  repose: {angles_deg: [%.6f, %.6f, %.6f], uncertainty_deg: 0.5}\n"
             "  bulk_density: {values_kg_m3: [%.4f, %.4f, %.4f], uncertainty_kg_m3: 3}\n",
             sl.angle_rad / DEG, rep[0], rep[1], rep[2], rho[0], rho[1], rho[2]);
    mdl_labfit *fit = NULL;
    EXPECT_CODE(mdl_labfit_open_string(m, "pp-lab.yaml", lab, ".", &fit), MDL_OK,
                mdl_ctx_errmsg(m));
    if (!fit) return check_summary();
    mdl_labfit_set_progress(fit, on_progress, NULL);
    EXPECT_CODE(mdl_labfit_eval(m, fit), MDL_OK, mdl_ctx_errmsg(m));
    const double truth[2] = {mus, mur}, hw_max[2] = {0.05, 0.04};
    int got = 0;
    for (size_t i = 0; i < mdl_labfit_get_count(fit); i++) {
        mdl_labfit_param p;
        mdl_labfit_get_param(fit, i, &p);
        const int j = !strcmp(p.name, "static_friction") ? 0 : !strcmp(p.name, "rolling_friction") ? 1 : -1;
        if (j < 0) continue;
        got++;
        char what[200];
        printf("     %s: %.4f (truth %.4f), sd %.4f, bootstrap sd %.4f, 95 %% [%.4f, %.4f]; "
               "%s measured %.3f, virtual %.3f\n", p.name, p.value, truth[j], p.sd,
               p.sd_bootstrap, p.ci95_lo, p.ci95_hi, p.measured, p.meas, p.virt);
        snprintf(what, sizeof what, "%s: truth %.3f inside the bootstrap 95 %% interval "
                 "[%.4f, %.4f]", p.name, truth[j], p.ci95_lo, p.ci95_hi);
        EXPECT_TRUE(truth[j] >= p.ci95_lo && truth[j] <= p.ci95_hi, what);
        snprintf(what, sizeof what, "%s: truth inside value +- 1.96 sd (Jacobian)", p.name);
        EXPECT_ABS(p.value, truth[j], 1.96 * p.sd, what);
        snprintf(what, sizeof what, "%s: interval half-width %.4f < %.2f", p.name,
                 0.5 * (p.ci95_hi - p.ci95_lo), hw_max[j]);
        EXPECT_TRUE(0.5 * (p.ci95_hi - p.ci95_lo) < hw_max[j], what);
    }
    EXPECT_TRUE(got == 2, "both particle-particle parameters fitted");
    mdl_labfit_pp_model pm;
    EXPECT_CODE(mdl_labfit_get_pp_model(fit, &pm), MDL_OK, "the fit's planes");
    printf("     planes: repose %+.2f deg/mu_s (se %.2f), %+.2f deg/mu_r (se %.2f), scatter %.2f "
           "deg; bulk %+.1f/mu_s (se %.1f), %+.1f/mu_r (se %.1f) kg/m3, scatter %.1f; %d pours, "
           "%.0f s CPU\n", pm.d_repose_d_mus / DEG, pm.d_repose_sd[0] / DEG,
           pm.d_repose_d_mur / DEG, pm.d_repose_sd[1] / DEG, pm.repose_scatter_rad / DEG,
           pm.d_bulk_d_mus, pm.d_bulk_sd[0], pm.d_bulk_d_mur, pm.d_bulk_sd[1],
           pm.bulk_scatter_kg_m3, pm.n_pours, (double)(clock() - c0) / CLOCKS_PER_SEC);
    EXPECT_TRUE(pm.d_repose_d_mus > 0 && pm.d_repose_d_mur > 0,
                "the angle of repose rises with mu_s and with mu_r");
    EXPECT_TRUE(pm.d_bulk_d_mus < 0, "the bulk density falls with mu_s");
    mdl_labfit_close(&fit);
    mdl_ctx_free(&m);
    return check_summary();
}
