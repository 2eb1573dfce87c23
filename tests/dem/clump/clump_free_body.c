/* A torque-free asymmetric clump (five spheres of three sizes, I1 < I2 < I3 all distinct) in
 * zero gravity, 1e5 steps:
 *  - kinetic energy and angular momentum conserved to 1e-6 (relative) -- the free rotation is
 *    the implicit midpoint rule, which conserves both exactly, so round-off is what remains;
 *  - the intermediate-axis instability (Dzhanibekov effect): spun about the intermediate axis
 *    with a 1e-3 perturbation, the body flips over and over (the intermediate-axis component of
 *    L changes sign), and the time between flips matches the analytic period of the Euler top,
 *    T = 4 K(k) / lambda (Landau & Lifshitz, Mechanics, section 37: k^2 = (I2 - I1)(2E I3 - M^2)
 *    / ((I3 - I2)(M^2 - 2E I1)), lambda^2 = (I3 - I2)(M^2 - 2E I1)/(I1 I2 I3), for M^2 > 2E I2;
 *    indices 1 and 3 swapped otherwise) within 1e-3 (the scheme is second order: at
 *    dt w = 2e-3 the period error is ~1e-5; 1e-3 leaves room for the crossing interpolation);
 *  - spun about the smallest or the largest axis with the same perturbation, it never flips;
 *  - the centre of mass moves uniformly (x = x0 + v t to 1e-10 m: round-off of 1e5 additions at x ~ 0.2 m). */
#include <dem/dem.h>
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>

#include <gsl/gsl_sf_ellint.h>

#include "check.h"

#define STEPS 100000
#define EVERY 10

static double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void rotate(const double q[4], const double v[3], double o[3])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                         2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                         2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    for (int a = 0; a < 3; a++) o[a] = R[3 * a] * v[0] + R[3 * a + 1] * v[1] + R[3 * a + 2] * v[2];
}

/* Run with spin Omega about principal axis `ax` plus eps about the other two. Returns the number
 * of sign changes of the L component along that axis; *period gets the mean time between every
 * second change (one full period of the motion), *T_an the analytic period. */
