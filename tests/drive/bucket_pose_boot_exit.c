/* A bucket's pose is continuous where it leaves the boot wrap (and enters it), with the take-up
 * lowered by its travel u.
 *
 * Why: with travel u the legs reach u below the nominal tangent points (drive_path_eval_u: the
 * "leg extensions", z in [-u, 0)). The span grid covers z in [0, H] with fixed ends, and the pose
 * (drive_get_bucket_pose) interpolated the deflection at z < 0 from grid index -1, i.e. it read
 * the state entry before the span block: the bucket jumped sideways by that value (~ u, 2.2 mm)
 * and tilted by ~0.03 rad in one step as it crossed z = 0. In the coupled shaped-boot scooping run
 * the jump moved a bucket full of spheres without work: 3.7-6.8 J of elastic energy appeared per
 * passage and the DEM's dissipation counter ran negative (docs/coupled-run.md).
 *
 * Check: the validation elevator's drive alone at 20 Hz (0.39 m/s), gravity take-up at 120 N
 * (travel printed, asserted > 0.5 mm so the extensions exist), bucket 0 followed every 0.2 ms from
 * the down leg through the boot wrap to z = 0.2 m on the up leg. Asserted at every look:
 *   - position step |dp| <= |v| dt (1.05) + 2e-6 m: no jump (the defect: 2 mm in one look);
 *   - angle step <= |omega| dt (1.05) + 1e-4 rad;
 * and the bucket passed both extensions (z < 0 seen on both legs). */
#include "drive_test.h"
#include "check.h"

#include <math.h>

int main(void)
{
    drive_params p = dt_machine();
    p.takeup = "gravity";
    p.takeup_force_N = 120;
    drive_ctx *c = NULL;
    if (drive_ctx_create(&p, &c)) {
        EXPECT_TRUE(0, "drive_ctx_create");
        return check_summary();
    }
    const double f = 20, v = f / 50.0 * 0.985;
    drive_set_initial_speed(c, v);
    if (drive_ctx_init(c)) {
        EXPECT_TRUE(0, drive_ctx_errmsg(c));
        return check_summary();
    }
    double ts[1] = {0}, fs[1] = {f};
    drive_set_schedule(c, 1, ts, fs);
    /* bucket 0's place: advance until it is on the down leg above the boot, then follow it */
    const double dt = 2e-4;
    double t = 0, pos[3], vel[3], ang, om;
    drive_get_bucket_pose(c, 0, pos, &ang, vel, &om);
    int guard = 0;
    while (!(pos[0] > 0 && pos[2] > 0.05 && pos[2] < 0.15) && guard++ < 200000) {
        t += 5 * dt;
        dt_advance(c, t);
        drive_get_bucket_pose(c, 0, pos, &ang, vel, &om);
    }
    drive_outputs o;
    drive_get_outputs(c, &o);
    printf("take-up travel %.3f mm, start at t = %.3f s, z = %.3f m\n", 1e3 * o.takeup_travel_m, t,
           pos[2]);
    EXPECT_TRUE(o.takeup_travel_m > 5e-4, "take-up travel > 0.5 mm (the leg extensions exist)");
    double max_dp = 0, max_da = 0, worst_z = 0;
    int below_down = 0, below_up = 0, bad_p = 0, bad_a = 0, n = 0;
    for (;;) {
        double p0[3] = {pos[0], pos[1], pos[2]}, a0 = ang, sp0 = hypot(vel[0], vel[2]), om0 = fabs(om);
        t += dt;
        dt_advance(c, t);
        drive_get_bucket_pose(c, 0, pos, &ang, vel, &om);
        n++;
        const double dp = hypot(pos[0] - p0[0], pos[2] - p0[2]);
        const double sp = fmax(sp0, hypot(vel[0], vel[2]));
        const double da = fabs(remainder(ang - a0, 2 * M_PI)), w = fmax(om0, fabs(om));
        if (dp > 1.05 * sp * dt + 2e-6) bad_p++;
        if (da > 1.05 * w * dt + 1e-4) bad_a++;
        if (dp / (sp * dt) > max_dp) max_dp = dp / (sp * dt), worst_z = pos[2];
        if (da > max_da) max_da = da;
        if (pos[2] < 0 && fabs(fabs(pos[0]) - p.drum_radius_m) < 3e-3) {
            if (pos[0] > 0) below_down++;
            else below_up++;
        }
        if (pos[0] < 0 && pos[2] > 0.2) break;
        if (n > 100000) break;
    }
    printf("%d looks: largest |dp| / (|v| dt) %.4f (at z = %.4f m), largest angle step %.3e rad; "
           "looks in the extensions: down %d, up %d\n", n, max_dp, worst_z, max_da, below_down,
           below_up);
    EXPECT_TRUE(below_down > 0 && below_up > 0, "the bucket passed both leg extensions (z < 0)");
    EXPECT_TRUE(bad_p == 0, "no position jump: |dp| <= 1.05 |v| dt + 2 um at every look");
    EXPECT_TRUE(bad_a == 0, "no angle jump: |d angle| <= 1.05 |omega| dt + 1e-4 rad at every look");
    drive_ctx_free(&c);
    return check_summary();
}
