/* The belt on the legs as DEM parts (cpl_settings.belt_legs): they move with the belt and what
 * the particles do to them reaches the drive. With the belt only on the drums, spheres cross the
 * belt's plane between them (300-580 of 10 000 in the shaped-boot scooping at 1.58 m/s) and
 * are crushed at the boot drum by the back plates.
 *
 * Check (a classic of rigid-body mechanics): a sphere set at rest on a belt moving at V slides
 * until its contact point moves with the belt, then rolls; with no rolling resistance the
 * friction impulse J gives v = J / m and omega R = 5 J / (2 m), so v + omega R = V ends at
 * v = 2 V / 7, and the belt's work on it is V J = 2 m V^2 / 7. The validation elevator at 40 Hz
 * (drive coupled, no buckets in the DEM), 38 ABS spheres (G scaled by 0.01) laid at rest on the
 * down leg's belt face in two rows, gravity turned to -x (pressing them onto the belt, nothing
 * along it), sphere-belt friction 0.54, no rolling friction. Over 0.12 s (the slip ends after
 * 2 V / (7 mu g) = 0.043 s):
 *  - every sphere's speed along the leg = 2 V / 7 within 2 % (V: the leg's mean node speed);
 *  - the legs' work = 2 V^2 m_total / 7 within 3 %;
 *  - exchange: leg work + the drive's load work = 0 within 2 % of the leg work (no feed gives
 *    100 %, a flipped sign 200 %); the audit residual within 2 % of the electric input;
 *  - with drum_loads_reported_only the drive sees nothing (load work 0 within 1e-9 J) and the
 *    legs' work is an input (drum_work_is_input). */
#include "check.h"
#include "sim_testing.h"
#include "cpl_fixture.h"

#include <math.h>

typedef struct {
    cpl_energy e;
    double v_min, v_max, V, m_tot;
} result;

static int run(int reported_only, result *out)
{
    drive_ctx *drv = NULL;
    dem_ctx *d = NULL;
    int mp = 0, mb = 0;
    const double g[3] = {-9.81, 0, 0};
    int rc = fix_drive_dem(0, &drv, &d, &mp, &mb) || dem_ctx_set_gravity(d, g);
    const drive_params *P = drv ? drive_get_params(drv) : NULL;
    const double face = 0.002, rad = 0.003;
    const double x = P ? P->drum_radius_m + face + rad + 1e-5 : 0;
    for (int row = 0; !rc && row < 2; row++)
        for (int k = 0; !rc && k < 19; k++) {
            dem_particle p = {.x_m = {x, -0.0585 + k * 0.0065, 0.9 + 0.05 * row},
                              .radius_m = rad, .material = mp};
            rc = dem_particle_add(d, &p, 0, NULL);
        }
    if (rc) {
        fprintf(stderr, "set-up: %s\n", d ? dem_ctx_errmsg(d) : "");
        dem_ctx_free(&d);
        drive_ctx_free(&drv);
        return -1;
    }
    cpl_settings s = fix_legs_settings(mb, face, 0.030);
    cpl_sim *sim = NULL;
    rc = cpl_sim_create(d, drv, &s, &sim);
    if (!rc) rc = cpl_sim_set_drum_loads_reported_only(sim, reported_only);
    if (!rc) rc = cpl_sim_init(sim);
    if (!rc) rc = cpl_sim_advance_to(sim, 0.12);
    if (rc) fprintf(stderr, "cpl: %s\n", cpl_sim_errmsg(sim));
    if (!rc) {
        cpl_sim_get_energy(sim, &out->e);
        drive_get_span_state(cpl_sim_get_drive(sim), 1, NULL, NULL, NULL, &out->V);
        dem_particle_view pv;
        dem_particle_get_view(d, &pv);
        out->v_min = 1e9, out->v_max = -1e9, out->m_tot = 0;
        for (size_t i = 0; i < pv.n; i++) {
            const double v = -pv.vz[i]; /* down the leg */
            out->v_min = fmin(out->v_min, v), out->v_max = fmax(out->v_max, v);
            out->m_tot += pv.m[i];
        }
        if (pv.n != 38) out->v_min = NAN; /* a sphere lost */
    }
    cpl_sim_free(&sim);
    return rc;
}

int main(void)
{
    result a, b;
    if (run(0, &a) || run(1, &b)) {
        EXPECT_TRUE(0, "coupled runs");
        return check_summary();
    }
    const double v27 = 2 * a.V / 7;
    printf("belt on the down leg at %.5f m/s: spheres %.5f .. %.5f m/s (2 V / 7 = %.5f); leg work "
           "%.6g J (2 m V^2 / 7 = %.6g J), load work %.6g J, exchange %.3g J, residual %.3g J of "
           "%.5g J\nreported only: leg work %.6g J, load work %.3g J, residual %.3g J\n",
           a.V, a.v_min, a.v_max, v27, a.e.leg_work_J, 2 * a.m_tot * a.V * a.V / 7,
           a.e.load_work_J, a.e.exchange_J, a.e.residual_J, a.e.electric_in_J, b.e.leg_work_J,
           b.e.load_work_J, b.e.residual_J);
    EXPECT_REL(a.v_min, v27, 0.02, "slowest sphere rolls at 2 V / 7 (m/s)");
    EXPECT_REL(a.v_max, v27, 0.02, "fastest sphere rolls at 2 V / 7 (m/s)");
    EXPECT_REL(a.e.leg_work_J, 2 * a.m_tot * a.V * a.V / 7, 0.03, "belt work 2 m V^2 / 7 (J)");
    EXPECT_ABS(a.e.exchange_J / a.e.leg_work_J, 0, 0.02, "(leg work + load work) / leg work, fed");
    EXPECT_ABS(a.e.relative, 0, 0.02, "audit residual / electric input, fed");
    EXPECT_ABS(b.e.load_work_J, 0, 1e-9, "reported only: the drive sees no load work (J)");
    EXPECT_TRUE(b.e.drum_work_is_input, "reported only: the leg work is an input");
    EXPECT_ABS(b.e.relative, 0, 0.02, "audit residual / electric input, reported only");
    return check_summary();
}
