/* The contact mass of a clump member is the whole body's mass (docs/clumps.md, "Contact mass":
 * the convention of LAMMPS/LIGGGHTS granular pair styles with rigid bodies, mass_rigid, and of
 * Kruggel-Emden et al. 2008), so Tsuji's damping -2 sqrt(5/6) beta sqrt(S_n m*) v_n of a member
 * contact is that of a sphere of the body's mass. Checked by two impacts on a steel plane at
 * 0.5 m/s without gravity (the rebound is then the law's alone), e = 0.5 (damping "exact"):
 *
 * 1. A dumbbell (two ABS spheres r = 2 mm, centres 4 mm apart) falling along its axis: one
 *    member hits, the contact normal passes through the centre of mass, so the body moves as a
 *    point mass M on that contact -- the situation the law's m* = M is made for -- and the
 *    normal velocity ratio must be e within 2 %. (With the member's share, M/2, the damping is
 *    sqrt(1/2) of that and the ratio 0.60.)
 * 2. A cube8 (edge 10 mm, r = 2.5 mm) face-down: all four lower members hit at once, each
 *    carries M/4 of the body, with a damping made for m* = M: the body's rebound is that of a
 *    single Hertz contact of mass M/4 with damping ratio 2 beta (sqrt(M / (M/4)) = 2). The
 *    reference is the dimensionless 1-DOF law x'' = -x^(3/2) - c x^(1/4) x', c = -sqrt(5) 2 beta
 *    (material.c's scaling), integrated here by RK4 to 1e-9; tolerance 2 %. (With the member's
 *    share M/8 the damping ratio would be beta / sqrt(2).) The face-down body must not turn:
 *    |w| < 1e-6 rad/s. */
#include <dem/dem.h>
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>

#include "check.h"
#include "dem_mats.h"

/* Restitution of x'' = -x^1.5 - c x^0.25 x' from x = 0, x' = 1 (the force clipped at 0, as the
 * law's: the contact ends when the force vanishes or the overlap closes). */
static double restitution_1dof(double c)
{
    double x = 0, v = 1;
    const double h = 1e-5;
#define ACC(X, V) (((X) > 0) ? fmin(0.0, -pow((X), 1.5) - c * pow((X), 0.25) * (V)) : 0.0)
    for (long k = 0; k < 100000000; k++) {
        const double a1 = ACC(x, v);
        const double x2 = x + 0.5 * h * v, v2 = v + 0.5 * h * a1, a2 = ACC(x2, v2);
        const double x3 = x + 0.5 * h * v2, v3 = v + 0.5 * h * a2, a3 = ACC(x3, v3);
        const double x4 = x + h * v3, v4 = v + h * a3, a4 = ACC(x4, v4);
        x += h / 6 * (v + 2 * v2 + 2 * v3 + v4);
        v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
        if (x <= 0 || (v < 0 && ACC(x, v) == 0.0)) break;
    }
#undef ACC
    return -v;
}

/* Drop body `type` at v0 onto the plane z = 0 from its pose; returns the rebound ratio
 * -Vz(after)/Vz(before) and the largest |w| seen. */
static double drop(int members, double *wmax)
{
    int a, b;
    dem_ctx *ctx = test_ctx_abs_steel(&a, &b);
    const double g0[3] = {0, 0, 0};
    dem_ctx_set_gravity(ctx, g0);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    p.mu_s = 0.5;
    dem_pair_set(ctx, a, a, &p);
    dem_pair_set(ctx, a, b, &p);
    const double pt[3] = {0, 0, 0}, nn[3] = {0, 0, 1};
    int plane;
    dem_part_create_plane(ctx, pt, nn, b, &plane);
    double o[8][3], r[8];
    size_t n;
    if (members == 8) {
        dem_clump_preset("cube8", 0.01, 0, o, r, 8, &n);
    } else {
        n = 2;
        o[0][0] = o[0][1] = o[1][0] = o[1][1] = 0;
        o[0][2] = -0.002;
        o[1][2] = 0.002;
        r[0] = r[1] = 0.002;
    }
    dem_clump_template t = {.name = "body", .n = n, .offset_m = (const double(*)[3])o,
                            .radius_m = r, .material = a};
    int type;
    EXPECT_CODE(dem_clump_type_add(ctx, &t, &type), DEM_OK, "type");
    const double v0 = 0.5;
    /* the lowest members 0.1 mm above the plane */
    const double z0 = members == 8 ? 0.005 + 1e-4 : 0.004 + 1e-4;
    dem_clump c = {.type = type, .x_m = {0, 0, z0}, .q = {1, 0, 0, 0}, .v_m_s = {0, 0, -v0}};
    EXPECT_CODE(dem_clump_add(ctx, &c, 1, NULL), DEM_OK, "add");
    dem_ctx_set_dt(ctx, 2e-7);
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    dem_clump s;
    double wm = 0;
    for (int k = 0; k < 4000; k++) {
        dem_ctx_step(ctx, 20);
        dem_clump_get(ctx, 0, &s);
        const double ww = sqrt(s.w_rad_s[0] * s.w_rad_s[0] + s.w_rad_s[1] * s.w_rad_s[1] +
                               s.w_rad_s[2] * s.w_rad_s[2]);
        if (ww > wm) wm = ww;
        if (s.v_m_s[2] > 0 && s.x_m[2] > z0) break; /* left the plane */
    }
    dem_clump_get(ctx, 0, &s);
    printf("%s: t = %g s, V after = (%g, %g, %g) m/s\n", members == 8 ? "cube8" : "dumbbell",
           dem_ctx_get_time(ctx), s.v_m_s[0], s.v_m_s[1], s.v_m_s[2]);
    dem_ctx_free(&ctx);
    *wmax = wm;
    return s.v_m_s[2] / v0;
}

int main(void)
{
    double beta;
    EXPECT_CODE(dem_damping_beta("exact", 0.5, &beta), DEM_OK, "beta of e = 0.5");
    const double e1 = restitution_1dof(-sqrt(5.0) * beta);
    EXPECT_REL(e1, 0.5, 1e-4, "the 1-DOF reference gives the law's e for beta (check of it)");
    const double e4 = restitution_1dof(-sqrt(5.0) * 2.0 * beta);
    printf("beta %.6f; 1-DOF restitution: %.6f at beta, %.6f at 2 beta, %.6f at beta/sqrt2\n",
           beta, e1, e4, restitution_1dof(-sqrt(5.0) * beta / sqrt(2.0)));
    double w1, w8;
    const double r2 = drop(2, &w1);
    EXPECT_REL(r2, 0.5, 0.02, "dumbbell along its axis: rebound ratio = e (m* = body mass)");
    const double r8 = drop(8, &w8);
    EXPECT_REL(r8, e4, 0.02, "cube8 face-down: rebound ratio of mass M/4 with damping of M");
    EXPECT_ABS(w8, 0.0, 1e-6, "cube8 face-down does not turn [rad/s]");
    return check_summary();
}
