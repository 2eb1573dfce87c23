/* mdl/dem_case.h: DEM case files (YAML, format tag `elevsim: dem-case-1`, docs/case-format.md)
 * turned into a configured dem_ctx: materials (from a materials file such as the shipped
 * models/data/materials.yaml, or inline), interactions, run settings, machine parts, clump
 * types (`clumps:`, dem/clump.h), explicit particles and clump bodies, sphere and clump
 * inserters; plus the run and output settings the caller acts on.
 *
 * Every error names the file, line and key: unknown keys at every level, unit mismatches
 * (`radius_mm` where `radius_m` is read: the message names the expected key), NaN/inf, values
 * out of range, unknown material or type names, and the dem_* setters' refusals, which are
 * re-reported with the location of the value that caused them. Lifecycle:
 * mdl_dem_case_open -> (optional dem_ctx_set_* overrides on mdl_dem_case_get_ctx) ->
 * mdl_dem_case_init -> dem_ctx_step ... -> mdl_dem_case_close. */
#ifndef ELEVSIM_MDL_DEM_CASE_H
#define ELEVSIM_MDL_DEM_CASE_H

#include <stddef.h>
#include <stdint.h>

#include <dem/ctx.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mdl_dem_case mdl_dem_case;

/* Run and output settings of a case (section `run` and `output`). Strings and arrays are owned
 * by the case. Intervals of 0 mean "never". */
typedef struct {
    double duration_s;          /* simulated time to run (> 0) */
    double progress_every_s;    /* wall-time interval of the progress line when not a tty */
    const char *output_prefix;  /* output.prefix, relative paths resolved against the case
                                   file's directory; NULL when the case has no output section */
    double snapshot_every_s;    /* HDF5 + XDMF snapshots */
    double restart_every_s;     /* restart file <prefix>_restart.h5 (overwritten) */
    double part_loads_every_s;  /* part loads time series <prefix>_part_loads.{h5,csv} */
    double log_every_s;         /* states of log_particles, <prefix>_particles.{h5,csv} */
    size_t n_log_particles;
    const int64_t *log_particles; /* particle ids */
    int log_csv;                /* 1: logs as CSV, 0: HDF5 (output.log_format) */
    double max_overlap_R;       /* run.max_overlap_R: a sphere-part overlap deeper than this
                                   x the sphere radius stops the run (0: no check) */
    int max_overlap_line;       /* line of that key (0: the default) */
    double max_energy_gain;     /* run.max_energy_gain: the run stops when the contacts' summed
                                   loss exceeds the balance's dissipation by more than this
                                   x the dissipation (mdl_dem_energy_gain; 0: no check) */
    int max_energy_gain_line;   /* line of that key (0: the default) */
    int resume;                 /* 1: the ctx was resumed from a restart (dem_io_restart_read):
                                   the outputs on disk under output_prefix are continued, with
                                   the uninterrupted run's times and numbering */
    int overwrite;              /* with resume: a finished run's series may be cut back to the
                                   restart's time (0: refused) */
    const char *case_file;      /* the case file's name, for messages */
    int snapshot_line, restart_line, part_loads_line, log_line; /* those keys' lines (0: absent) */
} mdl_dem_run;

/* Refuse an output interval shorter than the time step dt_s: it would be due several times in
 * one step and, far below dt (1e-300), `next += every` would never move. MDL_E_INPUT with
 * "case.yaml:LINE: output.snapshot_every_s = 1e-300 s: shorter than the time step ...".
 * mdl_dem_case_init calls it; a coupled run calls it once its step is known. */
int mdl_dem_run_check_intervals(mdl_ctx *ctx, const mdl_dem_run *run, double dt_s);

/* Read the case file at `path` and build a dem_ctx from it (not yet initialised). *out owns
 * the ctx and the settings. MDL_E_IO (file cannot be read), MDL_E_INPUT (message in ctx:
 * "file:line: key: what"), MDL_E_NOMEM. */
int mdl_dem_case_open(mdl_ctx *ctx, const char *path, mdl_dem_case **out);
/* The same from text; `name` stands for the file name in messages and `base_dir` is where
 * relative paths (materials_file, STL files, output prefix) are resolved (NULL: "."). */
int mdl_dem_case_open_string(mdl_ctx *ctx, const char *name, const char *text,
                             const char *base_dir, mdl_dem_case **out);
/* Free the case and its dem_ctx (NULL-safe; sets *c = NULL). */
void mdl_dem_case_close(mdl_dem_case **c);

/* The configured solver, owned by the case (borrowed: do not free). */
dem_ctx *mdl_dem_case_get_ctx(const mdl_dem_case *c);
/* Run and output settings (borrowed; valid until mdl_dem_case_close). */
const mdl_dem_run *mdl_dem_case_get_run(const mdl_dem_case *c);
/* The case file name given at open. */
const char *mdl_dem_case_get_name(const mdl_dem_case *c);

/* dem_ctx_init with the case's error locations: an unstable time step is reported as
 * "case.yaml:LINE: run.dt_s (or dt_fraction): <the solver's numbers>"; the code is the
 * solver's (MDL_E_UNSTABLE = DEM_E_UNSTABLE, MDL_E_INPUT = DEM_E_INPUT). */
int mdl_dem_case_init(mdl_ctx *ctx, mdl_dem_case *c);

#ifdef __cplusplus
}
#endif
#endif
