/* Spheres inside the belt loop leave the DEM (cpl_legs_take_inside): there the belt runs onto
 * the drums and would drag them into the nip between its back and the drum, where two rigid
 * surfaces close on a sphere (a fed boot at 1.58 m/s stopped with a sphere 2.09 R deep in the
 * up leg's last belt segment at the head). The validation elevator at 40 Hz, the belt legs in
 * the DEM, no buckets; 3 groups of 10 ABS spheres at rest at z0 = 0.8 m:
 *   A inside the loop (between the legs' inner faces, within the belt's width),
 *   B beside the belt (between the legs, |y| beyond the belt's half width),
 *   C outside the loop (beyond the down leg's outer face).
 * After 0.02 s: A taken out (dem_ctx_get_taken: 10 spheres and their mass, exact), B and C
 * still there; the energy the audit carries out with A equals what free fall conserves,
 * sum m g z0, within 1e-6 (the removal books 1/2 m v^2 + m g z at the moment it happens); the
 * audit closes within 1 % of the electric input. */
#include "check.h"
#include "cpl_fixture.h"

#include <math.h>

int main(void)
{
    drive_ctx *drv = NULL;
    dem_ctx *d = NULL;
    int mp = 0, mb = 0;
    int rc = fix_drive_dem(0, &drv, &d, &mp, &mb);
    const drive_params *P = drv ? drive_get_params(drv) : NULL;
    const double face = 0.002, back = 0.030, rad = 0.003, z0 = 0.8;
    double mA = 0;
    for (int grp = 0; !rc && grp < 3; grp++)
        for (int k = 0; !rc && k < 10; k++) {
            double x = -0.05 + 0.01 * k, y = 0.01;
            if (grp == 1) y = 0.075;                               /* beside the 0.12 m belt */
            if (grp == 2) x = P->drum_radius_m + face + 0.02 + 0.007 * k; /* outside */
            dem_particle p = {.x_m = {x, y, z0 + 0.007 * grp}, .radius_m = rad, .material = mp};
            int64_t id;
            rc = dem_particle_add(d, &p, 0, &id);
            if (!rc && grp == 0) mA += 4.0 / 3.0 * M_PI * rad * rad * rad * 1780;
        }
    if (rc) {
        fprintf(stderr, "set-up: %s\n", d ? dem_ctx_errmsg(d) : "");
        return 1;
    }
    cpl_settings s = fix_legs_settings(mb, face, back);
    cpl_sim *sim = NULL;
    rc = cpl_sim_create(d, drv, &s, &sim);
    if (!rc) rc = cpl_sim_init(sim);
    if (!rc) rc = cpl_sim_advance_to(sim, 0.02);
    if (rc) fprintf(stderr, "cpl: %s\n", cpl_sim_errmsg(sim));
    EXPECT_CODE(rc, CPL_OK, "coupled run");
    double taken_kg = 0;
    const long taken = dem_ctx_get_taken(d, &taken_kg);
    cpl_energy e;
    cpl_sim_get_energy(sim, &e);
    double gv[3];
    dem_ctx_get_gravity(d, gv);
    const double U0 = -mA * gv[2] * z0;
    printf("taken %ld spheres, %.9g kg (group A %.9g kg); %zu left; carried out %.9g J, m g z0 "
           "%.9g J; audit residual %.3g of electric in %.4g J\n", taken, taken_kg, mA,
           dem_particle_count(d), e.carried_out_J, U0, e.residual_J, e.electric_in_J);
    EXPECT_TRUE(taken == 10, "the 10 spheres inside the loop are taken out");
    EXPECT_REL(taken_kg, mA, 1e-12, "their mass");
    EXPECT_TRUE(dem_particle_count(d) == 20, "beside the belt and outside the loop they stay");
    EXPECT_REL(e.carried_out_J, U0, 1e-6, "energy carried out = m g z0 (free fall conserves)");
    EXPECT_ABS(e.relative, 0, 0.01, "audit residual / electric input");
    cpl_sim_free(&sim);
    return check_summary();
}
