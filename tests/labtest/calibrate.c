/* elevsim calibrate-material's fit recovers known parameters from synthetic lab values: the
 * virtual lab tests run with known DEM parameters (abs-particles on steel, e = 0.5, mu_s = 0.44,
 * mu_r = 0.013, at the default dt_fraction 0.25) give "measured" bounce height and angles; the
 * fit, started from the naive readings, must return the known values: e within 0.3 % (the naive
 * sqrt(h/H) is 1.6 % off at this step: the fit must correct it), mu_s within 1 %, mu_r within 2 %
 * (the tilt tests' resolution, slide.c/roll.c). The standard deviation of e must be the
 * measurement's propagated through dh/de = 2 e H (within 10 %). The fitted materials file must
 * load in a DEM case. Argument "full" adds the rolling friction and G from the contact time of
 * a sphere twice as stiff (ctest -L long): G within 3 %, and e, fitted jointly with G, within
 * 1 % and 2 sd; without it e and mu_s only (default suite). */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mdl/ctx.h>
#include <mdl/dem_case.h>

#include "check.h"
#include "lab_setup.h"

#define DEG (M_PI / 180.0)

int main(int argc, char **argv)
{
    const int full = argc > 1 && !strcmp(argv[1], "full");
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_lab_setup s = lab_book_setup(m);
    s.pw.restitution = 0.5;
    s.pw.mu_s = 0.44;
    s.pw.mu_r = 0.013;
    /* synthetic measurements from the virtual tests at the known parameters */
    const double H = 0.3;
    mdl_lab_drop_result d;
    EXPECT_CODE(mdl_labtest_drop_eval(m, &s, H, &d), MDL_OK, "synthetic drop");
    mdl_lab_tilt_opts o = mdl_lab_tilt_default();
    o.tan_lo = 0.4;
    o.tan_hi = 0.5;
    mdl_lab_tilt_result sl, ro = {0};
    EXPECT_CODE(mdl_labtest_slide_eval(m, &s, &o, &sl), MDL_OK, "synthetic slide");
    if (full) {
        o.tan_lo = 0.01;
        o.tan_hi = 0.02;
        o.n_spheres = 1;
        EXPECT_CODE(mdl_labtest_roll_eval(m, &s, &o, &ro), MDL_OK, "synthetic roll");
    }
    printf("     synthetic: bounce %.6f m (naive e %.5f), sliding %.4f deg, rolling %.5f deg, "
           "contact %.5g s\n", d.bounce_height_m, d.restitution, sl.angle_rad / DEG,
           ro.angle_rad / DEG, d.contact_time_s);
    EXPECT_TRUE(fabs(d.restitution - 0.5) > 0.005, "the naive reading sqrt(h/H) is > 1 % off");
    char lab[2048];
    int len = snprintf(lab, sizeof lab,
                       "elevsim: lab-values-1\n"
                       "particle: abs-particles\n"
                       "radius_m: 0.003\n"
                       "dt_fraction: 0.25\n"
                       "fit: [restitution, static_friction%s]\n"
                       "walls:\n"
                       "  - material: steel\n"
                       "    drop: {drop_height_m: %.3f, bounce_heights_m: [%.9g], uncertainty_m: 0.001%s}\n"
                       "    sliding: {angles_deg: [%.9g], uncertainty_deg: 0.2}\n",
                       full ? ", rolling_friction, shear_modulus" : "", H, d.bounce_height_m,
                       "", sl.angle_rad / DEG);
    if (full) {
        /* G: the contact time of a particle twice as stiff, so that G must move */
        mdl_lab_setup s2 = s;
        s2.particle.G_Pa *= 2.0;
        mdl_lab_drop_result d2;
        EXPECT_CODE(mdl_labtest_drop_eval(m, &s2, H, &d2), MDL_OK, "synthetic drop, 2 G");
        /* the bounce of the stiffer sphere is used too, so the whole synthetic set is one G */
        len = snprintf(lab, sizeof lab,
                       "elevsim: lab-values-1\n"
                       "particle: abs-particles\n"
                       "radius_m: 0.003\n"
                       "dt_fraction: 0.25\n"
                       "fit: [restitution, static_friction, rolling_friction, shear_modulus]\n"
                       "walls:\n"
                       "  - material: steel\n"
                       "    drop: {drop_height_m: %.3f, bounce_heights_m: [%.9g], uncertainty_m: "
                       "0.001, contact_times_s: [%.9g], contact_time_uncertainty_s: 2e-7}\n"
                       "    sliding: {angles_deg: [%.9g], uncertainty_deg: 0.2}\n"
                       "    rolling: {angles_deg: [%.9g], uncertainty_deg: 0.02}\n",
                       H, d2.bounce_height_m, d2.contact_time_s, sl.angle_rad / DEG,
                       ro.angle_rad / DEG);
    }
    EXPECT_TRUE(len > 0 && len < (int)sizeof lab, "lab file fits");
    mdl_labfit *f = NULL;
    int rc = mdl_labfit_open_string(m, "synthetic.yaml", lab, ".", &f);
    EXPECT_CODE(rc, MDL_OK, mdl_ctx_errmsg(m));
    if (rc) return check_summary();
    rc = mdl_labfit_eval(m, f);
    EXPECT_CODE(rc, MDL_OK, mdl_ctx_errmsg(m));
    for (size_t i = 0; i < mdl_labfit_get_count(f); i++) {
        mdl_labfit_param p;
        mdl_labfit_get_param(f, i, &p);
        printf("     fit %s-%s %s = %.6g +- %.3g (measured %s %.6g, virtual %.6g, resid %.3f, %d runs)\n",
               p.material_a, p.material_b ? p.material_b : "-", p.name, p.value, p.sd,
               p.measured, p.meas, p.virt, p.residual, p.runs);
        if (!strcmp(p.name, "restitution") && !full) {
            EXPECT_REL(p.value, 0.5, 0.003, "fitted restitution vs the known 0.5");
            EXPECT_REL(p.sd, 0.001 / (2 * 0.5 * H), 0.1, "sd(e) = sd(h) / (2 e H)");
        } else if (!strcmp(p.name, "restitution")) {
            /* fitted with G: the joint minimum is flat within the measurements' sd (sd(e) ~
             * 0.004 here) and the bounce is rough in G (G sets the step): 1 % */
            EXPECT_REL(p.value, 0.5, 0.01, "fitted restitution (jointly with G) vs the known 0.5");
            EXPECT_TRUE(fabs(p.value - 0.5) < 2 * p.sd, "... and within 2 sd of it");
        } else if (!strcmp(p.name, "static_friction")) {
            EXPECT_REL(p.value, 0.44, 0.01, "fitted mu_s vs the known 0.44");
            EXPECT_TRUE(p.sd > 0 && p.sd < 0.02, "sd(mu_s) from 0.2 deg: ~0.004");
        } else if (!strcmp(p.name, "rolling_friction")) {
            EXPECT_REL(p.value, 0.013, 0.02, "fitted mu_r vs the known 0.013");
        } else if (!strcmp(p.name, "shear_modulus_Pa")) {
            EXPECT_REL(p.value, 2 * 8.89e8, 0.03, "fitted G vs the known 2 x 8.89e8 Pa");
        }
    }
    EXPECT_TRUE(mdl_labfit_get_count(f) == (full ? 4u : 2u), "one result per fitted parameter");
    /* the fitted materials load in a DEM case */
    EXPECT_CODE(mdl_labfit_write_materials(m, f, "calibrate-fitted.yaml"), MDL_OK, "write");
    const char *kase = "elevsim: dem-case-1\n"
                       "materials_file: calibrate-fitted.yaml\n"
                       "materials: [abs-particles, steel]\n"
                       "run: {duration_s: 0.001}\n"
                       "parts:\n"
                       "  - {type: plane, point_m: [0, 0, 0], normal: [0, 0, 1], material: steel}\n"
                       "particles:\n"
                       "  - {position_m: [0, 0, 0.01], radius_m: 0.003, material: abs-particles}\n";
    mdl_dem_case *c = NULL;
    rc = mdl_dem_case_open_string(m, "case.yaml", kase, ".", &c);
    EXPECT_CODE(rc, MDL_OK, mdl_ctx_errmsg(m));
    if (!rc) EXPECT_CODE(mdl_dem_case_init(m, c), MDL_OK, "fitted case initialises");
    mdl_dem_case_close(&c);
    mdl_labfit_close(&f);
    /* bad input names file, line and key */
    const char *bad = "elevsim: lab-values-1\nparticle: abs-particles\nradius_m: 0.003\n"
                      "walls:\n  - material: steel\n    sliding: {angles_deg: [95], uncertainty_deg: 0.2}\n";
    EXPECT_CODE(mdl_labfit_open_string(m, "bad.yaml", bad, ".", &f), MDL_E_INPUT, "bad angle");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad.yaml:6", "message names file and line");
    EXPECT_HAS(mdl_ctx_errmsg(m), "angles_deg = 95", "message names key and value");
    const char *badG = "elevsim: lab-values-1\nparticle: abs-particles\nradius_m: 0.003\n"
                       "fit: [shear_modulus]\n"
                       "walls:\n  - material: steel\n    sliding: {angles_deg: [23], uncertainty_deg: 0.2}\n";
    EXPECT_CODE(mdl_labfit_open_string(m, "badG.yaml", badG, ".", &f), MDL_E_INPUT, "G without t_c");
    EXPECT_HAS(mdl_ctx_errmsg(m), "contact_times_s", "G needs a contact time");
    mdl_ctx_free(&m);
    return check_summary();
}
