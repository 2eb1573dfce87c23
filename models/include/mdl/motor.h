/* mdl/motor.h: an induction motor's per-phase equivalent circuit estimated from its nameplate.
 *
 * The circuit is the drive's (drive/motor.h): R_s + jX_ls in series with jX_m || R_fe ||
 * (R_r/s + jX_lr). No nameplate gives it; a catalogue gives the rated power, speed, voltage,
 * current, power factor and efficiency and the starting current ratio. From these the five
 * values follow, as in the manufacturer-data methods of J. Pedra, "On the determination of
 * induction motor parameters from manufacturer data for electromechanical transient programs",
 * IEEE Trans. Power Systems 23 (4), 2008, 1709-1718 (single-cage model): the circuit is solved
 * so that at the rated slip it draws the rated input power P_n / eta and reactive power
 * P_n / eta tan(acos pf), gives the rated output P_n, draws starting_current_ratio x the rated
 * current at standstill, and loses iron_loss_fraction of the rated losses in R_fe. The leakage
 * reactance is split between stator and rotor as IEEE Std 112-2017 does for its locked-rotor
 * test (Table 2 there, by NEMA design: A, D and wound rotor 0.5 / 0.5, B 0.4 / 0.6, C
 * 0.3 / 0.7). A single cage cannot also give the catalogue's starting torque (the deep-bar rotor
 * resistance rises at standstill); the estimate reports the torque it gives there. */
#ifndef ELEVSIM_MDL_MOTOR_H
#define ELEVSIM_MDL_MOTOR_H

#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Nameplate and catalogue data, Y-connected (line values). */
typedef struct {
    int poles;
    double rated_power_W, rated_speed_rpm, rated_voltage_V, rated_frequency_Hz;
    double rated_current_A;        /* compared with the estimate's (the fit uses eta and pf) */
    double power_factor, efficiency;
    double starting_current_ratio; /* I_start / I_n at rated voltage and frequency */
    double iron_loss_fraction;     /* of the rated losses P_n (1 / eta - 1) */
    double stator_leakage_share;   /* X_ls / (X_ls + X_lr) */
} mdl_nameplate;

/* Per-phase circuit at the rated frequency [ohm]. */
typedef struct {
    double Rs, Rr, Xls, Xlr, Xm, Rfe;
} mdl_motor_circuit;

/* One operating point of a circuit at the nameplate's voltage and frequency. */
typedef struct {
    double slip, torque_N_m, current_A, power_factor, efficiency, power_in_W, power_out_W;
} mdl_motor_point;

/* The circuit of nameplate np. MDL_E_INPUT for inconsistent data (names the value), or
 * MDL_E_NOCONV when no positive circuit meets all five conditions. */
int mdl_motor_estimate(mdl_ctx *ctx, const mdl_nameplate *np, mdl_motor_circuit *out);
/* The operating point of circuit c on np's supply at slip s (0 < s <= 1). */
void mdl_motor_point_at(const mdl_nameplate *np, const mdl_motor_circuit *c, double s,
                        mdl_motor_point *out);
/* The nameplate's rated slip, 1 - n_rated / n_sync. */
double mdl_nameplate_slip(const mdl_nameplate *np);

#ifdef __cplusplus
}
#endif
#endif
