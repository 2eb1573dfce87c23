/* cmd.h: the `elevsim` command's subcommands. Each subcommand is one file cmd_<name>.c defining
 * `int cmd_<name>(int argc, char **argv)` (argv[0] is the subcommand name) and one line in
 * cmd_list.h. A subcommand returns the process exit status: 0 success, 1 failure (message
 * printed on stderr naming file, line and key), 2 usage error. */
#ifndef ELEVSIM_CMD_H
#define ELEVSIM_CMD_H

#define ELEVSIM_CMD(name, summary) int cmd_##name(int argc, char **argv);
#include "cmd_list.h"
#undef ELEVSIM_CMD

/* Print a progress line "\r<text>" to stderr when it is a terminal, else a line every
 * `every_s` seconds of wall time. Returns 1 when it printed. */
int cmd_progress(double every_s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Wall-clock seconds since an arbitrary start. */
double cmd_wall_s(void);
/* The first time t0 + k every (k integer) after t + eps, for a periodic output last due at t0.
 * Computed, not stepped: `next += every` stops moving when every is below next's resolution. */
double cmd_next_due(double t0, double every, double t, double eps);

#endif
