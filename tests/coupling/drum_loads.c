/* The particles' torques on the drum parts reach the drive (cpl_settings.drum_part,
 * drive_set_drum_loads). The drum parts stand for the belt on the drums; what the particles do
 * to them the drive must feel, or the motor never pays (or gets) that work (29 J of 189 J electric
 * input in 1.5 s of shaped-boot scooping at 1.58 m/s).
 *
 * Check: the validation elevator running at 0.79 m/s (40 Hz), no buckets in the DEM, 38 ABS
 * spheres (G scaled by 0.01, stated) laid at rest in two rows across the top of the head drum:
 * the belt on the drum drags them along, so the drum part does work on them. Over 0.12 s:
 *  - the drum work is positive and not small (> 0.5 mJ: the spheres are brought to belt speed);
 *  - exchange: drum_work + load_work = 0 within 2 % of the drum work (the drive's external
 *    work from the drum torque matches the DEM's; a wrong sign would give 200 %, no feed
 *    100 %);
 *  - the audit residual within 2 % of the electric input;
 *  - with drum_loads_reported_only the drive sees nothing (load_work 0 within 1e-9 J) and the
 *    drum work is an input of the balance (drum_work_is_input). */
#include "check.h"
#include "sim_testing.h"
#include "cpl_fixture.h"

#include <mdl/elevator.h>

static int run(int reported_only, cpl_energy *e)
{
    drive_ctx *drv = NULL;
    dem_ctx *d = NULL;
    int mp = 0, mb = 0, first = -1;
    int rc = fix_drive_dem(1, &drv, &d, &mp, &mb);
    const drive_params *P = drv ? drive_get_params(drv) : NULL;
    mdl_ctx *m = NULL; /* the drums' builder */
    mdl_ctx_create(&m);
    const double cover = 0.002, rad = 0.003;
    if (!rc) rc = mdl_drums_build(m, d, P->drum_radius_m, P->head_height_m, cover, 0.12, mb,
                                  &first);
    /* two rows across the drum's top, 5 degrees either side of the apex, 0.01 mm clear */
    const double R = P->drum_radius_m + cover + rad + 1e-5;
    for (int row = 0; !rc && row < 2; row++)
        for (int k = 0; !rc && k < 19; k++) {
            const double th = (row ? 5.0 : -5.0) * M_PI / 180;
            dem_particle p = {.x_m = {R * sin(th), -0.054 + k * 0.006, P->head_height_m + R * cos(th)},
                              .radius_m = rad, .material = mp};
            rc = dem_particle_add(d, &p, 0, NULL);
        }
    mdl_ctx_free(&m);
    if (rc) {
        fprintf(stderr, "set-up: %s\n", d ? dem_ctx_errmsg(d) : "");
        dem_ctx_free(&d);
        drive_ctx_free(&drv);
        return -1;
    }
    cpl_settings s = cpl_settings_default();
    s.buckets_in_dem = 0;
    s.bucket_material = mb;
    s.drum_part[0] = first + MDL_DRUM_BOOT;
    s.drum_part[1] = first + MDL_DRUM_HEAD;
    cpl_sim *sim = NULL;
    rc = cpl_sim_create(d, drv, &s, &sim);
    if (!rc) rc = cpl_sim_set_drum_loads_reported_only(sim, reported_only);
    if (!rc) rc = cpl_sim_init(sim);
    if (!rc) rc = cpl_sim_advance_to(sim, 0.12);
    if (rc) fprintf(stderr, "cpl: %s\n", cpl_sim_errmsg(sim));
    if (!rc) cpl_sim_get_energy(sim, e);
    cpl_sim_free(&sim);
    return rc;
}

int main(void)
{
    cpl_energy e, r;
    if (run(0, &e) || run(1, &r)) {
        EXPECT_TRUE(0, "coupled runs");
        return check_summary();
    }
    printf("fed: drum work %.6g J, load work %.6g J, exchange %.3g J, residual %.3g J of %.5g J "
           "electric\nreported only: drum work %.6g J, load work %.3g J, residual %.3g J\n",
           e.drum_work_J, e.load_work_J, e.exchange_J, e.residual_J, e.electric_in_J,
           r.drum_work_J, r.load_work_J, r.residual_J);
    EXPECT_TRUE(e.drum_work_J > 5e-4, "the belt on the head drum does work on the spheres");
    EXPECT_ABS(e.exchange_J / e.drum_work_J, 0, 0.02, "(drum work + load work) / drum work, fed");
    EXPECT_TRUE(!e.drum_work_is_input, "fed: the drum work is not an input of the balance");
    EXPECT_ABS(e.relative, 0, 0.02, "audit residual / electric input, fed");
    EXPECT_ABS(r.load_work_J, 0, 1e-9, "reported only: the drive sees no load work (J)");
    EXPECT_TRUE(r.drum_work_is_input, "reported only: the drum work is an input");
    EXPECT_ABS(r.relative, 0, 0.02, "audit residual / electric input, reported only");
    return check_summary();
}
