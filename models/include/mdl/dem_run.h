/* mdl/dem_run.h: a DEM-only run of a DEM case (mdl/dem_case.h, `elevsim dem`): steps to the
 * run's end (or a number of steps) in chunks that end at the next output time, writes the
 * outputs the case asks for at their intervals (snapshots, restart file, part loads, particle
 * log; dem/io.h) and stops when a sphere sinks deeper into a part than run.max_overlap_R. */
#ifndef ELEVSIM_MDL_DEM_RUN_H
#define ELEVSIM_MDL_DEM_RUN_H

#include <dem/ctx.h>
#include <mdl/ctx.h>
#include <mdl/dem_case.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mdl_dem_runner mdl_dem_runner;

/* A run of d (initialised, possibly resumed from a restart) with the settings R (copied; its
 * strings borrowed) for `steps` steps (< 0: to R->duration_s on the DEM clock); case_path names
 * the case in messages. Opens the outputs and writes what is due at the start. MDL_OK, or
 * MDL_E_IO ("output: ...") / MDL_E_INPUT with the message in ctx, which must outlive the run. */
int mdl_dem_runner_create(mdl_ctx *ctx, dem_ctx *d, const mdl_dem_run *R, long steps,
                          const char *case_path, mdl_dem_runner **out);
/* Switch on the diagnostics run.max_overlap_R needs (when it is set). MDL_OK or MDL_E_INPUT. */
int mdl_dem_runner_watch(mdl_dem_runner *r);
/* One chunk of steps, the overlap check and the outputs then due. MDL_OK; MDL_E_UNSTABLE (a
 * failed step or too deep an overlap) or MDL_E_IO with the message in ctx. */
int mdl_dem_runner_advance(mdl_dem_runner *r);
/* The last restart file and the outputs closed. MDL_OK or MDL_E_IO ("restart: ..." or
 * "output: ..."). */
int mdl_dem_runner_finish(mdl_dem_runner *r);
/* Close what is open (after a failure too) and free. */
void mdl_dem_runner_free(mdl_dem_runner **r);

long mdl_dem_runner_total(const mdl_dem_runner *r); /* steps the run makes */
long mdl_dem_runner_done(const mdl_dem_runner *r);  /* steps made */

/* Energy created by the integration, from the two measures of the contacts' loss (dem_energy):
 * *gain_J = contact_loss_J - dissipated_J since init. Returns 1 when it exceeds
 * limit x dissipated_J + 1 mJ (the floor keeps resting beds and small runs, whose balance is
 * near zero, out of it), else 0; limit 0: never. The summed loss is first order in dt and runs
 * ahead of the balance by up to about its size in sound fed runs (gain / dissipation 1.0 after
 * 2.1 s of direct-flow feeding, 0.2 in short runs); a sphere pinched between parts drives it to
 * 3 within a tenth of a second and to 9 in a second (the case default run.max_energy_gain is 3). */
int mdl_dem_energy_gain(const dem_ctx *d, double limit, double *gain_J, double *dissipated_J);
/* The same against the case's run.max_energy_gain (R may be NULL: no check) at the caller's
 * time t_s: 1 with the message ("t = ... s: ...; the run stops", naming the key and whether it is the default) in
 * msg, else 0. The one wording of the stop for `elevsim dem`, `run` and `fill`. */
int mdl_dem_energy_gain_check(const dem_ctx *d, const mdl_dem_run *R, double t_s, char *msg,
                              size_t len);

/* The first time t0 + k every (k integer) after t + eps, for a periodic output last due at t0.
 * Computed, not stepped: `next += every` stops moving when every is below next's resolution. */
double mdl_next_due(double t0, double every, double t, double eps);

#ifdef __cplusplus
}
#endif
#endif
