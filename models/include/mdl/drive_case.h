/* mdl/drive_case.h: a stand-alone drive case (docs/machine-format.md, "Drive cases"): a machine
 * with overrides, the run's length and output interval, the converter schedule, the analytic
 * material load of drive/load.h, the loss effects and the outputs; its drive train, its run and
 * the figures `elevsim drive` reports. */
#ifndef ELEVSIM_MDL_DRIVE_CASE_H
#define ELEVSIM_MDL_DRIVE_CASE_H

#include <stddef.h>

#include <drive/drive.h>
#include <mdl/ctx.h>
#include <mdl/duty.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { MDL_DRIVE_CASE_MAX_EFFECTS = 16, MDL_DRIVE_CASE_MAX_EFFECT_PARAMS = 64 };

/* What a drive case says, as read. */
typedef struct {
    drive_params p;               /* the machine with the case's overrides */
    double duration_s, dt_out_s;  /* run.duration_s, run.output_interval_s (default 0.01) */
    double v0_m_s;                /* run.initial_speed_m_s (0: at rest) */
    size_t sch_n;                 /* schedule: [time_s, frequency_Hz] set points */
    double *sch_t, *sch_f;
    int loaded;                   /* 1: a `load:` section */
    drive_analytic_load load;
    mdl_duty_info duty;           /* what the load section worked out */
    int n_effects;                /* the machine file's effects, then the case's */
    char effect[MDL_DRIVE_CASE_MAX_EFFECTS][64];
    int n_params;                 /* effect parameters set, in order */
    char param_effect[MDL_DRIVE_CASE_MAX_EFFECT_PARAMS][64];
    char param_key[MDL_DRIVE_CASE_MAX_EFFECT_PARAMS][64];
    double param_value[MDL_DRIVE_CASE_MAX_EFFECT_PARAMS];
    char out_dir[1024], name[256]; /* output.dir (relative to the case file), output.name */
    char machine[4096];           /* the recording's `# machine:` line: name, or absolute path */
    int h5, csv, plots;           /* output.h5, .csv, .plots */
} mdl_drive_case;

/* Read the drive case at path into *out (the schedule malloc'ed: mdl_drive_case_free). MDL_OK,
 * or MDL_E_INPUT / MDL_E_IO naming file, line and key. */
int mdl_drive_case_read(mdl_ctx *ctx, const char *path, mdl_drive_case *out);
/* Free what mdl_drive_case_read allocated (safe on a zeroed or freed case). */
void mdl_drive_case_free(mdl_drive_case *dc);

/* The case's drive train: started at v0 (when not 0), initialised, the schedule and the effects
 * set. MDL_OK, or MDL_E_INPUT with the drive's message. */
int mdl_drive_case_create_drive(mdl_ctx *ctx, const mdl_drive_case *dc, drive_ctx **out);

/* Run d to the case's duration, the load applied before every output interval and rec sampled
 * after it; progress (NULL: none) is called after every interval. MDL_OK, or MDL_E_NOCONV with
 * the drive's message (rec holds the samples to then). */
int mdl_drive_case_run(mdl_ctx *ctx, const mdl_drive_case *dc, drive_ctx *d, drive_record *rec,
                       void (*progress)(void *user, double t_s, const drive_outputs *o),
                       void *user);

/* The figures of a run. The means and peaks are those of the steady window: after the start
 * (the belt speed within 2 % of its final value for good, and at least 1 s, or the first quarter
 * of a shorter run) and over whole belt loops back from the run's end (all that is left when it
 * is shorter than one loop: steady_loops 0); the start's own peaks beside them. The extremes
 * (deflection, slip margin, travel) and the energy account are over the whole run. */
typedef struct {
    size_t n;                                  /* samples */
    double steady_t0_s, steady_t1_s, loop_s;   /* the window; one belt loop at its speed */
    int steady_loops;                          /* whole loops in the window (0: less than one) */
    double start_power_peak_W, start_torque_peak_N_m; /* before the window */
    double power_mean_W, power_peak_W;
    double torque_mean_N_m, torque_peak_N_m;   /* head shaft */
    double tight_mean_N, tight_peak_N;         /* tight-side tension */
    double head_speed_mean_rad_s;
    double takeup_min_m, takeup_peak_m;        /* take-up travel, positive down */
    double deflection_max_m;                   /* up leg, largest in size (signed) */
    double slip_margin_min;                    /* 0 = slipping */
    double energy_in_J, stored_J, losses_J;    /* electric + external = stored + losses */
} mdl_drive_summary;

void mdl_drive_summarize(const drive_record *rec, drive_ctx *d, mdl_drive_summary *s);

/* The extra `# key: value` header lines of the case's CSV recording (filling, take-up force,
 * the note naming the case) into buf. */
void mdl_drive_case_csv_header(const mdl_drive_case *dc, const char *case_path, char *buf,
                               size_t len);

/* The channel index of a drive_record channel name, or -1. */
int mdl_drive_record_channel(const char *name);

#ifdef __cplusplus
}
#endif
#endif
