/* mdl/calibrate.h: the measurement loop (docs/calibrate.md).
 *
 * Recordings (mdl/recording.h) are replayed through the declared model of their machine; the
 * residual of each output channel is measured (RMSE, NRMSE, fit %, bias, noise level), its
 * structure examined (Ljung-Box, cross-correlation with inputs and model states, binning against
 * the operating point), every effect of the effect library (drive/effect.h) ranked by how much
 * of the residual it explains once the declared parameters' sensitivities are projected out, the
 * best few refitted jointly with the declared parameters by nonlinear least squares (GSL
 * gsl_multifit_nlinear), and the model chosen by BIC. Verdicts: an effect (or several, in order
 * of size) found; "no missing effect found"; "ambiguous" (two candidates explain the data
 * equally: both named, with the measurement that would tell them apart); "unresolved" (the
 * residual stays structured after the best candidate).
 *
 * Replay model: the declared drive train with a rigid belt (models/src/calibrate/qs_model.c),
 * built from the drive library's own motor circuit and effect functions. The belt-resolving
 * drive_ctx runs about 3 s per simulated second at 40 nodes, too slow for a fit that needs
 * hundreds of replays; commissioning recordings sampled at 10-100 Hz do not see belt waves.
 *
 * Object model: mdl_cal_create -> mdl_cal_add_recording (borrowed, must outlive the object) ->
 * mdl_cal_run -> getters / writers -> mdl_cal_free. Not thread-safe; one object per thread. */
#ifndef ELEVSIM_MDL_CALIBRATE_H
#define ELEVSIM_MDL_CALIBRATE_H

#include <stddef.h>
#include <drive/params.h>
#include <mdl/ctx.h>
#include <mdl/recording.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MDL_CAL_MAX_REC 16
#define MDL_CAL_MAX_FOUND 3
#define MDL_CAL_MAX_PAR 20

/* Settings (defaults from mdl_cal_options_default). */
typedef struct {
    double replay_dt_s;     /* replay integration step (default 2e-3 s) */
    double dbic_clear;      /* BIC margin a model must win by to count (default 10: "very strong",
                               Kass & Raftery 1995) */
    double dbic_confounded; /* two candidates closer than this are ambiguous (default 10) */
    int n_refit;            /* candidates refitted by NLS per selection step (default 3) */
    int max_effects;        /* effects added at most (default 3) */
    int lb_lags;            /* Ljung-Box lags (default 20) */
    double lb_alpha;        /* whiteness test level (default 0.01) */
    double excess_unresolved; /* residual RMS / noise above this with a non-white residual is
                                 "unresolved" (default 1.3) */
    double min_excess_removed; /* an effect counts only when it also removes this fraction of the
                                  residual's excess chi^2 over the noise (default 0.5) */
    double form_unresolved;   /* a named residual form (rotation order, speed, tension,
                                 acceleration) of this amplitude in noise units or more makes
                                 the verdict "unresolved" (default 0.3) */
    int max_iter;           /* trust-region iterations of one fit at most (default 200); a fit
                               that needs more is reported as not converged, never used */
    int verbose;            /* progress lines on stderr (default 0) */
} mdl_cal_options;

/* Fill o with the defaults above. */
void mdl_cal_options_default(mdl_cal_options *o);

typedef enum {
    MDL_CAL_NONE_FOUND = 0, /* no candidate beats the declared model by dbic_clear */
    MDL_CAL_FOUND = 1,      /* effects found (mdl_cal_result.found, in order of size) */
    MDL_CAL_AMBIGUOUS = 2,  /* confounded candidates (named in result.ambiguous) */
    MDL_CAL_UNRESOLVED = 3  /* residual stays structured after the best candidates */
} mdl_cal_verdict;

