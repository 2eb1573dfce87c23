/* cmd_opts.c: the coupled subcommands' command line (cmd_opts.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_opts.h"

int cmd_opt_number(const char *cmd, const char *opt, const char *text, double lo, double hi,
                   double *out)
{
    char *end = NULL;
    errno = 0;
    const double v = text ? strtod(text, &end) : NAN;
    if (!text || end == text || *end || errno == ERANGE || !isfinite(v)) {
        fprintf(stderr, "%s: %s '%s': not a number\n", cmd, opt, text ? text : "");
        return -1;
    }
    if (v < lo || v > hi) {
        fprintf(stderr, "%s: %s %s: outside [%g, %g]\n", cmd, opt, text, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

void cmd_opt_deprecated(const char *cmd, const char *old_name, const char *new_name)
{
    fprintf(stderr, "%s: %s is deprecated, use %s\n", cmd, old_name, new_name);
}

/* The shared options: name, whether it takes a value, code, the value's range, and for an old
 * spelling the current name. */
static const cmd_opt_spec shared[] = {
    {{"duration-s", required_argument, NULL, CMD_OPT_DURATION}, 1e-9, 1e7, NULL},
    {{"duration", required_argument, NULL, CMD_OPT_DURATION}, 1e-9, 1e7, "duration-s"},
    {{"exchange-every", required_argument, NULL, CMD_OPT_EXCHANGE_EVERY}, 1, 1e9, NULL},
    {{"out", required_argument, NULL, CMD_OPT_OUT}, 0, 0, NULL},
    {{"frequency-Hz", required_argument, NULL, CMD_OPT_FREQUENCY}, 1e-9, 1000, NULL},
    {{"frequency", required_argument, NULL, CMD_OPT_FREQUENCY}, 1e-9, 1000, "frequency-Hz"},
    {{"speed", required_argument, NULL, CMD_OPT_SPEED}, 0, 100, NULL},
    {{"prescribed", required_argument, NULL, CMD_OPT_PRESCRIBED}, 1e-9, 100, NULL},
    {{"settle-s", required_argument, NULL, CMD_OPT_SETTLE}, 0, 1e6, NULL},
    {{"settle", required_argument, NULL, CMD_OPT_SETTLE}, 0, 1e6, "settle-s"},
    {{"restart", required_argument, NULL, CMD_OPT_RESTART}, 0, 0, NULL},
    {{"save-restart", required_argument, NULL, CMD_OPT_SAVE_RESTART}, 0, 0, NULL},
    {{"no-plots", no_argument, NULL, CMD_OPT_NO_PLOTS}, 0, 0, NULL},
    {{"quiet", no_argument, NULL, CMD_OPT_QUIET}, 0, 0, NULL},
    {{"help", no_argument, NULL, CMD_OPT_HELP}, 0, 0, NULL},
    {{"threads", required_argument, NULL, CMD_OPT_THREADS}, 1, 256, NULL},
    {{"checkpoint-every-s", required_argument, NULL, CMD_OPT_CK_EVERY}, 1e-9, 1e9, NULL},
    {{"checkpoint", required_argument, NULL, CMD_OPT_CK_PATH}, 0, 0, NULL},
    {{"resume", required_argument, NULL, CMD_OPT_RESUME}, 0, 0, NULL},
    {{"branch", required_argument, NULL, CMD_OPT_BRANCH}, 0, 0, NULL},
};
enum { N_SHARED = sizeof shared / sizeof *shared };

static void set_shared(cmd_coupled_opts *o, int code, double v, const char *text)
{
    switch (code) {
    case CMD_OPT_DURATION: o->duration_s = v; break;
    case CMD_OPT_EXCHANGE_EVERY: o->exchange_every = (long)v; break;
    case CMD_OPT_OUT: o->out_prefix = text; break;
    case CMD_OPT_FREQUENCY: o->frequency_Hz = v; break;
    case CMD_OPT_SPEED: o->speed_m_s = v; break;
    case CMD_OPT_PRESCRIBED: o->prescribed_m_s = v; break;
    case CMD_OPT_SETTLE: o->settle_s = v; break;
    case CMD_OPT_RESTART: o->restart_in = text; break;
    case CMD_OPT_SAVE_RESTART: o->restart_out = text; break;
    case CMD_OPT_NO_PLOTS: o->plots = 0; break;
    case CMD_OPT_QUIET: o->quiet = 1; break;
    case CMD_OPT_THREADS: o->threads = (int)v; break;
    case CMD_OPT_CK_EVERY: o->ck_every_s = v; break;
    case CMD_OPT_CK_PATH: o->ck_path = text; break;
    case CMD_OPT_RESUME: o->resume = text, o->branch = 0; break;
    case CMD_OPT_BRANCH: o->resume = text, o->branch = 1; break;
    }
}

