/* Take-up travel must not make a steady belt slip on the boot drum. The take-up's extra belt
 * length 2u is fed in across the boot wrap (model.c: real arc length s + 2u Phi(s)), so in steady
 * running the belt passes over the boot drum at v (1 + 2u Phi'), not at its reference speed v. With
 * the slip taken as v - r w_b, the idle boot drum was dragged by a spurious creep and the head
 * shaft carried a drag torque growing as ~F_takeup^2.3 (0.0155 N m at 120 N, 0.134 N m at 300 N;
 * independent of N and rtol; 1.2e-5 N m when the belt length made u = 0). With the real slip
 * speed it is 5e-6 / 1e-6 N m.
 *
 * Check: the empty validation elevator at 60 Hz, every effect off, take-up force 120 N and
 * 300 N, started at synchronous speed and run 1 s to settle; averaged over 0.4 s: the head-shaft
 * torque equals the steady dissipations it feeds (belt damping + wrap slip, from the energy
 * account) within 1e-3 N m - a consistency check that holds with the bug too, the spurious drag
 * was dissipated as slip - and |torque| < 1e-3 N m (the bug gave 0.015 / 0.135 N m, fixed
 * 1e-5 N m); the energy balance over the run within 0.5 % of the electric input. */
#include "drive_test.h"
#include "check.h"

#include <math.h>

static void run(double F_takeup_N)
{
    drive_params p = dt_machine();
    p.takeup = "gravity";
    p.takeup_force_N = F_takeup_N;
    drive_ctx *c = dt_empty_at_sync(&p, 60);
    dt_advance(c, 1.0);
    drive_energy e0, e1;
    drive_get_energy(c, &e0);
    double tq = 0, wh = 0, u = 0;
    const int K = 40;
    for (int k = 1; k <= K; k++) {
        dt_advance(c, 1.0 + 0.01 * k);
        drive_outputs o;
        drive_get_outputs(c, &o);
        tq += o.head_shaft_torque_N_m / K;
        wh += o.head_speed_rad_s / K;
        u += o.takeup_travel_m / K;
    }
    drive_get_energy(c, &e1);
    double tdiss = (e1.belt_damping_J - e0.belt_damping_J + e1.slip_J - e0.slip_J) / (0.01 * K) / wh;
    printf("take-up %g N: travel %.5f m, head-shaft torque %.3e N m, steady dissipation %.3e N m\n",
           F_takeup_N, u, tq, tdiss);
    char what[128];
    snprintf(what, sizeof what, "head-shaft torque = belt damping + slip (N m), take-up %g N", F_takeup_N);
    EXPECT_ABS(tq, tdiss, 1e-3, what);
    snprintf(what, sizeof what, "|head-shaft torque| of the empty belt (N m), take-up %g N", F_takeup_N);
    EXPECT_ABS(tq, 0.0, 1e-3, what);
    EXPECT_TRUE(fabs(u) > 5e-4, "the take-up has travelled (the case the bug needs)");
    double stored = e1.kinetic_J + e1.potential_J + e1.elastic_J - e1.stored_initial_J;
    double diss = e1.motor_loss_J + e1.gear_loss_J + e1.belt_damping_J + e1.slip_J + e1.effects_J + e1.stop_J;
    snprintf(what, sizeof what, "energy balance J, take-up %g N", F_takeup_N);
    EXPECT_ABS(e1.electric_J + e1.external_J - stored - diss, 0.0, 0.005 * e1.electric_J, what);
    drive_ctx_free(&c);
}

int main(void)
{
    run(120);
    run(300);
    return check_summary();
}