/* Error figures of one output channel of one recording. */
typedef struct {
    char channel[40];         /* recording column name */
    size_t n;                 /* samples used */
    double noise;             /* noise level estimated from the data (channel units) */
    double rmse, nrmse, fit_pct, bias; /* declared model ("before") */
    double rmse_after, nrmse_after, fit_pct_after, bias_after; /* with the chosen effects */
    double fit_pct_floor;     /* fit % a perfect model would reach at this noise */
    double lb_p_before, lb_p_after; /* Ljung-Box p value of the residual (whiteness) */
    int used_for_fit;         /* 0: cross-check recording */
} mdl_cal_channel;

/* One fitted parameter with its 95 % confidence interval. std_err is the total standard
 * uncertainty: the statistical one (noise, inflated for a non-white residual) and sys_err,
 * the part carried in from the declared values that are neither fitted nor determined by the
 * recordings (masses, drum inertias, leakage reactances: docs/calibrate.md, "intervals"). */
typedef struct {
    char name[80];            /* "effect.key" or a declared flat name (gear_efficiency) */
    double value, ci_lo, ci_hi, std_err;
    double sys_err;
} mdl_cal_param;

/* One candidate effect at a selection step. */
typedef struct {
    char effect[40];
    double explained;         /* fraction of the residual (after projecting out the declared
                                 sensitivities) its sensitivities span, 0..1 */
    double dbic;              /* BIC(current model) - BIC(with it); NaN if not refitted */
    double size;              /* for found effects: chi2 increase when it is dropped */
} mdl_cal_candidate;

typedef struct {
    mdl_cal_verdict verdict;
    char message[1024];       /* one line saying what was found */
    int n_found;
    char found[MDL_CAL_MAX_FOUND][40]; /* effects added, in order of size */
    char found_group[MDL_CAL_MAX_FOUND][160]; /* effects equivalent to found[j] on these
                                                 recordings ("" if none): not told apart */
    double found_size[MDL_CAL_MAX_FOUND];
    char ambiguous[2][40];    /* verdict AMBIGUOUS: the two confounded candidates */
    char discriminator[256];  /* the extra measurement that would tell them apart */
    double dbic;              /* BIC(declared, refitted) - BIC(final) */
    double bic_declared, bic_final;
    int n_par;
    mdl_cal_param par[MDL_CAL_MAX_PAR]; /* final fit: declared + effect parameters */
    double corr[MDL_CAL_MAX_PAR][MDL_CAL_MAX_PAR]; /* parameter correlation matrix */
    int n_cand;
    mdl_cal_candidate cand[16]; /* ranking of the first selection step */
    int n_chan;
    mdl_cal_channel chan[MDL_CAL_MAX_REC * 6];
    int chan_rec[MDL_CAL_MAX_REC * 6]; /* recording index of each channel entry */
    int white_after;          /* 1 when every fitted channel's residual passes Ljung-Box */
    char residual_form[512];  /* what form the residual left by the final model has (periodic at
                                 a rotation order, varying with speed, tension, acceleration),
                                 "" when it has none */
    char groups[512];         /* candidate effects equivalent on these recordings, as groups */
    char bounds_note[512];    /* declared values the fit holds at a physical bound, and how far
                                 past it the data would take them ("" if none) */
    char declared_note[512];  /* the declared model alone could not be fitted (its refit walked
                                 towards the edge of the values' domain): which values, how far
                                 from the sheet ("" when its refit converged) */
} mdl_cal_result;

typedef struct mdl_cal mdl_cal;

/* Create an analysis with options o (NULL: defaults). *out owns what it allocates.
 * MDL_OK, MDL_E_NOMEM. */
int mdl_cal_create(mdl_ctx *ctx, const mdl_cal_options *o, mdl_cal **out);
/* Free (NULL-safe); sets *cal = NULL. Recordings are borrowed and not freed. */
void mdl_cal_free(mdl_cal **cal);
/* Add a recording (borrowed). Its header's machine is loaded (with the effects its `effects:`
 * section declares: part of the declared model, not candidates) and its overrides applied
 * (mdl_machine_override; messages name the recording's header line). use_for_fit = 0 keeps it
 * for the cross-check only. MDL_OK, MDL_E_INPUT (machine, override, too many recordings, a
 * recording of another machine than the first). */
