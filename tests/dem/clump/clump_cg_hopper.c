/* Coarse graining (run.coarse_grain, docs/clumps.md): the bulk flow rate out of a flat-bottom
 * box through a square orifice is preserved between s = 1 (glass-like beads, r = 1 mm, 20 000
 * of them) and s = 2 (r = 2 mm, 2 500: the same mass), all else equal -- Hertz with unchanged
 * material parameters is scale-consistent for the bulk stress (Bierwisch et al. 2009).
 *
 * What is preserved is Beverloo's bulk constant (Beverloo, Leniger & van de Velde 1961, Chem.
 * Eng. Sci. 15, 260; the square-orifice form of Nedderman 1992, ch. 10):
 *     W = C rho_b sqrt(g) (D - k d)^(5/2),   k = 1.5,
 * not W itself: the empty annulus of width ~ k d/2 at the orifice edge grows with the particle
 * size d, so W(s = 2)/W(s = 1) = ((D - 2 k d0)/(D - k d0))^(5/2) = 0.73 at D = 14 d0 by the law
 * itself. The test compares C rho_b = W / (sqrt(g) (D - k d)^(5/2)) at s = 1 and 2 within 10 %
 * (the rates are slopes of the discharged mass over the middle 10 %..45 % of the discharge, a
 * statistical scatter of a few %, and k is known to +-0.3 only: +-7 % on the s = 2 correction)
 * and prints the raw ratio. Long: about 1.4e9 particle-steps at s = 1. */
#include <mdl/dem_case.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>

#include "check.h"

static const double d0 = 0.002, D = 0.028, W = 0.056, k_bev = 1.5;

/* Discharge rate [kg/s] at coarse-graining factor s (count at s = 1: n1). */
static double run(double s, long n1, double *mass_total)
{
    char text[4096];
    const double h = 0.5 * W, t = 0.005, o = 0.5 * D;
    snprintf(text, sizeof text,
             "elevsim: dem-case-1\n"
             "materials:\n"
             "  - {name: beads, poisson: 0.3, shear_modulus_Pa: 1e7, density_kg_m3: 2500}\n"
             "  - {name: wall, poisson: 0.3, shear_modulus_Pa: 1e7, density_kg_m3: 2500}\n"
             "interactions:\n"
             "  - {materials: [beads, beads], restitution: 0.5, static_friction: 0.3, rolling_friction: 0.02}\n"
             "  - {materials: [beads, wall], restitution: 0.5, static_friction: 0.3, rolling_friction: 0.02}\n"
             "run: {duration_s: 2, dt_fraction: 0.2, max_impact_speed_m_s: 2, seed: 5, coarse_grain: %g,\n"
             "      domain: {lo_m: [-0.2, -0.2, -0.03], hi_m: [0.2, 0.2, 0.5]}}\n"
             "parts:\n"
             "  - {type: plane, point_m: [%g, 0, 0], normal: [1, 0, 0], material: wall}\n"
             "  - {type: plane, point_m: [%g, 0, 0], normal: [-1, 0, 0], material: wall}\n"
             "  - {type: plane, point_m: [0, %g, 0], normal: [0, 1, 0], material: wall}\n"
             "  - {type: plane, point_m: [0, %g, 0], normal: [0, -1, 0], material: wall}\n"
             "  - {type: box, lo_m: [%g, %g, %g], hi_m: [%g, %g, 0], material: wall}\n"
             "  - {type: box, lo_m: [%g, %g, %g], hi_m: [%g, %g, 0], material: wall}\n"
             "  - {type: box, lo_m: [%g, %g, %g], hi_m: [%g, %g, 0], material: wall}\n"
             "  - {type: box, lo_m: [%g, %g, %g], hi_m: [%g, %g, 0], material: wall}\n"
             "insert:\n"
             "  - {name: fill, type: box, lo_m: [%g, %g, 0.0005], hi_m: [%g, %g, 0.12], count: %ld,\n"
             "     radius: {radius_m: %g}, material: beads}\n",
             s, -h, h, -h, h,
             -h - t, -h - t, -t, -o, h + t,
             o, -h - t, -t, h + t, h + t,
             -o, -h - t, -t, o, -o,
             -o, o, -t, o, h + t,
             -h, -h, h, h, n1, 0.5 * d0);
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_dem_case *c = NULL;
    int rc = mdl_dem_case_open_string(m, "hopper.yaml", text, ".", &c);
    if (!rc) rc = mdl_dem_case_init(m, c);
    if (rc) {
        printf("case: %s\n", mdl_ctx_errmsg(m));
        mdl_dem_case_close(&c);
        mdl_ctx_free(&m);
        return NAN;
    }
    dem_ctx *d = mdl_dem_case_get_ctx(c);
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    double M = 0;
    for (size_t i = 0; i < v.n; i++) M += v.m[i];
    *mass_total = M;
    /* discharged mass = mass removed below the floor; least-squares slope over 10 %..45 % */
    double St = 0, Sm = 0, Stt = 0, Stm = 0;
    long nfit = 0;
    const long chunk = (long)ceil(0.005 / dem_ctx_get_dt(d));
    for (int k = 0; k < 400; k++) {
        dem_ctx_step(d, chunk);
        double lost;
        dem_ctx_get_lost(d, &lost);
        const double f = lost / M, tt = dem_ctx_get_time(d);
        if (f >= 0.10 && f <= 0.45) {
            St += tt;
            Sm += lost;
            Stt += tt * tt;
            Stm += tt * lost;
            nfit++;
        }
        if (f > 0.45) break;
    }
    const double rate = (nfit * Stm - St * Sm) / (nfit * Stt - St * St);
    printf("s = %g: %zu particles, %.4g kg, dt %.3g s, t = %.3f s, %ld points in the fit: "
           "W = %.5g kg/s\n", s, v.n, M, dem_ctx_get_dt(d), dem_ctx_get_time(d), nfit, rate);
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    return nfit >= 5 ? rate : NAN;
}

int main(int argc, char **argv)
{
    const long n1 = argc > 1 ? atol(argv[1]) : 20000;
    double M1, M2;
    const double W2 = run(2.0, n1, &M2);
    const double W1 = run(1.0, n1, &M1);
    const double g = 9.80665;
    const double C1 = W1 / (sqrt(g) * pow(D - k_bev * d0, 2.5));
    const double C2 = W2 / (sqrt(g) * pow(D - k_bev * 2 * d0, 2.5));
    printf("raw ratio W(2)/W(1) = %.4f (Beverloo with k = %.1f: %.4f); C rho_b = %.1f, %.1f kg/m3\n",
           W2 / W1, k_bev, pow((D - 2 * k_bev * d0) / (D - k_bev * d0), 2.5), C1, C2);
    EXPECT_REL(M2, M1, 0.01, "coarse grained: the same mass (count / s^3)");
    EXPECT_REL(C2, C1, 0.10, "Beverloo bulk constant C rho_b at s = 2 vs s = 1");
    return check_summary();
}
