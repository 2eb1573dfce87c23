/* drive/effect.h: the effect library - switchable loss and sensor models, off in the declared
 * model (docs/style.md §4: a type per file, one line in drive/src/effects/effect_list.h). Each type
 * describes itself (name, summary, reference, parameter table), so a fit can list,
 * switch on and set effects by name. */
#ifndef ELEVSIM_DRIVE_EFFECT_H
#define ELEVSIM_DRIVE_EFFECT_H

#include <drive/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DRIVE_EFFECT_MAX_PARAMS 6

/* One parameter: key with its unit in the name, default, range, one-line meaning. */
typedef struct {
    const char *key;
    double def, min, max;
    const char *doc;
} drive_effect_param;

/* What an effect sees (evaluated inside the right-hand side). */
typedef struct {
    double motor_speed_rad_s, head_speed_rad_s, boot_speed_rad_s;
    double belt_speed_m_s;            /* mean along-belt speed */
    double gear_torque_N_m;           /* torque into the gearbox, motor side */
    double head_bearing_load_N, boot_bearing_load_N; /* resultant belt force on each axle */
    double head_tension_sum_N, boot_tension_sum_N;   /* sum of the two tangent-point tensions */
    double bucket_speed_m_s;          /* speed of the buckets (= belt speed) */
    /* the machine's geometry, so that no effect carries one machine's numbers */
    double drum_radius_m;             /* pitch radius of the drums (drive_params) */
    double bucket_frontal_area_m2;    /* a bucket's face across the belt (drive_params; 0: unknown) */
} drive_effect_state;

/* What an effect adds. Torques and forces are signed as they act (a loss opposes motion); the
 * drive train accounts the power they absorb as dissipation. */
typedef struct {
    double gear_loss_torque_N_m;      /* extra gearbox loss torque, motor side */
    double head_torque_N_m, boot_torque_N_m; /* torques on the drums about +y */
    double bucket_force_N;            /* along-belt force on every bucket */
    double slip_velocity_factor;      /* multiplies the friction regularisation speed (1: none) */
} drive_effect_out;

typedef struct drive_effect_type {
    const char *name, *summary, *reference;
    int n_params;
    drive_effect_param params[DRIVE_EFFECT_MAX_PARAMS];
    /* Add this effect's contribution to out (which holds the sum so far). */
    void (*eval)(const double *par, const drive_effect_state *s, drive_effect_out *out);
    /* Optional: transform the measured outputs (sensor models). */
    void (*sense)(const double *par, drive_outputs *o);
    /* Optional: 0 when the effect can act with parameters par on the machine P; else nonzero,
     * with the reason in why (the drive refuses to advance with such an effect on). */
    int (*check)(const double *par, const drive_params *P, char *why, size_t n);
} drive_effect_type;

/* The registered effect types, NULL-terminated, fixed order (as gsl_rng_types_setup). */
const drive_effect_type *const *drive_effect_types(void);
/* Look a type up by name; NULL when unknown. */
const drive_effect_type *drive_effect_type_find(const char *name);

/* The effects' sum for state s: out starts from no effect (slip factor 1), and each registered
 * type that is on (on[e] != 0, with parameters par[e]) adds its part, in registry order; n is
 * the length of on and par. The drive's right-hand side and the calibration replay
 * (models/src/calibrate/qs_model.c) both evaluate the effects with it. */
void drive_effects_eval(int n, const int *on, const double (*par)[DRIVE_EFFECT_MAX_PARAMS],
                        const drive_effect_state *s, drive_effect_out *out);

/* Gear loss torque on the motor side [N m] for gear input torque A_N_m at motor speed wm_rad_s,
 * mesh efficiency eta and load-independent losses L0_N_m (churning, seals; an effect's
 * gear_loss_torque_N_m): (1 - eta) |A - L0| + L0, faded in near standstill by
 * tanh(wm / 0.1 rad/s). The mesh loss acts on the torque that passes the mesh, A less the
 * losses taken before it (ISO/TR 14179-1 splits the two), so those are charged once; |.| is
 * rounded at 1e-4 N m so that the Newton iteration on A stays smooth. */
double drive_gear_loss(double eta, double A_N_m, double wm_rad_s, double L0_N_m);

/* Switch effect `name` on (on=1) or off in ctx. DRIVE_E_INPUT (listing the known names) when
 * unknown. Allowed before and after init. */
int drive_set_effect(drive_ctx *ctx, const char *name, int on);
/* Set / get parameter `key` of effect `name`; range-checked against the type's table. */
int drive_set_effect_param(drive_ctx *ctx, const char *name, const char *key, double value);
int drive_get_effect_param(const drive_ctx *ctx, const char *name, const char *key, double *value);
/* Whether effect `name` is on (*on = 0/1). */
int drive_get_effect(const drive_ctx *ctx, const char *name, int *on);

#ifdef __cplusplus
}
#endif
#endif
