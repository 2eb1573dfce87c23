/* Time step: Rayleigh step of eq 2.14, the default 20 % fraction, and the refusals of init
 * (fraction > 1; fewer than 10 steps per Hertz contact at the largest impact speed). */
#include <dem/dem.h>

#include <math.h>
#include <stdio.h>

#include "check.h"
#include "dem_mats.h"

static dem_ctx *abs_bed(void)
{
    int id;
    dem_ctx *ctx = test_ctx_abs(&id);
    dem_pair p = dem_pair_default();
    dem_pair_set(ctx, id, id, &p);
    dem_particle a = {.x_m = {0, 0, 0}, .radius_m = 0.003};
    dem_particle_add(ctx, &a, 1, NULL);
    return ctx;
}

int main(void)
{
    /* T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), R = 3 mm, ABS of Table 6.1 */
    const double tr = M_PI * 0.003 * sqrt(1780 / 8.89e8) / (0.1631 * 0.35 + 0.8766);
    dem_ctx *ctx = abs_bed();
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init with the default step");
    EXPECT_REL(dem_ctx_get_rayleigh_dt(ctx), tr, 1e-12, "Rayleigh step, eq 2.14");
    EXPECT_REL(dem_ctx_get_dt(ctx), 0.2 * tr, 1e-12, "default dt = 20 % of T_R");
    dem_ctx_free(&ctx);

    ctx = abs_bed();
    dem_ctx_set_dt_fraction(ctx, 1.5);
    EXPECT_CODE(dem_ctx_init(ctx), DEM_E_UNSTABLE, "fraction 1.5 refused");
    EXPECT_HAS(dem_ctx_errmsg(ctx), "1.50 x the Rayleigh step", "message gives the ratio");
    dem_ctx_free(&ctx);

    /* a fraction of 0.9 is stable by Rayleigh, but at 50 m/s impacts a Hertz contact of two
     * 3 mm ABS spheres lasts t_c = 2.87 (m*^2/(R* E*^2 v))^(1/5) ~ 2.6 T_R: < 10 steps */
    ctx = abs_bed();
    dem_ctx_set_dt_fraction(ctx, 0.9);
    dem_ctx_set_max_impact_speed(ctx, 50.0);
    EXPECT_CODE(dem_ctx_init(ctx), DEM_E_UNSTABLE, "too few steps per contact refused");
    EXPECT_HAS(dem_ctx_errmsg(ctx), "steps per Hertz contact", "message names the criterion");
    EXPECT_HAS(dem_ctx_errmsg(ctx), "impact 50 m/s", "message gives the impact speed");
    dem_ctx_free(&ctx);

    ctx = abs_bed();
    EXPECT_CODE(dem_ctx_set_dt(ctx, NAN), DEM_E_INPUT, "NaN dt refused");
    EXPECT_CODE(dem_ctx_set_gravity_preset(ctx, "venus"), DEM_E_INPUT, "unknown gravity preset");
    EXPECT_HAS(dem_ctx_errmsg(ctx), "earth, mars, moon", "message lists the presets");
    EXPECT_CODE(dem_ctx_set_gravity_preset(ctx, "moon"), DEM_OK, "moon preset");
    double g[3];
    dem_ctx_get_gravity(ctx, g);
    EXPECT_REL(g[2], -1.62, 1e-12, "moon gravity");
    dem_particle bad = {.x_m = {0.001, 0, 0}, .radius_m = 0.003};
    EXPECT_CODE(dem_particle_add(ctx, &bad, 1, NULL), DEM_E_INPUT, "overlapping particle refused");
    EXPECT_HAS(dem_ctx_errmsg(ctx), "overlaps particle 1", "message names the other particle");
    dem_ctx_free(&ctx);
    return check_summary();
}
