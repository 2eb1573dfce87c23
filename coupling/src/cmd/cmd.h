/* cmd.h: the `elevsim` command's subcommands. Each subcommand is one file cmd_<name>.c defining
 * `int cmd_<name>(int argc, char **argv)` (argv[0] is the subcommand name) and one line in
 * cmd_list.h. A subcommand returns the process exit status: 0 success, 1 failure (message
 * printed on stderr naming file, line and key), 2 usage error. */
#ifndef ELEVSIM_CMD_H
#define ELEVSIM_CMD_H

#include <stdio.h>

#define ELEVSIM_CMD(name, summary) int cmd_##name(int argc, char **argv);
#include "cmd_list.h"
#undef ELEVSIM_CMD

/* Print a progress line "\r<text>" to stderr when it is a terminal, else a line every
 * `every_s` seconds of wall time. Returns 1 when it printed. */
int cmd_progress(double every_s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Write text to path atomically (path.tmp, then renamed): 0, or 1 after a message on stderr. */
int cmd_write_text(const char *path, const char *text);
/* Write <prefix>_paraview.py, the ParaView state of a coupled run's snapshots
 * (paraview_state.c): 0, or 1 after a message on stderr. */
int cmd_write_paraview_state(const char *prefix);
/* Wall-clock seconds since an arbitrary start. */
double cmd_wall_s(void);
/* "elevsim <version> (git <revision>)\ndata: <data directory>\n" on f. */
void cmd_print_version(FILE *f);

#endif
