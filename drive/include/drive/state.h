/* drive/state.h: the drive train's state as a flat array of doubles, for checkpoints.
 *
 * A checkpoint is taken between two drive_advance_to calls: drive_state_get copies the time,
 * the CVODE state vector (belt nodes, spans, drums, take-up, motor, energy flows) and the held
 * loads; drive_state_set puts them into a context created and initialised from the same
 * parameters. CVODE's multistep history (its Nordsieck array, step size and order) is not part
 * of the state: a restored context restarts it, as after a schedule break point. A run that
 * writes a checkpoint calls drive_restart_history at the same time, so that the run which goes
 * on and the run resumed from the file take the same steps and agree bit for bit
 * (tests/drive/state_resume.c). */
#ifndef ELEVSIM_DRIVE_STATE_H
#define ELEVSIM_DRIVE_STATE_H

#include <stddef.h>
#include <drive/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Number of doubles drive_state_get writes (after drive_ctx_init). DRIVE_OK, DRIVE_E_INPUT. */
int drive_state_size(const drive_ctx *ctx, size_t *n);
/* Copy the state into buf[0 .. n). DRIVE_OK, DRIVE_E_INPUT (before init, n too small). */
int drive_state_get(const drive_ctx *ctx, double *buf, size_t n);
/* Replace the state of an initialised context by buf (from drive_state_get of a context of the
 * same parameters) and restart the integrator's history there. The schedule and the effects
 * are the context's own (set them as for the original run). DRIVE_E_INPUT names what does not
 * match (layout version, state size, bucket count, a value that is not finite). */
int drive_state_set(drive_ctx *ctx, const double *buf, size_t n);
/* Restart CVODE's multistep history and the linear solver's factorisation at the current
 * state, as drive_state_set does. DRIVE_OK, DRIVE_E_INPUT (before init), DRIVE_E_INTERNAL. */
int drive_restart_history(drive_ctx *ctx);

#ifdef __cplusplus
}
#endif

#endif
