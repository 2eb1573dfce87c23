/* The pile reading of the angle of repose (mdl_labtest_repose_read) recovers the angle of a
 * constructed cone of spheres. The cone: 3 mm spheres in columns on a hexagonal grid of spacing
 * 2 R over a tray of radius 0.09 m, each column's top at the cone surface z = h0 - r tan(alpha)
 * (no lower than a 2-layer bed) plus a uniform grain-scale jitter of +-0.4 R, filled downwards
 * in steps of 2 R (hidden under their column's top). Exact answer: alpha.
 *   - alpha = 20, 30, 35 deg within 0.5 deg (the jitter is +-0.4 R over a flank ~ 20 R long:
 *     a slope error ~ 0.1 deg per sector), and the error within 4 standard errors;
 *   - the standard error is the sectors' spread / sqrt(n_sectors), > 0 with jitter;
 *   - a lopsided pile (30 deg on one half, 20 deg on the other) reads ~25 deg with a sector
 *     spread > 3 deg: the spread reports what one line would hide;
 *   - a flat bed cannot be read (MDL_E_NOCONV), 2 sectors are refused (MDL_E_INPUT). */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <mdl/ctx.h>

#include "check.h"

#define DEG (M_PI / 180.0)
#define NMAX 200000

static double X[NMAX], Y[NMAX], Z[NMAX], RR[NMAX];

/* LCG in [0, 1): deterministic jitter without global RNG state in the library under test */
static double urand(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* a cone of angle a1 for azimuth < 0 (y < 0) and a2 for y >= 0 */
static size_t build(double a1, double a2, double jitter, int flat)
{
    const double R = 0.003, Rt = 0.09, h0 = 0.045;
    unsigned long seed = 12345;
    size_t n = 0;
    for (int i = -40; i <= 40; i++)
        for (int j = -40; j <= 40; j++) {
            const double x = 2 * R * (i + 0.5 * (j & 1)), y = 2 * R * j * sqrt(3) / 2;
            const double r = hypot(x, y);
            if (r > Rt - R) continue;
            const double ta = tan(y < 0 ? a1 : a2);
            double top = flat ? 3 * R : fmax(3 * R, h0 - r * ta);
            top += jitter * R * (2 * urand(&seed) - 1);
            for (double z = top; z > R * 0.99 && n < NMAX; z -= 2 * R)
                X[n] = x, Y[n] = y, Z[n] = z, RR[n] = R, n++;
        }
    return n;
}

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_lab_repose_result r;
    const double al[3] = {20, 30, 35};
    for (int k = 0; k < 3; k++) {
        size_t n = build(al[k] * DEG, al[k] * DEG, 0.4, 0);
        EXPECT_CODE(mdl_labtest_repose_read(m, X, Y, Z, RR, n, 0.09, NULL, &r), MDL_OK,
                    mdl_ctx_errmsg(m));
        printf("     cone %.0f deg (%zu spheres): %.3f +- %.3f deg (sector sd %.3f, %d sectors, "
               "%ld flank tops; pooled %.3f +- %.3f)\n", al[k], n, r.angle_rad / DEG,
               r.angle_sd_rad / DEG, r.sector_sd_rad / DEG, r.n_sectors, r.n_surface,
               r.pooled_angle_rad / DEG, r.pooled_sd_rad / DEG);
        EXPECT_ABS(r.angle_rad / DEG, al[k], 0.5, "cone angle read from the visible tops");
        EXPECT_TRUE(r.angle_sd_rad > 0, "jittered tops give a sector spread");
        EXPECT_TRUE(fabs(r.angle_rad / DEG - al[k]) < 4 * r.angle_sd_rad / DEG,
                    "error within 4 standard errors");
        EXPECT_TRUE(r.n_sectors == 8, "all 8 sectors read");
    }
    size_t n = build(30 * DEG, 20 * DEG, 0.4, 0);
    EXPECT_CODE(mdl_labtest_repose_read(m, X, Y, Z, RR, n, 0.09, NULL, &r), MDL_OK,
                mdl_ctx_errmsg(m));
    printf("     lopsided 30/20 deg: %.3f +- %.3f deg, sector sd %.3f deg\n", r.angle_rad / DEG,
           r.angle_sd_rad / DEG, r.sector_sd_rad / DEG);
    EXPECT_ABS(r.angle_rad / DEG, 25, 1.5, "lopsided pile reads the mean of its halves");
    EXPECT_TRUE(r.sector_sd_rad / DEG > 3, "lopsided pile: sector spread > 3 deg");
    n = build(0, 0, 0.4, 1);
    EXPECT_CODE(mdl_labtest_repose_read(m, X, Y, Z, RR, n, 0.09, NULL, &r), MDL_E_NOCONV,
                "a flat bed has no flank");
    mdl_lab_repose_read_opts o = mdl_lab_repose_read_default();
    o.n_sectors = 2;
    n = build(30 * DEG, 30 * DEG, 0.4, 0);
    EXPECT_CODE(mdl_labtest_repose_read(m, X, Y, Z, RR, n, 0.09, &o, &r), MDL_E_INPUT,
                "2 sectors refused");
    mdl_ctx_free(&m);
    return check_summary();
}
