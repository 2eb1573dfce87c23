/* The dq motor model (motor.model: dq) against the equivalent circuit (quasi-static).
 * 1. At steady state the dq model is the T-circuit (motor.c): integrating its electrical states
 *    at a fixed rotor speed - the sheet's rated slip 0.10 at 50 Hz, 400 V - from zero flux until
 *    the transient has died out (2 s, > 50 rotor time constants; RK4, dt = 5 us against the
 *    fastest time constant of ~16 us) must give the circuit's torque, current, input power and
 *    power factor within 1 %; the residual is the decay left after 2 s, ~1e-9.
 * 2. In the drive: a start-up 0 -> 50 Hz in 0.5 s with either model settles to the same belt
 *    speed (0.2 %: both are the same steady state, the difference is the integrator's) and the
 *    dq run closes its energy account (electric input = stored, magnetic energy included, +
 *    dissipations) within 0.5 % of the input, as the quasi-static model does. */
#include "drive_test.h"
#include "check.h"

#include <math.h>

static void steady_state(void)
{
    drive_params p = dt_machine();
    double f = 50, V = drive_vfd_voltage(&p, f), ws = 2 * M_PI * f / (0.5 * p.motor_poles);
    double w = (1 - 0.10) * ws;
    double y[DRIVE_MOTOR_DQ_STATES] = {0}, k[4][DRIVE_MOTOR_DQ_STATES], t[DRIVE_MOTOR_DQ_STATES];
    drive_motor_point dq, qs;
    const double h = 5e-6;
    int rc = 0;
    for (int n = 0; n < 400000 && !rc; n++) { /* 2 s */
        for (int s = 0; s < 4; s++) {
            double a = s == 0 ? 0 : (s == 3 ? 1 : 0.5);
            for (int q = 0; q < DRIVE_MOTOR_DQ_STATES; q++) t[q] = y[q] + (s ? a * h * k[s - 1][q] : 0);
            rc |= drive_motor_dq_eval(&p, f, V, w, t, k[s], &dq);
        }
        for (int q = 0; q < DRIVE_MOTOR_DQ_STATES; q++)
            y[q] += h / 6 * (k[0][q] + 2 * k[1][q] + 2 * k[2][q] + k[3][q]);
    }
    EXPECT_CODE(rc, DRIVE_OK, "dq evaluations");
    drive_motor_dq_eval(&p, f, V, w, y, NULL, &dq);
    drive_motor_eval(&p, f, V, w, &qs);
    EXPECT_REL(dq.torque_N_m, qs.torque_N_m, 0.01, "dq steady torque at s = 0.10 vs circuit, N m");
    EXPECT_REL(dq.current_A, qs.current_A, 0.01, "dq steady current vs circuit, A");
    EXPECT_REL(dq.power_W, qs.power_W, 0.01, "dq steady input power vs circuit, W");
    EXPECT_REL(dq.power_factor, qs.power_factor, 0.01, "dq steady power factor vs circuit");
    EXPECT_REL(dq.loss_iron_W, qs.loss_iron_W, 0.01, "dq steady iron loss vs circuit, W");
    EXPECT_REL(dq.torque_N_m, 1.31, 0.01, "dq steady torque vs the sheet's rated 1.31 N m");
}

static double startup(drive_motor_model m, drive_energy *e)
{
    drive_params p = dt_machine();
    p.motor_model = m;
    drive_ctx *c = dt_create(&p);
    double ts[] = {0, 0.5}, fs[] = {0, 50};
    drive_set_schedule(c, 2, ts, fs);
    dt_advance(c, 1.5);
    drive_outputs o;
    drive_get_outputs(c, &o);
    drive_get_energy(c, e);
    drive_ctx_free(&c);
    return o.belt_speed_m_s;
}

int main(void)
{
    steady_state();
    drive_energy eq, ed;
    double vq = startup(DRIVE_MOTOR_QUASI_STATIC, &eq), vd = startup(DRIVE_MOTOR_DQ, &ed);
    EXPECT_REL(vd, vq, 0.002, "belt speed at 1.5 s, dq vs quasi-static motor, m/s");
    double stored = ed.kinetic_J + ed.potential_J + ed.elastic_J - ed.stored_initial_J;
    double diss = ed.motor_loss_J + ed.gear_loss_J + ed.belt_damping_J + ed.slip_J + ed.effects_J +
                  ed.stop_J;
    printf("dq start-up: electric %.4f J (quasi-static %.4f J), stored %+.4f J, motor loss %.4f J\n",
           ed.electric_J, eq.electric_J, stored, ed.motor_loss_J);
    EXPECT_ABS(ed.electric_J + ed.external_J - stored - diss, 0.0, 0.005 * ed.electric_J,
               "energy balance J, dq motor");
    return check_summary();
}
