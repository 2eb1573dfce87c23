/* The time-step check counts a clump member's own mass: dem_ctx_init refuses fewer than 10
 * steps per Hertz contact at the largest impact speed, and a member carries only its share of
 * the body mass (for the fat cube8, r = 0.35 a, 0.49 of its sphere's), so its contacts are
 * 0.49^0.4 = 0.75 as long as a sphere's of its radius. At the largest impact speed a free
 * sphere of the member's radius is allowed (found by stepping the speed up by 5 %), the fat
 * clump is refused with DEM_E_UNSTABLE, and the message names the member and the clump type. */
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
        /* the step check uses a member's own mass share: at the largest impact speed a
         * free sphere of the member's radius allows, the fat cube8 (members of 0.49 of their
         * sphere's mass) is refused, naming the member */
        double vmax = 0;
        for (double v = 0.01; v < 1e4; v *= 1.05) {
            dem_ctx *ctx = setup();
            dem_ctx_set_max_impact_speed(ctx, v);
            dem_particle s = {.radius_m = 0.35 * a};
            dem_particle_add(ctx, &s, 0, NULL);
            int rc = dem_ctx_init(ctx);
            dem_ctx_free(&ctx);
            if (rc) break;
            vmax = v;
        }
        dem_ctx *ctx = setup();
        dem_ctx_set_max_impact_speed(ctx, vmax);
        double o[8][3], r[8];
        size_t n;
        dem_clump_preset("cube8", a, 0.35 * a, o, r, 8, &n);
        dem_clump_template t = {.name = "fat", .n = n, .offset_m = (const double(*)[3])o,
                                .radius_m = r};
        int type;
        dem_clump_type_add(ctx, &t, &type);
        dem_clump c = {.type = type, .q = {1, 0, 0, 0}};
        dem_clump_add(ctx, &c, 0, NULL);
        printf("largest impact speed a sphere allows: %g m/s\n", vmax);
        EXPECT_CODE(dem_ctx_init(ctx), DEM_E_UNSTABLE, "the clump is refused at that speed");
        EXPECT_HAS(dem_ctx_errmsg(ctx), "member 0 of clump type 'fat'", "naming the member");
        dem_ctx_free(&ctx);
    }
    return check_summary();
}
