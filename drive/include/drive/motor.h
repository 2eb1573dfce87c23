/* drive/motor.h: the VFD-fed induction motor: the per-phase equivalent circuit (quasi-static)
 * and the dq model's right-hand side. Pure functions of the parameters (no context), so a test or
 * a sizing tool can evaluate the rated point without building a drive train. */
#ifndef ELEVSIM_DRIVE_MOTOR_H
#define ELEVSIM_DRIVE_MOTOR_H

#include <drive/params.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Operating point of the motor. */
typedef struct {
    double torque_N_m;     /* air-gap torque on the rotor */
    double current_A;      /* RMS line current (Y connection: phase current) */
    double power_W;        /* electric input, three phases */
    double power_factor;   /* cos(phi), dimensionless */
    double slip;           /* (w_sync - w) / w_sync, dimensionless (0 when f = 0) */
    double loss_stator_W, loss_rotor_W, loss_iron_W; /* copper and iron losses */
} drive_motor_point;

/* Converter line voltage at f_Hz: V/f linear to vfd_V_rated_V at vfd_f_rated_Hz plus boost,
 * constant above. Returns the voltage in V. */
double drive_vfd_voltage(const drive_params *p, double f_Hz);
/* Evaluate the circuit at supply frequency f_Hz, line voltage V_line_V and rotor speed
 * omega_rad_s (mechanical). f_Hz <= 0 gives the motor switched off (all zero). */
int drive_motor_eval(const drive_params *p, double f_Hz, double V_line_V, double omega_rad_s,
                     drive_motor_point *out);

/* Number of electrical states of the dq model (drive_motor_dq_eval). */
#define DRIVE_MOTOR_DQ_STATES 6

/* The dq model (motor.c): the right-hand side of the electrical states at supply frequency f_Hz,
 * line voltage V_line_V and rotor speed omega_rad_s (mechanical). lam (Wb, peak values, frame
 * rotating with the supply at 2 pi f, voltage on the real axis) holds the stator, rotor (referred)
 * and magnetising flux linkages as (real, imaginary) pairs: lam_s, lam_r, lam_m. Writes
 * d(lam)/dt (may be NULL) and the operating point (torque, RMS current, power, power factor,
 * slip, losses). Inductances are the sheet's reactances at motor_f_rated_Hz over 2 pi f_rated;
 * needs Xls, Xlr > 0. DRIVE_OK, or DRIVE_E_INPUT if a leakage reactance is 0. */
int drive_motor_dq_eval(const drive_params *p, double f_Hz, double V_line_V, double omega_rad_s,
                        const double lam[DRIVE_MOTOR_DQ_STATES], double dlam[DRIVE_MOTOR_DQ_STATES],
                        drive_motor_point *out);
/* Magnetic energy (J) stored in the dq model's inductances at state lam. */
double drive_motor_dq_energy(const drive_params *p, const double lam[DRIVE_MOTOR_DQ_STATES]);

#ifdef __cplusplus
}
#endif
#endif
