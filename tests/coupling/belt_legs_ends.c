/* Where a span bends inward next to a drum, the belt's leg part there leaves the drum
 * tangentially (coupling/src/lib/belt_legs.c, end_on_tangent). The drive's span ends at the
 * drum's tangent point whatever its deflection; the chord from there to the first grid point
 * then cuts into the drum's belt face and meets it at a thin re-entrant wedge that both surfaces
 * run into (a sphere carried in was pressed 1.47 R deep in shaped-boot scooping at 1.58 m/s).
 *
 * Check: the validation elevator at 40 Hz with the belt legs, no buckets, one idle sphere; the
 * span loads of the drive set from outside (the legs' own feed off): 20 N inward at the first
 * and the last grid point of both legs; 0.3 s. Then, for the four end segments:
 *  - the span is bent inward there (> 2 mm at the grid point next to the drum);
 *  - the segment's face passes through that grid point's face point (within 20 um: the parts
 *    are placed from the state at the start of the last interval, which is read after it; the
 *    spans swing by up to ~1 m/s, one step is 1e-5 s);
 *  - its line is tangent to the drum's belt-face circle (distance from the drum axis = r + face
 *    within 1 um), and the tangent point lies on the leg's side, between the drum's axis height
 *    and the grid point (the other tangent from the same point runs inside the loop);
 *  - the segment's end at the drum is the tangent point (within 20 um), so its end face lies
 *    along the drum's radius, inside the drum;
 *  - the plain chord would have cut into the drum (by more than 0.2 mm);
 *  - and with 120 N at the boot end of the down leg, which presses the span's first grid point
 *    onto the drum (the drive's drum support holds it on the pitch circle to within load /
 *    stiffness), the end segment's face still stays outside the drum's belt face (its nearest
 *    approach to the axis >= r + face - 1 um); the chord from the pressed point cut 0.8 mm in. */
#include "check.h"
#include "sim_testing.h"
#include "cpl_fixture.h"

#include <math.h>

static int scenario(double load_N, int pressed);

int main(void)
{
    if (scenario(20, 0) || scenario(120, 1)) EXPECT_TRUE(0, "coupled runs");
    return check_summary();
}

