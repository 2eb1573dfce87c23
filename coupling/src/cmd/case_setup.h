/* case_setup.h: how the coupled subcommands (run, fill) open an elevator case with their shared
 * options and start its bed; the settings and the drive train themselves are the libraries'
 * (cpl/case.h, mdl_elevator_drive_create). */
#ifndef ELEVSIM_CMD_CASE_SETUP_H
#define ELEVSIM_CMD_CASE_SETUP_H

#include <stddef.h>

#include <cpl/sim.h>
#include <drive/ctx.h>
#include <mdl/ctx.h>
#include <mdl/elevator.h>

#include "cmd_opts.h"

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

/* A coupled case opened for a subcommand (run, fill): the case, its machine, the drive train,
 * the coupled sim (which owns the drive once created), its DEM and settings, the converter
 * frequency, the run's duration and the output prefix. */
typedef struct {
    mdl_ctx *m;
    mdl_elevator_case *ec;
    const mdl_elevator_settings *S;
    drive_params P; /* the case's machine, its take-up force overridden when asked */
    drive_ctx *drv;
    cpl_sim *sim;
    dem_ctx *d;
    cpl_settings cs;
    double f_Hz, duration_s;
    char prefix[2048];
    char ck_path[2100]; /* --checkpoint, else <prefix>_checkpoint.h5 */
} cmd_coupled;

/* The checkpoint schedule of a coupled command (run, fill): a checkpoint at the multiples of
 * every_s of machine time (so that a resumed run takes them where the uninterrupted one did)
 * and at a stop signal (cmd_stop_signal). */
typedef struct {
    double every_s, next_s;
    double kill_at_s; /* fault injection for the tests (ELEVSIM_TEST_KILL_AT_S): SIGKILL there */
} cmd_ckpt;
/* The schedule of every_s (0: signals only) for a run whose clock is at t_s. */
void cmd_ckpt_start(cmd_ckpt *k, double every_s, double t_s);
/* 1 when a checkpoint is due at t_s (the schedule or a signal), the schedule moved past t_s. */
int cmd_ckpt_due(cmd_ckpt *k, double t_s);
/* After a checkpoint written to path at t_s: with a stop signal, say where it stopped and how
 * to go on. */
void cmd_ckpt_written(const char *cmd, const char *path, double t_s);
/* The tests' fault injection: SIGKILL once the clock reaches kill_at_s. */
void cmd_ckpt_fault(const cmd_ckpt *k, double t_s);

/* Open o->case_path for `cmd` with the shared options applied (duration, frequency, speed,
 * exchange interval, prescribed path, output prefix), takeup_N (> 0: the machine's take-up
 * force): the case, the drive and the initialised coupled sim; the bed is the caller's
 * (cmd_case_bed). 0, or 1 with "<cmd>: <case>: <why>" on stderr and nothing left open. */
int cmd_coupled_open(const char *cmd, const cmd_coupled_opts *o, double takeup_N,
                     cmd_coupled *c);
/* The coupled checkpoint o->resume into c's sim (--resume, or --branch: the case's material
 * values where they differ, each printed on stderr, under --quiet too); *blk, *n: the caller's
 * block (free it). 0, or 1 with "<cmd>: --resume|--branch: <why>" on stderr. */
int cmd_checkpoint_read(const char *cmd, const cmd_coupled *c, const cmd_coupled_opts *o,
                        void **blk, size_t *n);
/* Free what cmd_coupled_open made (safe on a zeroed or closed one). */
void cmd_coupled_close(cmd_coupled *c);

#endif
