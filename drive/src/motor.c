/* Induction motor, per-phase steady-state equivalent circuit (T-circuit), fed by a V/f converter.
 *
 * Model: stator branch R_s + jX_ls in series with the parallel combination of the magnetising
 * branch (jX_m parallel to R_fe) and the rotor branch R_r'/s + jX_lr'. Reactances scale with
 * the supply frequency (X = X_rated f / f_rated); resistances are constant. Torque is the air-gap
 * power over synchronous speed, T = 3 |I_r|^2 R_r'/s / w_sync, w_sync = 2 pi f / pole pairs
 * (the textbook circuit, e.g. Fitzgerald & Kingsley, Electric Machinery, ch. 6).
 *
 * Where R_fe sits: the machine sheet gives only its value. Placed after R_s (parallel to X_m)
 * the sheet's derived rated point comes out (s = 0.10: T = 1.311 N m, I = 0.646 A,
 * P = 306.9 W, cos phi = 0.686); placed across the supply terminals it gives 1.342 N m, 0.663 A,
 * 320.9 W, i.e. 2.4 % / 4.6 % off the sheet. So R_fe is parallel to X_m.
 *
 * Quasi-static: the electrical transients (rotor time constant ~ (X_m + X_lr)/(w R_r) ~ 30 ms)
 * are neglected; the rotor speed is the state. Valid for frequency ramps slower than that. */
#include <drive/motor.h>
#include <drive/status.h>

#include <complex.h>
#include <math.h>

#ifndef M_PI /* not in strict C11 <math.h> */
#define M_PI 3.14159265358979323846
#endif

double drive_vfd_voltage(const drive_params *p, double f_Hz)
{
    if (f_Hz <= 0) return 0.0;
    /* a negative boost is an output below the V/f line at low frequency (an inverter's
     * dead-time drop); the voltage never goes below 0 */
    double V = p->vfd_boost_V + (p->vfd_V_rated_V - p->vfd_boost_V) * f_Hz / p->vfd_f_rated_Hz;
    return f_Hz >= p->vfd_f_rated_Hz ? p->vfd_V_rated_V : fmax(V, 0.0);
}

int drive_motor_eval(const drive_params *p, double f_Hz, double V_line_V, double omega_rad_s,
                     drive_motor_point *o)
{
    *o = (drive_motor_point){0};
    if (f_Hz <= 0 || V_line_V <= 0) return DRIVE_OK;
    double pp = 0.5 * p->motor_poles;
    double w_sync = 2.0 * M_PI * f_Hz / pp;          /* mechanical synchronous speed */
    double s = (w_sync - omega_rad_s) / w_sync;
    double k = f_Hz / p->motor_f_rated_Hz;           /* reactance scale */
    double complex V = V_line_V / sqrt(3.0);         /* Y connection: phase voltage */
    double complex Zs = p->motor_Rs_ohm + I * k * p->motor_Xls_ohm;
    double complex Ym = 1.0 / p->motor_Rfe_ohm + 1.0 / (I * k * p->motor_Xm_ohm);
    /* Rotor admittance written as s / (R_r + j s X_lr) so that s = 0 (synchronous) is regular. */
    double complex Yr = s / (p->motor_Rr_ohm + I * s * k * p->motor_Xlr_ohm);
    double complex Zp = 1.0 / (Ym + Yr);
    double complex Is = V / (Zs + Zp);
    double complex E = Is * Zp;                      /* air-gap voltage */
    double complex Ir = E * Yr;
    double Ir2 = creal(Ir * conj(Ir));
    /* Air-gap power 3 |I_r|^2 R_r/s, written as 3 Re(E conj(I_r)) to stay regular at s = 0. */
    double P_ag = 3.0 * creal(E * conj(Ir));
    o->torque_N_m = P_ag / w_sync;
    o->current_A = cabs(Is);
    o->power_W = 3.0 * creal(V * conj(Is));
    o->power_factor = o->power_W / (3.0 * cabs(V) * o->current_A);
    o->slip = s;
    o->loss_stator_W = 3.0 * creal(Is * conj(Is)) * p->motor_Rs_ohm;
    o->loss_rotor_W = 3.0 * Ir2 * p->motor_Rr_ohm;
    o->loss_iron_W = 3.0 * creal(E * conj(E)) / p->motor_Rfe_ohm;
    return DRIVE_OK;
}

