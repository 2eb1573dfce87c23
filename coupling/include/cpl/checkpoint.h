/* cpl/checkpoint.h: checkpoint and resume of a coupled run.
 *
 * A checkpoint is one HDF5 file: the DEM's restart (dem/io.h: particles, contact history,
 * parts, inserters, RNG) with a group /coupled that holds the drive train's state
 * (drive/state.h), the coupling's counters (energy references, bucket impulses and work, the
 * exchange correction) and, optionally, an opaque block of the caller's own (a command's
 * accumulated series). It is written between two exchange intervals, to `<path>.part` and
 * renamed onto `path` when complete, so a run killed while writing leaves the previous
 * checkpoint intact.
 *
 * Writing restarts the drive integrator's multistep history (drive_restart_history): the run
 * that goes on and a run resumed from the file take the same steps, and on the same thread
 * count the two agree bit for bit (tests/coupling/checkpoint_resume.c). */
#ifndef ELEVSIM_CPL_CHECKPOINT_H
#define ELEVSIM_CPL_CHECKPOINT_H

#include <stddef.h>
#include <cpl/sim.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Write the state of sim (initialised, between exchanges) and user[0 .. user_n) (may be NULL,
 * 0) to path. CPL_OK, CPL_E_INPUT, CPL_E_IO. */
int cpl_sim_checkpoint_write(cpl_sim *sim, const char *path, const void *user, size_t user_n);
/* Replace the state of sim (created and initialised from the same case: machine, DEM case,
 * exchange interval) by the checkpoint at path. *user (may be NULL) receives a malloc'd copy
 * of the caller's block (free it), *user_n its size. CPL_E_IO: the file cannot be read;
 * CPL_E_INPUT: not a coupled checkpoint, or it does not match this case (the message names
 * the item and both values). On failure sim must not be advanced further. */
int cpl_sim_checkpoint_read(cpl_sim *sim, const char *path, void **user, size_t *user_n);
/* Time of the checkpoint at path [s], without reading the state. CPL_OK, CPL_E_IO, CPL_E_INPUT. */
int cpl_checkpoint_time(const char *path, double *t_s, char *err, size_t err_n);

#ifdef __cplusplus
}
#endif

#endif
