/* dem/io.h: output and restart of the DEM solver -- HDF5 snapshots with an XDMF sidecar that
 * ParaView opens, time series of part loads and of chosen particles' states (HDF5 or CSV), and
 * restart files from which a run resumes bit-identically. File layout, dataset names and units:
 * docs/output-format.md.
 *
 * Every file is written atomically: the data go to `<path>.tmp` (or, for a log being appended
 * to, `<path>.part`), are flushed and fsync'ed, and the temporary is renamed over `<path>`. A
 * failure leaves the previous `<path>` intact and returns DEM_E_IO with a message naming the
 * path and the call that failed (HDF5's own error printing is off inside these functions).
 *
 * Writers borrow the ctx given at open; it must outlive them. Not thread-safe (the HDF5 build is
 * serial): one thread drives a ctx and its writers. */
#ifndef ELEVSIM_DEM_IO_H
#define ELEVSIM_DEM_IO_H

#include <stddef.h>
#include <stdint.h>

#include <dem/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Make a complete temporary file `tmp` the file `path`: fsync `tmp`, rename it over `path`,
 * fsync the directory. The writers below do this for their files; a caller writing a file of
 * its own (a summary) uses it the same way. DEM_E_IO names the path and the call; `tmp` is
 * removed on failure. */
int dem_io_commit(dem_ctx *ctx, const char *tmp, const char *path);

/* File formats of the logs. */
enum { DEM_IO_HDF5 = 1, DEM_IO_CSV = 2 };

/* ---- snapshots ---------------------------------------------------------------------------- */

typedef struct dem_io_snap dem_io_snap;

/* Open a snapshot series: each dem_io_snap_write makes `<prefix>_NNNNNN.h5` (NNNNNN = 0, 1, ...)
 * and rewrites `<prefix>.xdmf`, a temporal collection of all snapshots of the series (open that
 * in ParaView). Nothing is written at open. `prefix` may contain a directory, which must exist.
 * *out owns its storage; it borrows ctx. DEM_E_INPUT (empty prefix), DEM_E_NOMEM. */
int dem_io_snap_open(dem_ctx *ctx, const char *prefix, dem_io_snap **out);
/* Open a series to continue the one already on disk under `prefix`, after dem_io_restart_read:
 * the snapshots listed in `<prefix>.xdmf` up to the ctx's current time are kept (their files are
 * not touched), later ones (written by the interrupted run after its restart file) are dropped
 * from the list and their numbers reused, so the resumed series is the uninterrupted run's, file
 * for file. No `<prefix>.xdmf`: an empty series, as dem_io_snap_open. DEM_E_INPUT when the XDMF
 * is not one this library wrote (message names file and grid); DEM_E_IO; DEM_E_NOMEM. */
int dem_io_snap_open_existing(dem_ctx *ctx, const char *prefix, dem_io_snap **out);
/* Write a snapshot of the current state (time, step, and per particle position_m,
 * velocity_m_s, angular_velocity_rad_s, force_N, radius_m, mass_kg, material, id; store
 * order). DEM_E_UNSTABLE (nothing written) when a position or velocity is not finite, naming the
 * particle id; DEM_E_IO; DEM_E_NOMEM. */
int dem_io_snap_write(dem_io_snap *snap);
/* Number of snapshots written so far (after dem_io_snap_open_existing: those kept). */
long dem_io_snap_get_count(const dem_io_snap *snap);
/* After dem_io_snap_open_existing: *n snapshots on disk after the ctx's time were dropped from
 * the list, and *disk_end_s is the last time the series on disk held (NAN: no series there).
 * A finished run's series dropped is its end overwritten: the caller decides. */
void dem_io_snap_get_dropped(const dem_io_snap *snap, long *n, double *disk_end_s);
/* Free the series (NULL-safe; sets *snap = NULL). Files stay. */
void dem_io_snap_close(dem_io_snap **snap);

/* ---- restart ------------------------------------------------------------------------------ */

/* Write everything needed to continue the run bit-identically to `path` (HDF5): all particle
 * arrays in store order (with the positions at the last list build and the forces and torques
 * of the last evaluation, which velocity Verlet's next half-kick uses), ids and the next id,
 * time, step, dt, skin, counters (rebuilds, lost, dissipated energy), the neighbour list with
 * its contact history verbatim, the RNG state, and the opaque states of the parts and the
 * inserters. Call between steps, after dem_ctx_init. DEM_E_INPUT (not initialised), DEM_E_IO,
 * DEM_E_NOMEM. */
int dem_io_restart_write(dem_ctx *ctx, const char *path);
/* Restore a state written by dem_io_restart_write. ctx must be set up from the same case:
 * same materials and pairs, same parts (same order) and inserters; its own particles, if any,
 * are discarded. dem_ctx_init may or may not have been called; if not, it is called first
 * (thread buffers, parts and inserters need it). Then the dynamic state is overwritten,
 * including dt and skin (the run continues with the step it was made with). The continuation
 * is bit-identical to the uninterrupted run when the thread count is the same (it is not
 * checked: another count continues correctly but not bit for bit).
 * DEM_E_IO: the file cannot be opened or is not HDF5 (truncated, garbage). DEM_E_INPUT: it is
 * not an elevsim restart, is inconsistent (dataset sizes, ids, indices out of range), or does
 * not match the case (material count, names or properties; pair properties, contact law and
 * its parameters (version-3 files); part count; RNG type; more ids in the case than in the
 * file) -- the message names the item and the numbers.
 * On failure before the state is applied, the ctx is unchanged except for the init. */
