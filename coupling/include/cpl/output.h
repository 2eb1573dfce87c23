/* cpl/output.h: output of a coupled run besides the DEM's particle snapshots (dem/io.h):
 *   - geometry snapshots: every part's surface (buckets at their current pose, casing) as
 *     triangles and the belt's pitch line as a closed polyline, one HDF5 file per snapshot
 *     `<prefix>_geom_NNNNNN.h5` and a temporal XDMF collection `<prefix>_geom.xdmf` that ParaView
 *     opens next to the particles' `<prefix>.xdmf` (docs/coupled-run.md);
 *   - the run's time series (power, torques, tensions, deflections) as CSV.
 * Only *_io.c files include hdf5.h (docs/style.md). */
#ifndef ELEVSIM_CPL_OUTPUT_H
#define ELEVSIM_CPL_OUTPUT_H

#include <cpl/sim.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cpl_geom_out cpl_geom_out;

/* Open a geometry series for sim (borrowed; must outlive the writer). The belt is sampled at
 * n_belt points along the loop (>= 8). Nothing is written at open. CPL_E_INPUT, CPL_E_NOMEM. */
int cpl_geom_open(cpl_sim *sim, const char *prefix, int n_belt, cpl_geom_out **out);
/* Write the current geometry as the next snapshot and rewrite the XDMF. CPL_E_IO names the
 * path. */
int cpl_geom_write(cpl_geom_out *g);
/* Continue the series a checkpointed run wrote: its first n snapshots, at DEM times
 * times[0 .. n), are on disk and stay; the XDMF is rewritten with exactly them (a later one,
 * written by the interrupted run after its checkpoint, is dropped and its number reused), and
 * the next cpl_geom_write is snapshot n. Call on a freshly opened series. CPL_E_IO, CPL_E_NOMEM. */
int cpl_geom_continue(cpl_geom_out *g, long n, const double *times);
/* Close (NULL-safe); the files stay. */
void cpl_geom_close(cpl_geom_out **g);
/* The message of the last failure. */
const char *cpl_geom_errmsg(const cpl_geom_out *g);
/* Install a handler called on every failure of g (NULL: store only; a new writer reports to its
 * sim's handler). */
int cpl_geom_set_err_handler(cpl_geom_out *g, cpl_err_handler fn, void *user);

#ifdef __cplusplus
}
#endif
#endif