static int scenario(double load_N, int pressed)
{
    drive_ctx *drv = NULL;
    dem_ctx *d = NULL;
    int mp = 0, mb = 0;
    const double g0[3] = {0, 0, 0};
    int rc = fix_drive_dem(1, &drv, &d, &mp, &mb) || dem_ctx_set_gravity(d, g0);
    const dem_particle idle = {.x_m = {1, 0, -1}, .radius_m = 0.003, .material = mp};
    if (!rc) rc = dem_particle_add(d, &idle, 0, NULL);
    if (rc || !drv) return -1;
    const drive_params *P = drive_get_params(drv);
    const double r = P->drum_radius_m, H = P->head_height_m, face = 0.002, back = 0.030;
    const int M = P->n_span_points;
    cpl_settings s = fix_legs_settings(mb, face, back);
    cpl_sim *sim = NULL;
    rc = cpl_sim_create(d, drv, &s, &sim);
    if (!rc) rc = cpl_sim_set_drum_loads_reported_only(sim, 1); /* the span loads below stay */
    if (!rc) rc = cpl_sim_init(sim);
    double fn[2 * 64] = {0}, along[2] = {0, 0};
    /* +x on the up leg (x = -r) and -x on the down leg (x = +r) is inward */
    if (pressed) fn[M] = -load_N; /* the down leg's first grid point only */
    else fn[0] = fn[M - 1] = load_N, fn[M] = fn[2 * M - 1] = -load_N;
    if (!rc) rc = drive_set_span_loads(cpl_sim_get_drive(sim), along, fn);
    if (!rc) rc = cpl_sim_advance_to(sim, 0.3);
    if (rc) {
        fprintf(stderr, "cpl: %s\n", cpl_sim_errmsg(sim));
        cpl_sim_free(&sim);
        return -1;
    }
    int first = -1, per = 0;
    cpl_sim_get_leg_parts(sim, &first, &per);
    EXPECT_CODE(per, M + 1, "segments per leg");
    double u = 0;
    drive_get_drum_state(cpl_sim_get_drive(sim), NULL, NULL, &u);
    const double rho = r + face;
    for (int leg = pressed ? 1 : 0; leg < 2; leg++) {
        double z[66], w[66];
        drive_get_span_state(cpl_sim_get_drive(sim), leg, z, w, NULL, NULL);
        const double osgn = leg == 0 ? -1 : 1;
        for (int end = 0; end < (pressed ? 1 : 2); end++) {
            const int g = end == 0 ? 1 : M, seg = end == 0 ? 0 : M;
            const double zc = end == 0 ? -u : H;
            const double px = osgn * r + w[g] + osgn * face, pz = z[g];
            double pos[3], R[9];
            dem_part_get_pose(cpl_sim_get_dem(sim), first + leg * per + seg, pos, R);
            /* the face: the box centre moved out by half its depth along the face normal
             * (local x times the leg's outward sign); its line runs along local z */
            const double n[2] = {osgn * R[0], osgn * R[6]}, t[2] = {R[2], R[8]};
            const double fx = pos[0] + 0.5 * back * n[0], fz = pos[2] + 0.5 * back * n[1];
            /* distance of P from the face line, of the drum axis from it, the tangent point */
            const double dP = fabs((px - fx) * n[0] + (pz - fz) * n[1]);
            const double dA = fabs((0 - fx) * n[0] + (zc - fz) * n[1]);
            const double sT = (0 - fx) * t[0] + (zc - fz) * t[1];
            const double xT = fx + sT * t[0], zT = fz + sT * t[1];
            /* the plain chord from the drum's tangent point (osgn rho, zc) to P: its nearest
             * approach to the drum axis */
            const double cx = osgn * rho, cz = zc, ex = px - cx, ez = pz - cz, el = hypot(ex, ez);
            double dmin = 1e9;
            for (int k = 0; k <= 200; k++) {
                const double q = k / 200.0;
                dmin = fmin(dmin, hypot(cx + q * ex, cz + q * ez - zc));
            }
            printf("%s leg, %s end: w = %+.3f mm; face through P to %.2g m, axis distance %.6f "
                   "m (rho %.6f), tangent point (%.4f, %.4f) m; the chord would reach %.3f mm "
                   "into the drum (chord length %.4f m)\n", leg ? "down" : "up",
                   end ? "head" : "boot", 1e3 * w[g], dP, dA, rho, xT, zT, 1e3 * (rho - dmin),
                   el);
            /* the face segment's nearest approach to the drum axis */
            double fmin_d = 1e9;
            for (int k = -100; k <= 100; k++) {
                const double q = 0.5 * H / (M + 1) * k / 100.0;
                fmin_d = fmin(fmin_d, hypot(fx + q * t[0], fz + q * t[1] - zc));
            }
            if (pressed) {
                const double dP0 = hypot(osgn * r + w[g], pz - zc);
                printf("pressed: the grid point %.4f mm from the axis (pitch radius %.4f mm); the "
                       "face's nearest approach %.4f mm (belt face %.4f mm)\n", 1e3 * dP0,
                       1e3 * r, 1e3 * fmin_d, 1e3 * rho);
                EXPECT_TRUE(dP0 < r + 1e-4, "the grid point is pressed onto the drum");
                EXPECT_TRUE(fmin_d > rho - 1e-6, "the end segment stays outside the drum");
                continue;
            }
            EXPECT_TRUE(osgn * w[g] < -0.002, "the span is bent inward next to the drum");
            EXPECT_ABS(dP, 0, 2e-5, "the end segment's face passes through its grid point (m)");
            EXPECT_ABS(dA, rho, 1e-6, "the face line is tangent to the drum's belt face (m)");
            EXPECT_TRUE(osgn * xT > 0, "the tangent point is on the leg's side");
            EXPECT_TRUE(end == 0 ? zT > zc && zT < pz : zT < zc && zT > pz,
                        "the tangent point lies between the drum axis and the grid point");
            const double hs = 0.5 * H / (M + 1), sgn = end == 0 ? -1 : 1; /* the drum's end */
            const double endx = fx + sgn * hs * t[0], endz = fz + sgn * hs * t[1];
            EXPECT_ABS(hypot(endx - xT, endz - zT), 0, 2e-5,
                       "the segment ends at the tangent point (m)");
            EXPECT_TRUE(rho - dmin > 2e-4, "the plain chord would cut into the drum");
        }
    }
    cpl_sim_free(&sim);
    return 0;
}
