/* Motor: the sheet's rated point from the equivalent circuit (models/data/validation-elevator.yaml, motor).
 * Tolerance 1 %: the sheet rounds its derived values to 2-3 digits (0.65 A is 0.646 rounded). */
#include "drive_test.h"
#include "check.h"

int main(void)
{
    drive_params p = dt_machine();
    double V = drive_vfd_voltage(&p, 50.0);
    EXPECT_REL(V, 400.0, 1e-12, "V/f: 400 V at 50 Hz");
    EXPECT_REL(drive_vfd_voltage(&p, 25.0), 200.0, 1e-12, "V/f: linear below 50 Hz");
    EXPECT_REL(drive_vfd_voltage(&p, 80.0), 400.0, 1e-12, "V/f: constant above 50 Hz");
    double w_sync = 2 * M_PI * 50 / (p.motor_poles / 2.0);
    drive_motor_point mp;
    drive_motor_eval(&p, 50.0, V, (1 - 0.10) * w_sync, &mp);
    EXPECT_REL(mp.slip, 0.10, 1e-12, "slip");
    EXPECT_REL(mp.torque_N_m, 1.31, 0.01, "rated torque N m");
    EXPECT_REL(mp.current_A, 0.65, 0.01, "rated current A");
    EXPECT_REL(mp.power_W, 307.0, 0.01, "rated electric input W");
    EXPECT_REL(mp.power_factor, 0.69, 0.01, "rated power factor");
    double eta = mp.torque_N_m * (1 - 0.10) * w_sync / mp.power_W;
    EXPECT_REL(eta, 0.60, 0.01, "rated efficiency");
    /* power balance of the circuit: input = copper + iron + mechanical */
    EXPECT_REL(mp.loss_stator_W + mp.loss_rotor_W + mp.loss_iron_W + mp.torque_N_m * 0.9 * w_sync,
               mp.power_W, 1e-12, "circuit power balance");
    /* breakdown torque: maximum over slip */
    double Tmax = 0;
    for (int i = 1; i <= 20000; i++) {
        drive_motor_eval(&p, 50.0, V, (1 - i * 5e-5) * w_sync, &mp);
        if (mp.torque_N_m > Tmax) Tmax = mp.torque_N_m;
    }
    EXPECT_REL(Tmax / 1.31, 2.14, 0.01, "breakdown / rated torque");
    /* synchronous speed: no torque; off: nothing */
    drive_motor_eval(&p, 50.0, V, w_sync, &mp);
    EXPECT_ABS(mp.torque_N_m, 0.0, 1e-12, "no torque at synchronous speed");
    drive_motor_eval(&p, 0.0, 0.0, 10.0, &mp);
    EXPECT_ABS(mp.power_W, 0.0, 0.0, "converter off: no power");
    return check_summary();
}
