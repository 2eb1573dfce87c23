/* elevsim: command-line entry point. Dispatches to the subcommands of cmd_list.h. */
#include "cmd.h"

#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

typedef struct {
    const char *name, *summary;
    int (*fn)(int, char **);
} cmd_entry;

static const cmd_entry cmds[] = {
#define ELEVSIM_CMD(name, summary) {#name, summary, cmd_##name},
#include "cmd_list.h"
#undef ELEVSIM_CMD
};

/* A command's C name spells '-' as '_' (calibrate_material is typed calibrate-material). */
static int name_eq(const char *arg, const char *name)
{
    for (; *arg && *name; arg++, name++)
        if (*arg != *name && !(*name == '_' && *arg == '-')) return 0;
    return *arg == *name;
}

static void usage(FILE *f)
{
    fprintf(f, "elevsim: coupled DEM + drive-train simulator for bucket elevators\n"
               "usage: elevsim <command> [args]\n\ncommands:\n");
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        char name[64];
        snprintf(name, sizeof name, "%s", cmds[i].name);
        for (char *c = name; *c; c++)
            if (*c == '_') *c = '-';
        fprintf(f, "  %-10s %s\n", name, cmds[i].summary);
    }
}

double cmd_wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double cmd_next_due(double t0, double every, double t, double eps)
{
    const double k = floor((t + eps - t0) / every) + 1;
    double next = t0 + k * every;
    if (!(next > t + eps)) next = t0 + (k + 1) * every; /* k rounded down */
    if (!(next > t + eps)) next = t + eps + every;      /* every below t's resolution */
    return next;
}

int cmd_progress(double every_s, const char *fmt, ...)
{
    static double last = -1e30; /* the command is single-threaded; libraries hold no state */
    int tty = isatty(2);
    double now = cmd_wall_s();
    if (now - last < (tty ? 0.2 : every_s)) return 0;
    last = now;
    va_list ap;
    va_start(ap, fmt);
    fputs(tty ? "\r" : "", stderr);
    vfprintf(stderr, fmt, ap);
    fputs(tty ? "\033[K" : "\n", stderr);
    va_end(ap);
    return 1;
}

int main(int argc, char **argv)
{
    /* GSL's default handler aborts; libraries check every GSL status instead (STYLE.md §3). */
    gsl_set_error_handler_off();
    if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (name_eq(argv[1], cmds[i].name)) return cmds[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "elevsim: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
