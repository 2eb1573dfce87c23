/* A resisting torque on the boot drum reaches the head shaft through the belt. The coupled run
 * feeds the particles' torques on the drum parts (which stand for the belt on the drums) to
 * the drive (drive_set_drum_loads); without them their work is missing from the motor's input
 * (29 J of 189 J in 1.5 s of shaped-boot scooping at 1.58 m/s).
 *
 * Statics (a torque balance, no fitting): in steady running at constant speed the boot drum is
 * in equilibrium, so its wrap friction carries the load L_b: the belt's tensions differ by
 * L_b / r across the boot wrap and, with the same drum radius at the head, the head shaft
 * supplies L_b more torque (within the capstan limit: no gross slip at these loads). A load L_h
 * on the head drum adds L_h directly, as drive_set_head_load does.
 * Checks: the empty validation elevator at 60 Hz, every effect off, take-up 200 N, from
 * synchronous speed, 1 s to settle, then averaged over 0.4 s; loads 0.5 N m:
 *  - head-shaft torque rise with a boot-drum load = 0.5 N m within 1 %;
 *  - the same with a head-drum load and with drive_set_head_load (within 1 %);
 *  - the loads' work in external_J = -L w dt over the window within 1 %;
 *  - the energy balance over the run within 0.5 % of the electric input;
 *  - a non-finite load is refused. */
#include "drive_test.h"
#include "check.h"

#include <math.h>

typedef struct {
    double torque, w_boot, w_head, ext_window;
} steady;

static int run(double head_load, double head_drum, double boot_drum, steady *out)
{
    drive_params p = dt_machine();
    p.takeup = "gravity";
    p.takeup_force_N = 200;
    drive_ctx *c = dt_empty_at_sync(&p, 60);
    if (drive_set_head_load(c, head_load) || drive_set_drum_loads(c, head_drum, boot_drum)) {
        printf("set-up: %s\n", drive_ctx_errmsg(c));
        drive_ctx_free(&c);
        return 1;
    }
    dt_advance(c, 1.0);
    const drive_outputs o = dt_mean_outputs(c, 1.0, 40, 0.01, &out->ext_window);
    out->torque = o.head_shaft_torque_N_m;
    out->w_boot = o.boot_speed_rad_s, out->w_head = o.head_speed_rad_s;
    drive_energy e1;
    drive_get_energy(c, &e1);
    const double stored = e1.kinetic_J + e1.potential_J + e1.elastic_J - e1.stored_initial_J;
    const double diss = e1.motor_loss_J + e1.gear_loss_J + e1.belt_damping_J + e1.slip_J +
                        e1.effects_J + e1.stop_J;
    EXPECT_ABS(e1.electric_J + e1.external_J - stored - diss, 0.0, 0.005 * e1.electric_J,
               "energy balance over the run (J)");
    const int bad = drive_set_drum_loads(c, NAN, 0);
    EXPECT_TRUE(bad == DRIVE_E_INPUT, "a non-finite drum load is refused");
    drive_ctx_free(&c);
    return 0;
}

int main(void)
{
    const double L = 0.5, T = 0.4;
    steady s0, sh, sd, sb;
    if (run(0, 0, 0, &s0) || run(L, 0, 0, &sh) || run(0, L, 0, &sd) || run(0, 0, L, &sb)) {
        EXPECT_TRUE(0, "drive runs");
        return check_summary();
    }
    printf("head-shaft torque [N m]: empty %.5f, head load %.5f, head-drum load %.5f, boot-drum "
           "load %.5f; boot speed %.4f vs %.4f rad/s\n", s0.torque, sh.torque, sd.torque,
           sb.torque, sb.w_boot, s0.w_boot);
    EXPECT_REL(sb.torque - s0.torque, L, 0.01, "torque rise at the head shaft, boot-drum load (N m)");
    EXPECT_REL(sd.torque - s0.torque, L, 0.01, "torque rise at the head shaft, head-drum load (N m)");
    EXPECT_REL(sh.torque - s0.torque, L, 0.01, "torque rise at the head shaft, head load (N m)");
    EXPECT_REL(sb.ext_window, -L * sb.w_boot * T, 0.01, "boot-drum load's work in external_J (J)");
    EXPECT_REL(sd.ext_window, -L * sd.w_head * T, 0.01, "head-drum load's work in external_J (J)");
    return check_summary();
}
