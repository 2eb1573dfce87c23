/* rig_model.h: an independent model of the empty validation elevator on its test rig, written
 * apart from the calibration replay (models/src/calibrate/qs_model.c) on purpose, to generate
 * recordings that did not come from the replay's own equations.
 *
 * What differs from the replay, as a real rig differs from its declared model:
 * - formulation: two mechanical degrees of freedom (motor rotor + gearbox input, and the load:
 *   drums, belt and buckets) joined by a compliant gearbox output shaft (torsional spring and
 *   damper); gear losses applied to the power flow (motoring: T_out = n eta T_in, generating:
 *   T_out = n T_in / eta, blended smoothly); the motor torque and current from the Thevenin
 *   equivalent of the stator and magnetising branches (Fitzgerald & Kingsley, Electric
 *   Machinery, 6th ed., sec. 6.6), not from the T-circuit's node admittances;
 * - numerics: GSL's adaptive Runge-Kutta Prince-Dormand 8(9) (gsl_odeiv2_step_rk8pd) with
 *   relative tolerance 1e-9, against the replay's fixed-step midpoint rule;
 * - structure: stator resistance at working temperature (+6 %), rotor resistance +4 %, magnetising
 *   reactance -3 %, a converter dead-time voltage drop of 3 V, a gearbox input inertia of
 *   1e-4 kg m2 the sheet does not list, buckets whose centroid sits 35 mm outside the belt on
 *   the wraps (more inertia), belt mass +5 %, and instruments whose reading averages over its
 *   50 ms sample (a first-order lag of 25 ms on power, current and drum speed);
 * - protocol: the usual rig protocol - the converter frequency held 10 s at each of the levels
 *   20, 25, ..., 100 Hz with 2 Hz/s ramps between them, sampled at 20 Hz.
 * Hidden effects are written here again from their physical definitions (not through the
 * effect library's functions). */
#ifndef ELEVSIM_TESTS_RIG_MODEL_H
#define ELEVSIM_TESTS_RIG_MODEL_H

#include <stddef.h>

/* Hidden effects of the rig (0: off). Library effects and two the library lacks. */
typedef struct {
    double churn_T0_N_m, churn_k_N_m_s;     /* gearbox no-load loss T0 + k w_m (motor side) */
    double bearing_mu, bearing_bore_m;       /* bearing friction mu d/2 |F| per drum */
    double bearing_c_N_m_s;                  /* viscous bearing drag per drum */
    double bend_cT, bend_F0_N;               /* belt bending per drum: (cT S + F0) r */
    double air_Cd;                           /* bucket air drag 1/2 rho Cd A v^2 per bucket */
    double power_gain, power_offset_W;       /* power meter (1, 0: exact) */
    double tach_gain;                        /* tachometer (1: exact) */
    double ripple_N_m;                       /* once-per-revolution head torque ripple (not in the
                                                library) */
    double stribeck_N;                       /* a seal drag that falls with speed, F_s exp(-(v/v_s)^2)
                                                at the belt with v_s = 1 m/s (not in the library) */
} rig_effects;

/* Recording settings. */
typedef struct {
    double takeup_force_N;
    double noise[3];        /* power W, current A, drum speed rpm (standard deviations) */
    unsigned long seed;
    int structural;         /* 1: the structural differences above; 0: the rig as declared */
} rig_run;

void rig_effects_none(rig_effects *e);

/* Generate the recording of the rig with effects e under run r and write it to path
 * (elevsim-measurement v1 through mdl_synth_write_series: the header names the validation
 * elevator and the take-up force only). 0 on success; on failure -1 with a message in err. */
int rig_write_recording(const rig_effects *e, const rig_run *r, const char *path, char *err, size_t errlen);

#endif
