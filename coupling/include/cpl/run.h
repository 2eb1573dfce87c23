/* cpl/run.h: a coupled run of an elevator case and its summary (docs/coupled-run.md; the
 * channels are listed in docs/output-format.md, section "Run summary channels").
 *
 * A cpl_run drives an initialised cpl_sim one record interval at a time. After each interval it
 * records one row of the series channels (CPL_RUN_SER_*: power, torques, tensions, take-up,
 * deflection, speed, filling resistance, energy figures), weighs each bucket that crosses the
 * case's reference height on the up leg (filling factor k_phi), books the particles' entry
 * speed into the buckets, follows the particles that reach the head and fall back to the boot,
 * and writes the particle and geometry snapshots the case's output section asks for. The boot
 * bed is measured once, at create. At the end the series are reduced to the summary channels
 * (cpl_run_summary_channels: key, unit, reducer), which one set of writers puts out as text,
 * JSON, the series as CSV and the plots as PNG.
 *
 * Lifecycle: cpl_run_create -> cpl_run_step (until CPL_RUN_DONE) -> cpl_run_finish ->
 * cpl_run_summary_text / cpl_run_write -> cpl_run_free. */
#ifndef ELEVSIM_CPL_RUN_H
#define ELEVSIM_CPL_RUN_H

#include <stddef.h>
#include <stdio.h>

#include <cpl/sim.h>
#include <mdl/elevator.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cpl_run cpl_run;

typedef struct {
    double duration_s;       /* run until the sim's clock reaches this */
    double record_every_s;   /* series interval (default 1e-3 s) */
    double snapshot_every_s; /* particle and geometry snapshots (0: none) */
    const char *prefix;      /* output prefix of the snapshots and files (copied) */
    double settle_s;         /* reported as settle_s (-1: the run started from a restart) */
    int exchange_every;      /* the sim's DEM steps per exchange (reported; the fallback step) */
    double prescribed_m_s;   /* > 0: the belt speed recorded is this (prescribed kinematics) */
    /* the run's block of a coupled checkpoint (cpl_sim_checkpoint_read, after which sim is at
     * the checkpoint): the run goes on from there instead of starting; NULL: a new run */
    const void *resume;
    size_t resume_n;
} cpl_run_settings;

/* Defaults as documented on the fields (prefix "run", no snapshots). */
cpl_run_settings cpl_run_settings_default(void);

/* The series channels: the columns of <prefix>_series.csv, in order. */
enum {
    CPL_RUN_SER_TIME,
    CPL_RUN_SER_POWER,
    CPL_RUN_SER_HEAD_TORQUE,
    CPL_RUN_SER_MATERIAL_TORQUE,
    CPL_RUN_SER_TENSION_TIGHT,
    CPL_RUN_SER_TENSION_SLACK,
    CPL_RUN_SER_TAKEUP_FORCE,
    CPL_RUN_SER_TAKEUP_TRAVEL,
    CPL_RUN_SER_DEFLECTION_FEED,
    CPL_RUN_SER_DEFLECTION_MAX,
    CPL_RUN_SER_BELT_SPEED,
    CPL_RUN_SER_SLIP_MARGIN,
    CPL_RUN_SER_FILL_RESISTANCE,
    CPL_RUN_SER_BOOT_RESISTANCE,
    CPL_RUN_SER_DISSIPATED_DEM,
    CPL_RUN_SER_CONTACT_ELASTIC,
    CPL_RUN_SER_AUDIT_RESIDUAL,
    CPL_RUN_SER_N
};

/* How a summary channel is obtained. */
enum {
    CPL_RUN_FROM_RUN,      /* computed by the run (counts, audit, bed, eq 4.11, ...) */
    CPL_RUN_MEAN_HALF,     /* mean of the series over its second half (the first is start-up) */
    CPL_RUN_MAX,           /* largest value of the series (of either of two series) */
    CPL_RUN_MIN,           /* smallest value of the series (of either of two series) */
    CPL_RUN_ABS_MAX,       /* the value of largest magnitude, with its sign (0 when all are 0) */
    CPL_RUN_LIST           /* a list of records (per bucket pass, per lost particle) */
};

/* How a value is written. */
enum { CPL_RUN_G6, CPL_RUN_G9, CPL_RUN_INT, CPL_RUN_BOOL, CPL_RUN_STR };

/* One channel: of the series (reducer CPL_RUN_FROM_RUN, series -1) or of the summary. A key
 * "group.member" is a member of the one-line JSON object "group". */
