/* Members of one clump never produce a contact, whatever their overlap:
 *  (a) a cube8 of heavily overlapping members (r = 0.35 a) alone in zero gravity, moving fast
 *      enough for several neighbour-list rebuilds with re-sorting: no contact ever, momentum
 *      and kinetic energy unchanged (to 1e-12), no dissipation;
 *  (b) two touching cube8 bodies (r = a/4) face to face with 1 um overlap: exactly the 4
 *      member pairs across the faces are in contact (none inside a body), and a free sphere
 *      touching one member adds exactly one. */
#include <dem/dem.h>
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>

#include "check.h"
#include "dem_mats.h"

static dem_ctx *setup(void)
{
    int id;
    dem_ctx *ctx = test_ctx_abs(&id);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    p.mu_s = 0.5;
    dem_pair_set(ctx, id, id, &p);
    const double g0[3] = {0, 0, 0};
    dem_ctx_set_gravity(ctx, g0);
    return ctx;
}

int main(void)
{
    const double a = 0.01;
    {
        dem_ctx *ctx = setup();
        double o[8][3], r[8];
        size_t n;
        dem_clump_preset("cube8", a, 0.35 * a, o, r, 8, &n);
        dem_clump_template t = {.name = "fat", .n = n, .offset_m = (const double(*)[3])o,
                                .radius_m = r};
        int type;
        dem_clump_type_add(ctx, &t, &type);
        dem_clump c = {.type = type, .q = {0.9, 0.1, -0.3, 0.2}, .v_m_s = {3, -1, 2},
                       .w_rad_s = {40, 10, -25}};
        dem_clump_add(ctx, &c, 1, NULL);
        EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
        dem_energy e0, e;
        dem_ctx_get_energy(ctx, &e0);
        long maxc = dem_ctx_get_contacts(ctx);
        for (int k = 0; k < 200; k++) {
            dem_ctx_step(ctx, 20);
            long cc = dem_ctx_get_contacts(ctx);
            if (cc > maxc) maxc = cc;
        }
        dem_ctx_get_energy(ctx, &e);
        double P[3];
        dem_ctx_get_momentum(ctx, P);
        dem_clump_props pr;
        dem_clump_type_get_props(ctx, type, &pr);
        printf("(a) %ld rebuilds, max contacts %ld, kinetic %.9g -> %.9g J\n",
               dem_ctx_get_rebuilds(ctx), maxc, e0.kinetic_J + e0.rotational_J,
               e.kinetic_J + e.rotational_J);
        EXPECT_TRUE(dem_ctx_get_rebuilds(ctx) >= 3, "several list rebuilds (with re-sorting)");
        EXPECT_TRUE(maxc == 0, "no contact between members of one body, ever");
        EXPECT_REL(e.kinetic_J + e.rotational_J, e0.kinetic_J + e0.rotational_J, 1e-12,
                   "kinetic energy unchanged");
        EXPECT_REL(P[0], 3 * pr.mass_kg, 1e-12, "momentum unchanged");
        EXPECT_ABS(e.dissipated_J, 0.0, 1e-15, "nothing dissipated [J]");
        dem_ctx_free(&ctx);
    }
    {
        dem_ctx *ctx = setup();
        double o[8][3], r[8];
        size_t n;
        dem_clump_preset("cube8", a, 0, o, r, 8, &n);
        dem_clump_template t = {.name = "cube8", .n = n, .offset_m = (const double(*)[3])o,
                                .radius_m = r};
        int type;
        dem_clump_type_add(ctx, &t, &type);
        const double d = 0.5 * a - 0.5e-6;
        dem_clump c1 = {.type = type, .x_m = {-d, 0, 0}, .q = {1, 0, 0, 0}};
        dem_clump c2 = {.type = type, .x_m = {d, 0, 0}, .q = {1, 0, 0, 0}};
        dem_clump_add(ctx, &c1, 0, NULL);
        dem_clump_add(ctx, &c2, 0, NULL);
        /* a free sphere touching the top member (+x, +y, +z corner of body 2) from above */
        dem_particle s = {.x_m = {d + 0.25 * a, 0.25 * a, 0.25 * a + 2 * 0.25 * a - 1e-6},
                          .radius_m = 0.25 * a};
        dem_particle_add(ctx, &s, 0, NULL);
        EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
        printf("(b) contacts at init: %ld\n", dem_ctx_get_contacts(ctx));
        EXPECT_TRUE(dem_ctx_get_contacts(ctx) == 5,
                    "4 member pairs across the faces + 1 sphere-member contact, none within a body");
        dem_ctx_free(&ctx);
    }
    return check_summary();
}
