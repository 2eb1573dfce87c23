/* A cube8 clump (edge 10 mm, members r = 2.5 mm, ABS) dropped tilted and spinning from 15 mm
 * onto a steel plane comes to rest on a face: the four lowest members at one height (within
 * 1 % of r: the Hertz overlaps under the weight are equal) and one edge of the cube vertical
 * within 1 degree; kinetic energy at rest below 1e-6 of the energy it had. The energy account
 * closes all along: kinetic (body translation + rotation) + potential + elastic + dissipated
 * stays at its initial value within 1e-3 of the energy involved -- the tolerance of
 * dem.energy.account_closes_impacts_and_settling_pile (velocity Verlet's own O(dt^2) error in
 * the gravity work; the clump's contact work is booked exactly). Also: the momentum getter
 * counts the body once, and a member's mass is its share (shares add up to the body mass). */
#include <dem/dem.h>
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>

#include "check.h"
#include "dem_mats.h"

int main(void)
{
    int a, b;
    dem_ctx *ctx = test_ctx_abs_steel(&a, &b);
    dem_pair p = dem_pair_default();
    p.restitution = 0.3;
    p.mu_s = 0.5;
    p.mu_r = 0.02;
    p.rolling = "cdt";
    dem_pair_set(ctx, a, a, &p);
    dem_pair_set(ctx, a, b, &p);
    const double pt[3] = {0, 0, 0}, nn[3] = {0, 0, 1};
    int plane;
    dem_part_create_plane(ctx, pt, nn, b, &plane);
    double o[8][3], r[8];
    size_t n;
    dem_clump_preset("cube8", 0.01, 0, o, r, 8, &n);
    dem_clump_template t = {.name = "cube8", .n = n, .offset_m = (const double(*)[3])o,
                            .radius_m = r, .material = a};
    int type;
    EXPECT_CODE(dem_clump_type_add(ctx, &t, &type), DEM_OK, "cube8 type");
    const double ax[3] = {1 / sqrt(14.0), 2 / sqrt(14.0), 3 / sqrt(14.0)}, ang = 0.7;
    dem_clump c = {.type = type, .x_m = {0, 0, 0.015},
                   .q = {cos(ang / 2), sin(ang / 2) * ax[0], sin(ang / 2) * ax[1],
                         sin(ang / 2) * ax[2]},
                   .v_m_s = {0.05, 0, 0}, .w_rad_s = {5, -3, 2}};
    long bi;
    EXPECT_CODE(dem_clump_add(ctx, &c, 1, &bi), DEM_OK, "add the cube");
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    dem_clump_props pr;
    dem_clump_type_get_props(ctx, type, &pr);
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    double msum = 0;
    for (size_t i = 0; i < v.n; i++) msum += v.m[i];
    EXPECT_REL(msum, pr.mass_kg, 1e-12, "member mass shares add up to the body mass");
    double P[3];
    dem_ctx_get_momentum(ctx, P);
    EXPECT_REL(P[0], pr.mass_kg * 0.05, 1e-12, "momentum counts the body once");

    dem_energy e;
    dem_ctx_get_energy(ctx, &e);
    const double E0 = e.kinetic_J + e.rotational_J + e.potential_J + e.elastic_J;
    const double Erest = pr.mass_kg * 9.80665 * 0.005;
    const double Einv = E0 - Erest;
    double worst = 0;
    const long chunk = 2000;
    for (int k = 0; k < 140; k++) {
        dem_ctx_step(ctx, chunk);
        dem_ctx_get_energy(ctx, &e);
        const double bal = e.kinetic_J + e.rotational_J + e.potential_J + e.elastic_J +
                           e.dissipated_J - E0;
        if (fabs(bal) > fabs(worst)) worst = bal;
    }
    printf("t = %g s, %ld steps of %g s: kinetic %.3g J, rotational %.3g J, dissipated %.6g J, "
           "worst balance error %.3g J of %.6g J involved\n", dem_ctx_get_time(ctx),
           (long)dem_ctx_get_step(ctx), dem_ctx_get_dt(ctx), e.kinetic_J, e.rotational_J,
           e.dissipated_J, worst, Einv);
    EXPECT_ABS(worst / Einv, 0.0, 1e-3, "energy account closes (relative to the energy involved)");
    EXPECT_TRUE(e.dissipated_J > 0.9 * Einv, "the drop's energy went into dissipation");
    EXPECT_ABS((e.kinetic_J + e.rotational_J) / Einv, 0.0, 1e-6, "at rest");
    /* on a face: four lowest members at one height, a cube edge vertical */
    dem_particle_get_view(ctx, &v);
    double z[8];
    for (size_t i = 0; i < v.n; i++) z[i] = v.z[i];
    for (int i = 0; i < 8; i++)
        for (int j = i + 1; j < 8; j++)
            if (z[j] < z[i]) {
                double tt = z[i];
                z[i] = z[j];
                z[j] = tt;
            }
    printf("member heights: %.6g %.6g %.6g %.6g | %.6g ... m\n", z[0], z[1], z[2], z[3], z[4]);
    EXPECT_ABS(z[3] - z[0], 0.0, 0.01 * r[0], "four lowest members at one height [m]");
    EXPECT_ABS(z[0], r[0], 0.01 * r[0], "they rest on the plane (z = r less the overlap) [m]");
    EXPECT_TRUE(z[4] - z[3] > 0.004, "the other four 5 mm higher");
    dem_clump cb;
    dem_clump_get(ctx, bi, &cb);
    double best = 0;
    const double qw = cb.q[0], qx = cb.q[1], qy = cb.q[2], qz = cb.q[3];
    const double zrow[3] = {2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx),
                            1 - 2 * (qx * qx + qy * qy)}; /* world z of the template axes */
    for (int k = 0; k < 3; k++) best = fmax(best, fabs(zrow[k]));
    EXPECT_ABS(acos(fmin(best, 1.0)) * 180 / M_PI, 0.0, 1.0, "a cube edge vertical [deg]");
    dem_ctx_free(&ctx);
    return check_summary();
}