int mdl_cal_add_recording(mdl_cal *cal, const mdl_recording *rec, int use_for_fit);
/* Run the whole loop (docs/calibrate.md, "Method"). MDL_OK, MDL_E_INPUT (nothing to compare),
 * MDL_E_NOCONV (replay failed), MDL_E_NOMEM. */
int mdl_cal_run(mdl_cal *cal);
/* The result of mdl_cal_run (borrowed). */
const mdl_cal_result *mdl_cal_get_result(const mdl_cal *cal);
/* Time series of recording `rec`, channel column name `channel`: time, measured, declared-model
 * and final-model predictions (borrowed; NaN where the measurement is missing). MDL_E_INPUT when
 * the recording has no such channel. */
int mdl_cal_get_series(const mdl_cal *cal, int rec, const char *channel, size_t *n,
                       const double **t_s, const double **meas, const double **before,
                       const double **after);
/* Autocorrelation of the residual (after = 0: declared model, 1: final) of a channel at lags
 * 0..nlag-1 into acf, and its cross-correlation with model state `state` (0..4: motor speed,
 * tension sum, shaft torque, bearing load, feed rate) at lags -(nlag-1)..nlag-1 into ccf
 * (2 nlag - 1 values; either may be NULL). Name of state k through mdl_cal_state_name. */
int mdl_cal_get_correlations(const mdl_cal *cal, int rec, const char *channel, int after, int nlag,
                             int state, double *acf, double *ccf);
const char *mdl_cal_state_name(int k);
/* Write the JSON report (fields: docs/calibrate.md). MDL_OK, MDL_E_IO. */
int mdl_cal_write_json(const mdl_cal *cal, const char *path);
/* Write the readable Markdown report; png_names (may be NULL) lists plot files to link. */
int mdl_cal_write_markdown(const mdl_cal *cal, const char *path, int n_png, const char *const *png_names);
/* Write a machine file: the recordings' machine file with the refitted declared values (gear
 * efficiency, rotor and iron-loss resistances) in place and an `effects:` section holding the
 * file's declared effects and the chosen ones with their fitted values (10 significant digits;
 * keys not fitted at their defaults), so that mdl_machine_load + mdl_machine_load_effects read
 * back the fitted model. Written atomically (temp file + rename). MDL_OK, MDL_E_IO. */
int mdl_cal_write_machine(const mdl_cal *cal, const char *path);

/* Apply `key: value` overrides of a recording header to p (mdl_machine_override with the line
 * of each key). MDL_OK or MDL_E_INPUT naming file:line and key. */
int mdl_cal_apply_header(mdl_ctx *ctx, const mdl_recording *rec, drive_params *p);

/* ---- the generator of test recordings (models/src/synth.c, `elevsim synth`) ---- */

#define MDL_SYNTH_MAX_EFF 4
#define MDL_SYNTH_MAX_STEPS 32

/* What to generate: frequency plateaus with converter ramps between them, effects switched on
 * that the written header does not declare, sensor noise (Gaussian, per channel), quantisation
 * (decimals written) and clock jitter (the true sampling instant is the written time plus a
 * Gaussian offset). Defaults from mdl_synth_spec_default. */