typedef struct {
    const char *key;         /* JSON key or CSV column */
    const char *unit;        /* SI unit ("" for a count or a ratio) */
    int reducer;             /* CPL_RUN_FROM_RUN, _MEAN_HALF, _MAX, _MIN, _ABS_MAX, _LIST */
    int series, series2;     /* the series reduced (CPL_RUN_SER_*), or -1 */
    int format;              /* CPL_RUN_G6 (%.6g), _G9 (%.9g), _INT, _BOOL, _STR */
    int n;                   /* values: 1, or the length of a vector (2, 3) */
    const char *description;
} cpl_run_channel;

/* The channel tables (static): the series (CPL_RUN_SER_N rows), the summary in the order of
 * <prefix>_summary.json, and the fields of the two lists in it. */
const cpl_run_channel *cpl_run_series_channels(size_t *n);
const cpl_run_channel *cpl_run_summary_channels(size_t *n);
const cpl_run_channel *cpl_run_pass_channels(size_t *n);
const cpl_run_channel *cpl_run_loss_channels(size_t *n);

/* Create a run of sim (initialised, its bed in place; borrowed, as is the case S, both to
 * outlive the run): measures the boot bed, opens the snapshots when asked. CPL_E_INPUT,
 * CPL_E_NOMEM, CPL_E_IO (the snapshot files); *out is NULL on failure, the message in msg. */
int cpl_run_create(cpl_sim *sim, const mdl_elevator_settings *S, const cpl_run_settings *s,
                   cpl_run **out, char *msg, size_t msg_size);
void cpl_run_free(cpl_run **run);
const char *cpl_run_errmsg(const cpl_run *run);
/* Install a handler called on every failure of run (NULL: store only). */
int cpl_run_set_err_handler(cpl_run *run, cpl_err_handler fn, void *user);

/* Returned by cpl_run_step when the duration is reached (nothing advanced). */
#define CPL_RUN_DONE 1

/* Advance one record interval (a snapshot first when one is due) and record it. CPL_OK,
 * CPL_RUN_DONE, or a failure of the sim or the snapshot writers (message in cpl_run_errmsg). */
int cpl_run_step(cpl_run *run);

/* Advance sim to t1_s; when that is less than one exchange ahead, so that the clock did not
 * move, to the time before + fallback_s (one exchange) instead. CPL_OK or the sim's status. */
int cpl_run_advance_sim(cpl_sim *sim, double t1_s, double fallback_s);

/* Where the run stands: for a progress line. */
typedef struct {
    double t_s, duration_s;
    double wall_s;           /* since create */
    double steps_per_s;      /* DEM steps per wall second */
    double eta_s;
    double t_off_s;          /* the DEM's clock less the run's (a restart or settling starts the
                                DEM's late); the DEM diagnostics' times are on the DEM's */
    const double *last;      /* the last series row (CPL_RUN_SER_N values), NULL before one */
} cpl_run_progress;
void cpl_run_get_progress(const cpl_run *run, cpl_run_progress *p);

/* The series so far: *n rows of CPL_RUN_SER_N values (row-major), borrowed until the next
 * step or free. */
void cpl_run_get_series(const cpl_run *run, size_t *n, const double **rows);

/* "particle .. left the domain at .." for the next loss not yet told (1), or 0 when there is
 * none. */
int cpl_run_next_loss(cpl_run *run, char *buf, size_t n);
/* Name of DEM part `part` of the run's case: a casing part, "boot drum", "head drum",
 * "bucket k", "belt under bucket k", "up-leg belt g of n", "part p", or "none". */
const char *cpl_run_part_label(const cpl_run *run, int part, char *buf, size_t n);

/* Write a checkpoint of the run and its sim to path (cpl/checkpoint.h), after the snapshot
 * due now (so that a resumed run does not write it again). A run resumed from it
 * (cpl_run_settings.resume) gives the uninterrupted run's series, summary and snapshots; on
 * the same thread count bit for bit. CPL_E_IO, CPL_E_NOMEM. */
int cpl_run_checkpoint(cpl_run *run, const char *path);

/* The last snapshot, then the reductions of the summary (call once, after the last step).
 * CPL_E_INPUT when nothing was recorded, CPL_E_IO from the snapshot. */
int cpl_run_finish(cpl_run *run);
/* A summary value (the first of a vector) by key ("power_mean_W", "energy_J.residual"):
 * CPL_OK, or CPL_E_INPUT for an unknown key or before cpl_run_finish. */
int cpl_run_get(const cpl_run *run, const char *key, double *value);

/* The summary as text (what `elevsim run` prints and keeps in <prefix>_summary.txt). */
int cpl_run_summary_text(const cpl_run *run, FILE *f);
/* Write <prefix>_summary.txt (the text), <prefix>_summary.json, <prefix>_series.csv and, when
 * plots, <prefix>_power.png, _torque.png and _deflection.png; each file atomically. CPL_E_IO
 * names the path. */
int cpl_run_write(cpl_run *run, int plots);

#ifdef __cplusplus
}
#endif
#endif
