/* case_setup.h: what every coupled subcommand (run, fill, synth --coupled, sweep discharge)
 * builds from an elevator case in the same way, so that a case key (wear, drum parts, machine
 * effects) reaches all of them and not only the one command that was edited last. */
#ifndef ELEVSIM_CMD_CASE_SETUP_H
#define ELEVSIM_CMD_CASE_SETUP_H

#include <stddef.h>

#include <cpl/sim.h>
#include <drive/ctx.h>
#include <mdl/ctx.h>
#include <mdl/elevator.h>

/* The coupling settings of case S: bucket mesh and material, the case's exchange interval,
 * wear on the buckets, the boot and head drum parts; the case keeps the DEM (borrow_dem). */
cpl_settings cmd_case_cpl_settings(const mdl_elevator_settings *S);

/* The drive train of case S on machine P (the case's machine, possibly changed by the caller):
 * the converter held at f_Hz from t = 0, the belt started at v0_m_s (when > 0) and the machine
 * file's `effects:` switched on. 0, or 1 with "<cmd>: <case>: drive: <why>" on stderr. */
int cmd_case_drive(const char *cmd, const char *case_path, mdl_ctx *m,
                   const mdl_elevator_settings *S, const drive_params *P, double f_Hz,
                   double v0_m_s, drive_ctx **out);

/* The bed a coupled run starts from: the DEM state of restart_in (NULL: the case's own
 * insertion) with the audit rebased on it, then settle_s of settling with the machine parked
 * (0: none; the wear account then restarts: it counts the run), then the state written to
 * restart_out (NULL: not). Progress on stderr unless quiet. 0, or 1 with
 * "<cmd>: <case>: <why>" on stderr. */
int cmd_case_bed(const char *cmd, const char *case_path, cpl_sim *sim, const char *restart_in,
                 double settle_s, const char *restart_out, int quiet);

/* The output prefix: out_prefix if given, else the case's run.output_prefix, else its name;
 * the directory of the prefix (one level, e.g. out/) is made when missing. */
void cmd_case_prefix(const mdl_elevator_settings *S, const char *out_prefix, char *prefix,
                     size_t n);

#endif
