/* cal_impl.h: internals of the measurement loop (models/src/calibrate/, models/src/synth.c). */
#ifndef ELEVSIM_MDL_CAL_IMPL_H
#define ELEVSIM_MDL_CAL_IMPL_H

#include <stddef.h>
#include <drive/drive.h>
#include <mdl/calibrate.h>
#include <mdl/machine.h>

#define CAL_MAX_EFF 16

/* Output channels the replay model predicts, in the order of cal_channel_names. */
enum { CH_POWER, CH_CURRENT, CH_SPEED, CH_BELT, CH_TORQUE, CH_TAKEUP, NCH };
/* Model states offered to the cross-correlation. */
enum { ST_SPEED, ST_TENSION, ST_TORQUE, ST_BEARING, ST_FEED, ST_ANGLE, NST };
extern const char *const cal_channel_names[NCH]; /* recording column names */
extern const char *const cal_state_names[NST];

/* The reduced replay model (qs_model.c): the declared drive train with a rigid belt. */
typedef struct {
    drive_params p;                        /* machine + header overrides */
    int eff_on[CAL_MAX_EFF];
    double eff_par[CAL_MAX_EFF][DRIVE_EFFECT_MAX_PARAMS];
    double dt_s;                           /* integration step */
    double lag_s;                          /* response time of the readings: outputs pass a
                                              first-order lag (0: instantaneous samples) */
    double dt_slow_s;                      /* step where the inputs are steady or change
                                              slowly (0: dt_s everywhere; see cal_qs_replay) */
    /* synth only, never fitted: a torque ripple once per head-drum revolution (an eccentric
     * drum or a belt seam), amplitude on the head shaft - an effect the library lacks */
    double ripple_N_m;
} cal_qs_model;

/* Inputs of one recording, sampled at t[i] (NaN: hold the last value). */
typedef struct {
    size_t n;
    const double *t_s, *f_Hz, *feed_kg_s, *takeup_N; /* feed/takeup may be NULL */
    const double *shaft_torque_N_m; /* recorded head-shaft torque as a known load (NULL: the
                                       model's own load; coupled recordings) */
} cal_qs_inputs;

/* Outputs at each sample time: y[ch][i]; st[k][i] model states (either may be NULL rows). */
typedef struct {
    double *y[NCH];
    double *st[NST];
} cal_qs_outputs;

/* Fill m from machine parameters p with every effect off at its type's defaults. */
void cal_qs_model_init(cal_qs_model *m, const drive_params *p, double dt_s);
/* Replay inputs through m; the ns sample_t_s (NULL: in->t_s, ns ignored) are the increasing
 * times at which outputs are taken (the synth generator samples at jittered times). 0, or -1 if
 * the state went non-finite. */
int cal_qs_replay(const cal_qs_model *m, const cal_qs_inputs *in, const double *sample_t_s,
                  size_t ns, cal_qs_outputs *out);
/* Switch the effects of e on in m at their file values (declared effects of a machine file). */
void cal_qs_model_set_effects(cal_qs_model *m, const mdl_machine_effects *e);
/* Index of an effect type by name in drive_effect_types(), -1 if unknown. */
int cal_effect_index(const char *name);

#endif