/* The value of option `s` given as `text`: NAN without one; -1 on a bad number. */
static int read_value(const char *cmd, const cmd_opt_spec *s, const char *text, double *v)
{
    *v = NAN;
    if (s->opt.has_arg == no_argument || (s->lo == 0 && s->hi == 0)) return 0;
    char name[64];
    snprintf(name, sizeof name, "--%s", s->opt.name);
    if (cmd_opt_number(cmd, name, text, s->lo, s->hi, v)) return -1;
    if (s->opt.val == CMD_OPT_EXCHANGE_EVERY && *v != floor(*v)) {
        fprintf(stderr, "%s: %s %s: not a whole number of DEM steps\n", cmd, name, text);
        return -1;
    }
    if (s->opt.val == CMD_OPT_THREADS && *v != floor(*v)) {
        fprintf(stderr, "%s: %s %s: not a whole number of threads\n", cmd, name, text);
        return -1;
    }
    return 0;
}

int cmd_coupled_parse(const char *cmd, int argc, char **argv, const cmd_opt_spec *own, int n_own,
                      cmd_opt_fn fn, void *user, cmd_coupled_opts *o)
{
    *o = (cmd_coupled_opts){.speed_m_s = -1, .prescribed_m_s = -1, .plots = 1};
    const int n = N_SHARED + n_own;
    struct option *lo = calloc((size_t)n + 1, sizeof *lo);
    int rc = lo ? 0 : 2;
    for (int i = 0; !rc && i < n; i++) lo[i] = i < N_SHARED ? shared[i].opt : own[i - N_SHARED].opt;
    /* '+': stop at the case path (no permutation), so that an option with two values can take
     * its second from argv; ':': report a missing value as ':' instead of printing; -h = --help,
     * -o = --out */
    opterr = 0;
    optind = 0;
    while (!rc) {
        int idx = -1;
        int c = getopt_long(argc, argv, "+:ho:", lo, &idx);
        if (c == 'o') { /* -o PREFIX: the shared --out */
            c = CMD_OPT_OUT;
            for (idx = 0; idx < N_SHARED && shared[idx].opt.val != CMD_OPT_OUT; idx++) continue;
        }
        if (c == -1) {
            if (optind >= argc) break;
            const int rest = !strcmp(argv[optind - 1], "--"); /* all after "--" is positional */
            if (o->case_path) {
                fprintf(stderr, "%s: one case file, not '%s' too\n", cmd, argv[optind]);
                rc = 2;
                break;
            }
            o->case_path = argv[optind++];
            if (rest && optind < argc) {
                fprintf(stderr, "%s: one case file, not '%s' too\n", cmd, argv[optind]);
                rc = 2;
            }
            if (rest) break;
            continue;
        }
        if (c == '?' || c == ':') {
            fprintf(stderr, c == '?' ? "%s: unknown option '%s'\n" : "%s: option '%s' needs a value\n",
                    cmd, argv[optind - 1]);
            rc = 2;
            break;
        }
        if (c == CMD_OPT_HELP || c == 'h') {
            rc = 1;
            break;
        }
        double v;
        const cmd_opt_spec *sp = idx < 0 ? NULL : idx < N_SHARED ? shared + idx : own + (idx - N_SHARED);
        if (!sp || read_value(cmd, sp, optarg, &v)) {
            rc = 2;
            break;
        }
        if (sp->renamed_to) {
            char o1[72], o2[72];
            snprintf(o1, sizeof o1, "--%s", sp->opt.name);
            snprintf(o2, sizeof o2, "--%s", sp->renamed_to);
            cmd_opt_deprecated(cmd, o1, o2);
        }
        if ((c == CMD_OPT_RESUME || c == CMD_OPT_BRANCH) && o->resume) {
            fprintf(stderr, "%s: --resume and --branch: one checkpoint to start from\n", cmd);
            rc = 2;
            break;
        }
        if (idx < N_SHARED) set_shared(o, c, v, optarg);
        else if (fn(user, c, v, optarg, argc, argv, &optind)) rc = 2;
    }
    if (!rc && !o->case_path) {
        fprintf(stderr, "%s: no case file given\n", cmd);
        rc = 2;
    }
    free(lo);
    return rc;
}