/* dq model (Krause, Wasynczuk & Sudhoff, Analysis of Electric Machinery and Drive Systems, 2nd ed.
 * 2002, ch. 4: voltage equations in the arbitrary reference frame, here the synchronous one), in
 * space-vector form with peak values (amplitude-invariant: P = 3/2 Re(v conj(i))):
 *   v_s = R_s i_s + d(lam_s)/dt + j w lam_s            lam_s = L_ls i_s + lam_m
 *   0   = R_r i_r + d(lam_r)/dt + j (w - w_r) lam_r    lam_r = L_lr i_r + lam_m
 *   e   = d(lam_m)/dt + j w lam_m = R_fe i_fe           lam_m = L_m i_m,  i_s + i_r = i_m + i_fe
 *   T   = 3/2 (p/2) Im(lam_r conj(i_r))
 * w = 2 pi f is the supply's electrical frequency, w_r = (p/2) x the rotor's mechanical speed.
 * Krause's 5th-order model (4 fluxes + speed) has no iron loss; the sheet's R_fe sits parallel to
 * X_m (see above), so the magnetising flux is a state too: at steady state (d/dt = 0) these are
 * exactly the T-circuit's equations (E = j w lam_m, rotor current -I_r), so the two models agree
 * there and differ only in the electrical transients the circuit leaves out (start-up, steps).
 * The R_fe branch makes lam_m fast (time constant (L_ls || L_lr) / R_fe ~ 16 us for the
 * validation motor): a stiff state, fine for BDF. */
int drive_motor_dq_eval(const drive_params *p, double f_Hz, double V_line_V, double omega_rad_s,
                        const double lam[DRIVE_MOTOR_DQ_STATES], double dlam[DRIVE_MOTOR_DQ_STATES],
                        drive_motor_point *o)
{
    *o = (drive_motor_point){0};
    if (!(p->motor_Xls_ohm > 0 && p->motor_Xlr_ohm > 0)) return DRIVE_E_INPUT;
    double wb = 2.0 * M_PI * p->motor_f_rated_Hz, pp = 0.5 * p->motor_poles;
    double Lls = p->motor_Xls_ohm / wb, Llr = p->motor_Xlr_ohm / wb, Lm = p->motor_Xm_ohm / wb;
    int on = f_Hz > 0 && V_line_V > 0;
    double w = on ? 2.0 * M_PI * f_Hz : 0.0, wr = pp * omega_rad_s;
    double complex vs = on ? sqrt(2.0 / 3.0) * V_line_V : 0.0; /* peak phase voltage */
    double complex ls = lam[0] + I * lam[1], lr = lam[2] + I * lam[3], lm = lam[4] + I * lam[5];
    double complex is = (ls - lm) / Lls, ir = (lr - lm) / Llr, im = lm / Lm;
    double complex ife = is + ir - im;
    if (dlam) {
        double complex ds = vs - p->motor_Rs_ohm * is - I * w * ls;
        double complex dr = -p->motor_Rr_ohm * ir - I * (w - wr) * lr;
        double complex dm = p->motor_Rfe_ohm * ife - I * w * lm;
        dlam[0] = creal(ds), dlam[1] = cimag(ds);
        dlam[2] = creal(dr), dlam[3] = cimag(dr);
        dlam[4] = creal(dm), dlam[5] = cimag(dm);
    }
    double is2 = creal(is * conj(is)), ir2 = creal(ir * conj(ir)), if2 = creal(ife * conj(ife));
    o->torque_N_m = 1.5 * pp * cimag(lr * conj(ir));
    o->current_A = sqrt(0.5 * is2);
    o->power_W = 1.5 * creal(vs * conj(is));
    double S = sqrt(3.0) * V_line_V * o->current_A;
    o->power_factor = on && S > 0 ? o->power_W / S : 0;
    o->slip = on ? (w - wr) / w : 0;
    o->loss_stator_W = 1.5 * p->motor_Rs_ohm * is2;
    o->loss_rotor_W = 1.5 * p->motor_Rr_ohm * ir2;
    o->loss_iron_W = 1.5 * p->motor_Rfe_ohm * if2;
    return DRIVE_OK;
}

double drive_motor_dq_energy(const drive_params *p, const double lam[DRIVE_MOTOR_DQ_STATES])
{
    double wb = 2.0 * M_PI * p->motor_f_rated_Hz;
    double Lls = p->motor_Xls_ohm / wb, Llr = p->motor_Xlr_ohm / wb, Lm = p->motor_Xm_ohm / wb;
    double isd = (lam[0] - lam[4]) / Lls, isq = (lam[1] - lam[5]) / Lls;
    double ird = (lam[2] - lam[4]) / Llr, irq = (lam[3] - lam[5]) / Llr;
    /* 3/2 x (1/2 L |i|^2) per inductance, peak values */
    return 0.75 * (Lls * (isd * isd + isq * isq) + Llr * (ird * ird + irq * irq) +
                   (lam[4] * lam[4] + lam[5] * lam[5]) / Lm);
}