typedef struct {
    char machine[128];            /* name or path (default validation-elevator) */
    double takeup_force_N;        /* NaN: the machine's; else written as a header override */
    double feed_kg_s;             /* constant direct-feed rate (written as an input column if > 0) */
    int n_steps;
    double steps_Hz[MDL_SYNTH_MAX_STEPS]; /* plateau frequencies */
    double hold_s;                /* plateau length (default 4 s) */
    double ramp_Hz_s;             /* converter ramp rate between plateaus (default 40 Hz/s) */
    double sample_dt_s;           /* sampling period (default 0.02 s) */
    double jitter_s;              /* clock jitter standard deviation (default 2e-4 s) */
    double step_dt_s;             /* generator integration step (default 2.5e-4 s; the analysis
                                     uses 1e-3 s) */
    int use_drive;                /* 1: generate with the belt-resolving drive_ctx instead of
                                     the rigid replay model (slow: ~3 s per simulated s) */
    int drive_n_nodes;            /* belt nodes for use_drive (default 100) */
    double drive_rtol;            /* rtol for use_drive (default 1e-5) */
    int n_eff;
    char eff_name[MDL_SYNTH_MAX_EFF][40];
    int eff_n_kv[MDL_SYNTH_MAX_EFF];
    char eff_key[MDL_SYNTH_MAX_EFF][6][64];
    double eff_val[MDL_SYNTH_MAX_EFF][6];
    double ripple_N_m;            /* a torque ripple once per drum revolution: not in the library */
    int channels[6];              /* 1 = write: power, current, drum speed, belt speed, shaft
                                     torque, take-up position (default power, current, speed) */
    double noise[6];              /* standard deviation per channel, channel units */
    int decimals[6];              /* quantisation: decimals written per channel */
    unsigned long seed;
    char note[200];
    /* further header overrides by flat name (e.g. a coupled case's machine_overrides), written
     * after takeup_force_N; default none */
    int n_overrides;
    char override_key[8][64];
    double override_value[8];
    char filling[24];             /* header filling (default "": none); not "none" makes it a
                                     coupled recording, which calibrate replays torque-driven */
} mdl_synth_spec;

/* Defaults: validation-elevator, steps 20 40 60 80 100 70 30 Hz held 4 s, 50 Hz sampling,
 * noise 0.5 W / 2 mA / 0.05 rpm / 1 mm/s / 0.01 N m / 2e-5 m, decimals 1/4/2/4/3/6, seed 1. */
void mdl_synth_spec_default(mdl_synth_spec *s);
/* Add effect `name` with key=value settings ("key=value,key=value", may be "" for defaults)
 * to s. MDL_E_INPUT for an unknown effect or key (listing the known ones). */
int mdl_synth_add_effect(mdl_ctx *ctx, mdl_synth_spec *s, const char *name, const char *kv);
/* Generate the recording of s and write it to path (elevsim-measurement v1). MDL_OK,
 * MDL_E_INPUT, MDL_E_IO, MDL_E_NOCONV (use_drive: the drive failed). */
int mdl_synth_write(mdl_ctx *ctx, const mdl_synth_spec *s, const char *path);

/* The converter frequency s commands at time t: its plateaus joined by ramps at ramp_Hz_s
 * (each ramp starts at the plateau boundary and eats into the next plateau). */
double mdl_synth_frequency_at(const mdl_synth_spec *s, double t);
/* The same as drive set points (drive_set_schedule): the corner points of the plateaus and
 * ramps into st, sf (room for MDL_SYNTH_MAX_SCHEDULE); returns their count. */
#define MDL_SYNTH_MAX_SCHEDULE (2 * MDL_SYNTH_MAX_STEPS)
size_t mdl_synth_schedule(const mdl_synth_spec *s, double *st, double *sf);

/* Write a recording from true time series made by a generator outside models/ (the coupled
 * run of `elevsim synth --coupled`): y[c] in the channel order of mdl_synth_spec.channels
 * (power W, current A, drum speed rpm, belt speed m/s, head-shaft torque N m, take-up m; rows
 * of channels s does not write may be NULL) at times t_s with converter frequency f_Hz and
 * feed_kg_s (NULL: no feed column). s gives the machine, the take-up override, the channels,
 * Gaussian noise, quantisation, seed and note; `filling` goes into the header (none,
 * direct-flow, scooping, bucket-discharge). Clock jitter is the caller's (sample the generator
 * at jittered instants). MDL_OK, MDL_E_INPUT, MDL_E_NOMEM, MDL_E_IO. */
int mdl_synth_write_series(mdl_ctx *ctx, const mdl_synth_spec *s, const char *filling, size_t n,
                           const double *t_s, const double *f_Hz, const double *feed_kg_s,
                           const double *const y[6], const char *path);

#ifdef __cplusplus
}
#endif
#endif