int dem_io_restart_read(dem_ctx *ctx, const char *path);
/* A branch (on = 1; 0, the default, is the check above): dem_io_restart_read then continues the
 * file's state with the case's material values where they differ -- E, G, nu of a material,
 * every pair value but the rolling model, the contact law's parameters -- and with the case's
 * dt when dem_ctx_init set one (a stiffer material needs a shorter step). The material count
 * and names, the densities (the particles keep their masses), the contact laws and rolling
 * models (the histories keep their layout), parts and inserters must still match. For
 * sensitivity studies from one steady state instead of a new run from the start; the contact
 * histories carry over as they are (a tangential spring above the new Coulomb limit is clipped
 * at its next evaluation). DEM_E_INPUT for another value of on. */
int dem_io_restart_set_branch(dem_ctx *ctx, int on);
/* What the last dem_io_restart_read took from the case ("; "-separated, each naming the item
 * and both values; "" when nothing differed or not a branch; cut at 1023 characters). */
const char *dem_io_restart_changes(const dem_ctx *ctx);

/* ---- part loads --------------------------------------------------------------------------- */

typedef struct dem_io_partlog dem_io_partlog;

/* Open a time series of part loads at `path`, format DEM_IO_HDF5 (datasets time_s (rows) and
 * part_loads (rows x n_parts x 6: Fx_N Fy_N Fz_N Tx_N_m Ty_N_m Tz_N_m)) or DEM_IO_CSV (one line
 * per time and part: time_s,part,Fx_N,Fy_N,Fz_N,Tx_N_m,Ty_N_m,Tz_N_m). n_parts >= 1. Rows go to
 * `<path>.part` and reach `<path>` at dem_io_partlog_flush and dem_io_partlog_close. *out owns
 * its storage; it borrows ctx. DEM_E_INPUT, DEM_E_IO, DEM_E_NOMEM. */
int dem_io_partlog_open(dem_ctx *ctx, const char *path, int format, int n_parts,
                        dem_io_partlog **out);
/* Open a log to continue the one at `path` after dem_io_restart_read: its rows up to the ctx's
 * time are kept, later ones (written by the interrupted run after its restart file) dropped,
 * and rows are appended from there; `<path>` itself is left as it is until the first flush or
 * close. No file at `path`: a new log, as dem_io_partlog_open. DEM_E_INPUT when the file is not
 * such a log (CSV header, HDF5 dataset shapes), DEM_E_IO, DEM_E_NOMEM. */
int dem_io_partlog_open_existing(dem_ctx *ctx, const char *path, int format, int n_parts,
                                 dem_io_partlog **out);
/* Append one row: time [s] and loads[6 * part + k] = (F [N], T [N m]) of each part. */
int dem_io_partlog_append(dem_io_partlog *log, double time_s, const double *loads);
/* Append one row with the loads of the ctx's parts (dem_part_get_load) at the ctx's time;
 * DEM_E_INPUT when the ctx's part count differs from the log's. */
int dem_io_partlog_append_parts(dem_io_partlog *log);
/* Make `<path>` a complete copy of the rows so far (atomically). */
int dem_io_partlog_flush(dem_io_partlog *log);
/* Flush, close and free (NULL-safe; sets *log = NULL even on failure). DEM_E_IO. */
int dem_io_partlog_close(dem_io_partlog **log);

/* ---- state log of chosen particles -------------------------------------------------------- */

typedef struct dem_io_statelog dem_io_statelog;

/* Open a log of the states of the particles with the given ids (copied), format DEM_IO_HDF5
 * (datasets time_s, id, position_m (rows x 3), velocity_m_s, angular_velocity_rad_s; one row per
 * particle and logged step) or DEM_IO_CSV (time_s,id,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,
 * wx_rad_s,wy_rad_s,wz_rad_s). A particle that has left the run gets a row of NaN. Rows reach
 * `<path>` at flush and close, as for dem_io_partlog_open. DEM_E_INPUT (no ids, id <= 0),
 * DEM_E_IO, DEM_E_NOMEM. */
int dem_io_statelog_open(dem_ctx *ctx, const char *path, int format, size_t n_ids,
                         const int64_t *ids, dem_io_statelog **out);
/* Continue an existing state log after a restart, as dem_io_partlog_open_existing. */
int dem_io_statelog_open_existing(dem_ctx *ctx, const char *path, int format, size_t n_ids,
                                  const int64_t *ids, dem_io_statelog **out);
/* Append the rows of the current time. */
int dem_io_statelog_append(dem_io_statelog *log);
int dem_io_statelog_flush(dem_io_statelog *log);
/* Flush, close and free (NULL-safe; sets *log = NULL even on failure). DEM_E_IO. */
int dem_io_statelog_close(dem_io_statelog **log);

#ifdef __cplusplus
}
#endif
#endif
