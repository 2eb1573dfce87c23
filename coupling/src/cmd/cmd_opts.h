/* cmd_opts.h: the command line of the coupled subcommands (`elevsim run`, `elevsim fill`).
 * getopt_long (glibc) splits the line and names an unknown option or a missing value; the values
 * are read strictly: the whole text must be a finite number within the option's range, else the
 * message names the subcommand, the option and the text ("elevsim run: --duration 'abc': not a
 * number") and the command exits with status 2. atof took "abc" as 0, which meant "the case's
 * duration", and "1e-3x" as 1e-3, without a word. */
#ifndef ELEVSIM_CMD_OPTS_H
#define ELEVSIM_CMD_OPTS_H

#include <getopt.h>

/* The spelling every subcommand follows (docs/command-line.md): a value with a unit carries
 * the unit in its name (--duration-s, --frequency-Hz, --takeup-force-N, --settle-s), outputs go
 * to -o/--out, --threads sets the DEM's OpenMP threads, --help prints on stdout and exits 0,
 * --version is answered by main.c. An older spelling still works for one release and prints
 * which name replaces it. */

/* The options both subcommands take (the coupled case, its drive and its restart). */
typedef struct {
    const char *case_path, *out_prefix, *restart_in, *restart_out;
    double duration_s;     /* 0: the case's run.duration_s */
    double frequency_Hz;   /* 0: the case's drive.frequency_Hz */
    double speed_m_s;      /* < 0: the case's drive.initial_speed_m_s */
    double prescribed_m_s; /* < 0: the coupled drive; > 0: the rigid path at this speed */
    double settle_s;
    long exchange_every; /* 0: the case's coupling.exchange_every */
    int threads;         /* 0: the DEM case's run.threads */
    int plots, quiet;
    double ck_every_s;   /* --checkpoint-every-s (0: only on a stop signal) */
    const char *ck_path; /* --checkpoint (NULL: <prefix>_checkpoint.h5, cmd_coupled.ck_path) */
    const char *resume;  /* --resume FILE, or --branch FILE */
    int branch;          /* --branch: resume with the case's material values (dem/io.h) */
} cmd_coupled_opts;

/* getopt_long codes of the shared options (above any short option's character) */
enum {
    CMD_OPT_DURATION = 256,
    CMD_OPT_EXCHANGE_EVERY,
    CMD_OPT_OUT,
    CMD_OPT_FREQUENCY,
    CMD_OPT_SPEED,
    CMD_OPT_PRESCRIBED,
    CMD_OPT_SETTLE,
    CMD_OPT_RESTART,
    CMD_OPT_SAVE_RESTART,
    CMD_OPT_NO_PLOTS,
    CMD_OPT_BRANCH,
    CMD_OPT_QUIET,
    CMD_OPT_HELP,
    CMD_OPT_THREADS,
    CMD_OPT_CK_EVERY,
    CMD_OPT_CK_PATH,
    CMD_OPT_RESUME,
    CMD_OPT_OWN /* a subcommand numbers its own options from here */
};

/* A subcommand's own option: getopt_long's entry, the range its value must lie in (both 0
 * for an option without a number), and for an old spelling the current name (without the
 * dashes; NULL for a current name). */
typedef struct {
    struct option opt;
    double lo, hi;
    const char *renamed_to;
} cmd_opt_spec;

/* Called with each of the subcommand's own options: the code, the value read (NAN for an option
 * without one), the raw text and the next unread argv index (for an option with two values,
 * which it then takes with cmd_opt_number and advances). Returns 0, or -1 after printing why. */
typedef int (*cmd_opt_fn)(void *user, int code, double value, const char *text, int argc,
                          char **argv, int *next);

/* Parse argv (argv[0] the subcommand's name; `cmd` the name for messages, "elevsim run"):
 * the shared options into *o (defaults first), the subcommand's own (n_own specs) through own(),
 * and the one positional case path. Returns 0, 1 when --help was asked for (nothing else read),
 * or 2 on a usage error, the reason printed on stderr. An old spelling prints
 * "<cmd>: --old is deprecated, use --new" on stderr and counts as the new one. */
int cmd_coupled_parse(const char *cmd, int argc, char **argv, const cmd_opt_spec *own, int n_own,
                      cmd_opt_fn fn, void *user, cmd_coupled_opts *o);

/* The whole of `text` a finite number in [lo, hi] into *out: 0; else a message on stderr naming
 * cmd, opt and the text, and -1. */
/* "<cmd>: --old is deprecated, use --new" on stderr (for the subcommands that parse by hand). */
void cmd_opt_deprecated(const char *cmd, const char *old_name, const char *new_name);
int cmd_opt_number(const char *cmd, const char *opt, const char *text, double lo, double hi,
                   double *out);

#endif