static int run(int ax, double *period, double *T_an, double *dE, double *dL, double *dx)
{
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    dem_material m = {.name = "soft", .density_kg_m3 = 1000, .G_Pa = 1e6, .nu = 0.3};
    int id;
    dem_material_add(ctx, &m, &id);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    dem_pair_set(ctx, id, id, &p);
    const double g0[3] = {0, 0, 0};
    dem_ctx_set_gravity(ctx, g0);
    dem_ctx_set_dt(ctx, 1e-4);
    dem_ctx_set_max_impact_speed(ctx, 0.01);
    const double a = 0.01;
    double o[5][3] = {{-2 * a, 0, 0}, {2 * a, 0, 0}, {0, -1.2 * a, 0}, {0, 1.2 * a, 0},
                      {0, 0, 0.8 * a}};
    double r[5] = {a, a, 0.9 * a, 0.9 * a, 0.7 * a};
    dem_clump_template t = {.name = "asym", .n = 5, .offset_m = (const double(*)[3])o,
                            .radius_m = r, .material = id};
    int type;
    EXPECT_CODE(dem_clump_type_add(ctx, &t, &type), DEM_OK, "type");
    dem_clump_props pr;
    dem_clump_type_get_props(ctx, type, &pr);
    const double Omega = 20.0, eps = 0.02;
    dem_clump c = {.type = type, .x_m = {0.1, 0.2, 0.3}, .q = {1, 0, 0, 0},
                   .v_m_s = {0.01, -0.02, 0.005}};
    for (int k = 0; k < 3; k++)
        for (int q = 0; q < 3; q++) c.w_rad_s[q] += (k == ax ? Omega : eps) * pr.axes[k][q];
    long bi;
    EXPECT_CODE(dem_clump_add(ctx, &c, 1, &bi), DEM_OK, "add body");
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    dem_energy e0;
    dem_ctx_get_energy(ctx, &e0);
    double L0[3];
    dem_clump_get_angular_momentum(ctx, bi, L0);
    const double I1 = pr.inertia_kg_m2[0], I2 = pr.inertia_kg_m2[1], I3 = pr.inertia_kg_m2[2];
    const double E = e0.rotational_J, M2 = dot(L0, L0);
    {
        double i1 = I1, i3 = I3;
        if (M2 < 2 * E * I2) { /* the motion circles the smallest axis: swap the roles */
            i1 = I3;
            i3 = I1;
        }
        const double k2 = (I2 - i1) * (2 * E * i3 - M2) / ((i3 - I2) * (M2 - 2 * E * i1));
        const double lam = sqrt((i3 - I2) * (M2 - 2 * E * i1) / (I1 * I2 * I3));
        *T_an = 4.0 * gsl_sf_ellint_Kcomp(sqrt(k2), GSL_PREC_DOUBLE) / lam;
    }
    double prev = 0, tc[64];
    int nc = 0;
    double maxdE = 0, maxdL = 0;
    for (long s = 0; s <= STEPS; s += EVERY) {
        if (s) dem_ctx_step(ctx, EVERY);
        dem_clump b;
        dem_clump_get(ctx, bi, &b);
        double L[3], axw[3];
        dem_clump_get_angular_momentum(ctx, bi, L);
        rotate(b.q, pr.axes[ax], axw);
        const double comp = dot(L, axw), t = dem_ctx_get_time(ctx);
        if (s && (comp > 0) != (prev > 0) && nc < 64)
            tc[nc++] = t - dem_ctx_get_dt(ctx) * EVERY * comp / (comp - prev);
        prev = comp;
        dem_energy e;
        dem_ctx_get_energy(ctx, &e);
        maxdE = fmax(maxdE, fabs(e.rotational_J + e.kinetic_J - e0.rotational_J - e0.kinetic_J) /
                                (e0.rotational_J + e0.kinetic_J));
        double d[3] = {L[0] - L0[0], L[1] - L0[1], L[2] - L0[2]};
        maxdL = fmax(maxdL, sqrt(dot(d, d) / M2));
        if (s == STEPS) {
            double err = 0;
            for (int q = 0; q < 3; q++) err = fmax(err, fabs(b.x_m[q] - (c.x_m[q] + c.v_m_s[q] * t)));
            *dx = err;
        }
    }
    *dE = maxdE;
    *dL = maxdL;
    *period = 0;
    if (nc >= 3) *period = 2.0 * (tc[nc - 1] - tc[0]) / (nc - 1);
    printf("axis %d: I = %.6g %.6g %.6g kg m2, %d flips in %g s, period %.6g s (analytic %.6g s),"
           " max |dE|/E %.3g, max |dL|/|L| %.3g\n", ax, I1, I2, I3, nc, STEPS * 1e-4, *period,
           *T_an, maxdE, maxdL);
    dem_ctx_free(&ctx);
    return nc;
}

int main(void)
{
    double T, Tan, dE, dL, dx;
    int flips = run(1, &T, &Tan, &dE, &dL, &dx);
    EXPECT_TRUE(flips >= 3, "intermediate axis: the body flips (>= 3 sign changes in 10 s)");
    EXPECT_REL(T, Tan, 1e-3, "intermediate axis: flip period vs 4 K(k) / lambda");
    EXPECT_ABS(dE, 0.0, 1e-6, "intermediate axis: kinetic energy conserved over 1e5 steps");
    EXPECT_ABS(dL, 0.0, 1e-6, "intermediate axis: angular momentum conserved over 1e5 steps");
    EXPECT_ABS(dx, 0.0, 1e-10, "centre of mass moves uniformly (round-off of 1e5 sums) [m]");
    for (int ax = 0; ax < 3; ax += 2) {
        flips = run(ax, &T, &Tan, &dE, &dL, &dx);
        EXPECT_TRUE(flips == 0, ax ? "largest axis: stable, no flip" : "smallest axis: stable, no flip");
        EXPECT_ABS(dE, 0.0, 1e-6, "stable axis: kinetic energy conserved");
        EXPECT_ABS(dL, 0.0, 1e-6, "stable axis: angular momentum conserved");
    }
    return check_summary();
}
