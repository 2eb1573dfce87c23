/* The energy account closes: the dissipation reported by dem_ctx_get_energy equals the
 * mechanical energy the particles lose, for (1) a head-on impact with damping (after
 * separation: the kinetic energy lost, 1/2 m* v^2 (1 - e^2)), (2) an oblique impact with
 * sliding and rolling friction, and (3) a pile settling in a box of plane walls, where
 * kinetic + potential + elastic + dissipated stays at its initial value. Tolerance 1e-3 of the
 * energy involved: what is left is velocity Verlet's own energy error, O(dt^2). */
#include <dem/dem.h>

#include <math.h>
#include <stdio.h>

#include "check.h"
#include "dem_mats.h"

static dem_ctx *setup(double e, double mu_s, double mu_r, const char *rolling, int gravity)
{
    int a, b;
    dem_ctx *ctx = test_ctx_abs_steel(&a, &b);
    dem_pair p = dem_pair_default();
    p.restitution = e;
    p.mu_s = mu_s;
    p.mu_r = mu_r;
    p.rolling = rolling;
    dem_pair_set(ctx, a, a, &p);
    dem_pair_set(ctx, a, b, &p);
    if (!gravity) {
        double g0[3] = {0, 0, 0};
        dem_ctx_set_gravity(ctx, g0);
    }
    return ctx;
}

static double mech(const dem_ctx *ctx, double *diss)
{
    dem_energy en;
    dem_ctx_get_energy(ctx, &en);
    *diss = en.dissipated_J;
    return en.kinetic_J + en.rotational_J + en.potential_J + en.elastic_J;
}

int main(void)
{
    const double R = 0.003;
    /* (1) head-on, e = 0.5, and (2) oblique with sliding and rolling friction */
    for (int k = 0; k < 2; k++) {
        dem_ctx *ctx = setup(0.5, k ? 0.4 : 0.0, k ? 0.05 : 0.0, k ? "cdt" : "none", 0);
        dem_particle p1 = {.x_m = {-R - 1e-5, 0, 0}, .v_m_s = {0.5, k ? 0.3 : 0, 0}, .radius_m = R};
        dem_particle p2 = {.x_m = {R + 1e-5, 0, k ? 0.5 * R : 0}, .v_m_s = {-0.5, 0, 0},
                           .w_rad_s = {0, k ? 40.0 : 0, 0}, .radius_m = R};
        dem_particle_add(ctx, &p1, 1, NULL);
        dem_particle_add(ctx, &p2, 1, NULL);
        dem_ctx_init(ctx);
        double d0, e0 = mech(ctx, &d0);
        dem_ctx_step(ctx, 4000);
        double d1, e1 = mech(ctx, &d1);
        printf("impact %d: mechanical energy %.6g -> %.6g J, dissipated %.6g J, contacts now %ld\n",
               k, e0, e1, d1, dem_ctx_get_contacts(ctx));
        EXPECT_TRUE(d1 > 0.2 * e0, "the impact dissipates energy");
        EXPECT_ABS(e0 - e1, d1, 1e-3 * e0, k ? "oblique impact: energy lost = dissipated"
                                              : "head-on impact: energy lost = dissipated");
        if (!k) {
            const double m = 1780 * 4.0 / 3.0 * M_PI * R * R * R;
            EXPECT_REL(d1, 0.25 * m * 1.0 * (1 - 0.25), 0.01,
                       "head-on: dissipated = 1/2 m* v^2 (1 - e^2)");
        }
        dem_ctx_free(&ctx);
    }
    /* (3) 125 spheres settling in a box of five plane walls */
    dem_ctx *ctx = setup(0.49, 0.4, 0.021, "cdt", 1);
    int steel;
    dem_material_find(ctx, "steel", &steel);
    const double L = 0.04;
    const double planes[5][6] = {{0, 0, 0, 0, 0, 1}, {0, 0, 0, 1, 0, 0}, {L, 0, 0, -1, 0, 0},
                                 {0, 0, 0, 0, 1, 0}, {0, L, 0, 0, -1, 0}};
    for (int q = 0; q < 5; q++) dem_part_create_plane(ctx, planes[q], planes[q] + 3, steel, NULL);
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 5; j++)
            for (int l = 0; l < 5; l++) {
                dem_particle p = {.x_m = {0.006 + 0.007 * i, 0.006 + 0.007 * j, 0.005 + 0.0075 * l},
                                  .v_m_s = {0.05 * (i - 2), 0.03 * (j - 2), 0},
                                  .radius_m = R};
                dem_particle_add(ctx, &p, 1, NULL);
            }
    dem_ctx_set_threads(ctx, 2);
    if (dem_ctx_init(ctx)) printf("init: %s\n", dem_ctx_errmsg(ctx));
    double d0, e0 = mech(ctx, &d0);
    dem_ctx_step(ctx, 40000);
    double d1, e1 = mech(ctx, &d1);
    printf("pile: mechanical energy %.6g -> %.6g J, dissipated %.6g J, contacts %ld\n", e0, e1,
           d1, dem_ctx_get_contacts(ctx));
    EXPECT_TRUE(dem_ctx_get_contacts(ctx) > 20 && d1 > 0.2 * e0, "the pile is in contact and has lost energy");
    EXPECT_ABS(e0 - e1, d1, 1e-3 * (e0 - e1), "settling pile: energy lost = dissipated");
    dem_ctx_free(&ctx);
    return check_summary();
}
