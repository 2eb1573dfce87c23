/* A restart records each pair's contact law and its parameters (format version 3): resumed into
 * a case whose pair has another law, or the same law with another parameter, it is refused,
 * naming the pair, the law or the parameter key and both values; into the same case it reads.
 * The reference is the case itself (what was written must come back as the case has it), not
 * the restart code's own tables. */
#include <stdio.h>
#include <unistd.h>

#include <dem/dem.h>
#include <dem/io.h>

#include "check.h"

static dem_ctx *make(const char *law, double w)
{
    dem_ctx *ctx = NULL;
    dem_ctx_create(&ctx);
    dem_material m = {.name = "soft", .density_kg_m3 = 2500, .E_Pa = 1e7, .nu = 0.3};
    int mat = -1;
    dem_material_add(ctx, &m, &mat);
    dem_pair p = dem_pair_default();
    p.rolling = "cdt";
    p.law = law;
    p.law_param[0] = w;
    if (dem_pair_set(ctx, mat, mat, &p)) printf("pair: %s\n", dem_ctx_errmsg(ctx));
    dem_ctx_set_max_impact_speed(ctx, 0.1);
    dem_particle a = {.x_m = {-0.0011, 0, 0}, .radius_m = 0.001};
    dem_particle b = {.x_m = {0.0011, 0, 0}, .radius_m = 0.001};
    int64_t id;
    dem_particle_add(ctx, &a, 1, &id);
    dem_particle_add(ctx, &b, 1, &id);
    if (dem_ctx_init(ctx)) printf("init: %s\n", dem_ctx_errmsg(ctx));
    return ctx;
}

int main(void)
{
    const char *path = "restart_law_test.h5";
    dem_ctx *w = make("jkr", 0.05);
    dem_ctx_step(w, 10);
    EXPECT_CODE(dem_io_restart_write(w, path), DEM_OK, "a JKR case's restart is written");
    dem_ctx_free(&w);

    dem_ctx *same = make("jkr", 0.05);
    EXPECT_CODE(dem_io_restart_read(same, path), DEM_OK, "read into the same case");
    dem_ctx_free(&same);

    dem_ctx *hm = make("hertz_mindlin", 0);
    EXPECT_CODE(dem_io_restart_read(hm, path), DEM_E_INPUT, "refused into a Hertz-Mindlin case");
    EXPECT_HAS(dem_ctx_errmsg(hm), "contact law 'jkr' in the restart, 'hertz_mindlin' in the case",
               "names both laws");
    EXPECT_HAS(dem_ctx_errmsg(hm), "'soft'-'soft'", "names the pair");
    dem_ctx_free(&hm);

    dem_ctx *w2 = make("jkr", 0.06);
    EXPECT_CODE(dem_io_restart_read(w2, path), DEM_E_INPUT, "refused with another work of adhesion");
    EXPECT_HAS(dem_ctx_errmsg(w2), "jkr.surface_energy_J_m2 = 0.050000000000000003 in the restart",
               "names the parameter and its value");
    dem_ctx_free(&w2);
    unlink(path);
    return check_summary();
}
