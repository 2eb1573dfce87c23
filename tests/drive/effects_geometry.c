/* No effect carries one machine's geometry. Two checks against a power balance, not against the
 * effects' own formulas:
 *  - drum_bending resists with a force F_0 at each drum's belt, so in steady running it costs a
 *    mechanical power 2 F_0 v whatever the drum: on the rig (r = 0.125 m) and on the same
 *    machine with drums of twice the radius (gear ratio doubled: the same belt speed), the
 *    extra electric power must agree (a lever arm fixed at the rig's radius gives half on the
 *    larger drums);
 *  - air_drag with no area and a machine whose bucket face is unknown (an STL bucket) is refused
 *    at the first advance, naming the effect and the key to give. */
#include "drive_test.h"
#include "check.h"

#include <string.h>

static double extra_power(drive_params p, double F0)
{
    double P[2];
    for (int on = 0; on < 2; on++) {
        drive_ctx *c = NULL;
        drive_ctx_create(&p, &c);
        drive_set_initial_speed(c, 0.98);
        drive_ctx_init(c);
        if (on) drive_set_effect(c, "drum_bending", 1), drive_set_effect_param(c, "drum_bending",
                                                                              "constant_force_N", F0),
                drive_set_effect_param(c, "drum_bending", "tension_coefficient", 0);
        double ts[1] = {0}, fs[1] = {50};
        drive_set_schedule(c, 1, ts, fs);
        drive_outputs o = dt_mean_outputs(c, 1.0, 40, 0.01, NULL);
        P[on] = o.power_W;
        if (on) printf("r = %.3f m: belt %.4f m/s, electric power %.3f W, with bending %.3f W\n",
                       p.drum_radius_m, o.belt_speed_m_s, P[0], P[1]);
        drive_ctx_free(&c);
    }
    return P[1] - P[0];
}

int main(void)
{
    drive_params p = dt_machine();
    const double F0 = 20;
    const double d1 = extra_power(p, F0);
    drive_params q = p;
    q.belt_length_m += 2 * M_PI * p.drum_radius_m; /* the loop around drums of 2 r */
    q.drum_radius_m = 2 * p.drum_radius_m;
    q.gear_ratio = 2 * p.gear_ratio;
    q.head_inertia_kg_m2 *= 16, q.boot_inertia_kg_m2 *= 16; /* same drums, scaled */
    const double d2 = extra_power(q, F0);
    printf("extra electric power: %.3f W (r) vs %.3f W (2 r), ratio %.4f\n", d1, d2, d2 / d1);
    EXPECT_TRUE(d1 > 2 * F0 * 0.9, "2 F_0 v at least (the losses behind it add)");
    EXPECT_REL(d2, d1, 0.03, "the same bending power on drums of twice the radius");

    drive_params s = p;
    s.bucket_frontal_area_m2 = 0; /* an STL bucket: no face */
    drive_ctx *c = NULL;
    drive_ctx_create(&s, &c);
    drive_set_initial_speed(c, 0.98);
    drive_ctx_init(c);
    drive_set_effect(c, "air_drag", 1);
    EXPECT_CODE(drive_advance_to(c, 0.01), DRIVE_E_INPUT, "air drag with no area refused");
    EXPECT_HAS(drive_ctx_errmsg(c), "effect air_drag", "names the effect");
    EXPECT_HAS(drive_ctx_errmsg(c), "frontal_area_m2", "names the key to give");
    drive_set_effect_param(c, "air_drag", "frontal_area_m2", 0.01);
    EXPECT_CODE(drive_advance_to(c, 0.01), DRIVE_OK, "with the area given it runs");
    drive_ctx_free(&c);
    return check_summary();
}
