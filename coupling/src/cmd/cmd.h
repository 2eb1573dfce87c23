/* cmd.h: the `elevsim` command's subcommands. Each subcommand is one file cmd_<name>.c defining
 * `int cmd_<name>(int argc, char **argv)` (argv[0] is the subcommand name) and one line in
 * cmd_list.h. A subcommand returns the process exit status: 0 success, 1 failure (message
 * printed on stderr naming file, line and key), 2 usage error. */
#ifndef ELEVSIM_CMD_H
#define ELEVSIM_CMD_H

#include <stddef.h>
#include <stdio.h>

#include <dem/ctx.h>

#define ELEVSIM_CMD(name, summary) int cmd_##name(int argc, char **argv);
#include "cmd_list.h"
#undef ELEVSIM_CMD

/* Print a progress line "\r<text>" to stderr when it is a terminal, else a line every
 * `every_s` seconds of wall time. Returns 1 when it printed. */
int cmd_progress(double every_s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Write <prefix>_paraview.py, the ParaView state of a coupled run's snapshots
 * (paraview_state.c), atomically through cmd_write_atomic: 0, or 1 after a message on stderr
 * naming `cmd`. */
int cmd_write_paraview_state(const char *cmd, dem_ctx *d, const char *prefix);
/* Wall-clock seconds since an arbitrary start. */
double cmd_wall_s(void);
/* `s` as the inside of a JSON string (quote, backslash and control characters escaped) in buf;
 * cut short at a character boundary when buf is too small. Returns buf. */
const char *cmd_json_escape(const char *s, char *buf, size_t len);
/* Write `len` bytes of `data` to `path` atomically (`<path>.tmp`, fsync, rename: a reader or a
 * crash sees the old file or the new one, never half of one). json: bare inf and nan numbers
 * (outside strings) are written as null, so the file stays JSON. 0, or -1 with a message on
 * stderr naming `cmd` and the path. */
int cmd_write_atomic(const char *cmd, dem_ctx *d, const char *path, const char *data, size_t len,
                     int json);
/* The first time t0 + k every (k integer) after t + eps, for a periodic output last due at t0.
 * Computed, not stepped: `next += every` stops moving when every is below next's resolution. */
double cmd_next_due(double t0, double every, double t, double eps);
/* "elevsim <version> (git <revision>)\ndata: <data directory>\n" on f. */
void cmd_print_version(FILE *f);
/* SIGINT and SIGTERM set a flag instead of ending the process, so that a long run stops at its
 * next checkpoint boundary with a checkpoint (run, fill). The flag is the command layer's (a
 * library keeps no process state). */
void cmd_catch_stop_signals(void);
/* The signal that asked the run to stop, or 0. */
int cmd_stop_signal(void);

#endif
