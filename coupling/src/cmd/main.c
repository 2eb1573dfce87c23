/* elevsim: command-line entry point. Dispatches to the subcommands of cmd_list.h; answers
 * `--version` for all of them (docs/command-line.md) and points the models library at the data
 * installed beside the executable. */
#include "cmd.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>
#include <mdl/data.h>
#include <mdl/dem_run.h>

#include "elevsim_version.h"

#include <dem/io.h>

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

void cmd_print_version(FILE *f)
{
    fprintf(f, "elevsim %s (git %s)\ndata: %s\n", ELEVSIM_VERSION, ELEVSIM_GIT_REVISION,
            mdl_data_dir());
}

/* An installed elevsim is <P>/bin/elevsim with its data in <P>/share/elevsim: found from the
 * executable's own path, so the tree works wherever it is copied (ELEVSIM_DATA still wins). */
static void find_data(void)
{
    char exe[4096], dir[4200];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) return;
    exe[n] = '\0';
    char *sl = strrchr(exe, '/');
    if (!sl) return;
    *sl = '\0';
    snprintf(dir, sizeof dir, "%s/../share/elevsim", exe);
    if (mdl_data_dir_is_valid(dir)) mdl_data_set_dir(dir);
}

static volatile sig_atomic_t stop_signal;
static void on_stop_signal(int sig) { stop_signal = sig; }

void cmd_catch_stop_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int cmd_stop_signal(void) { return (int)stop_signal; }

double cmd_wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

const char *cmd_json_escape(const char *s, char *buf, size_t len)
{
    size_t n = 0;
    for (; s && *s; s++) {
        const unsigned char c = (unsigned char)*s;
        char e[8];
        int k;
        if (c == '"' || c == '\\') k = snprintf(e, sizeof e, "\\%c", c);
        else if (c < 0x20) k = snprintf(e, sizeof e, "\\u%04x", c);
        else e[0] = (char)c, e[1] = '\0', k = 1;
        if (n + (size_t)k + 1 > len) break;
        memcpy(buf + n, e, (size_t)k);
        n += (size_t)k;
    }
    /* a cut must not split a UTF-8 sequence */
    if (s && *s)
        while (n > 0 && ((unsigned char)buf[n - 1] & 0xC0) == 0x80) n--;
    if (s && *s && n > 0 && ((unsigned char)buf[n - 1] & 0xC0) == 0xC0) n--;
    if (len) buf[n] = '\0';
    return buf;
}

int cmd_write_atomic(const char *cmd, dem_ctx *d, const char *path, const char *data, size_t len,
                     int json)
{
    char tmp[4200];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp) {
        fprintf(stderr, "%s: %s: path too long\n", cmd, path);
        return -1;
    }
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        fprintf(stderr, "%s: %s: cannot write: %s\n", cmd, tmp, strerror(errno));
        return -1;
    }
    int in_str = 0;
    for (size_t i = 0; i < len;) {
        const char c = data[i];
        if (json && !in_str) {
            /* printf's "inf", "-inf", "nan", "-nan": JSON has no such numbers */
            size_t j = i + (c == '-');
            if (j < len && (data[j] == 'i' || data[j] == 'n') &&
                !(len - j >= 4 && !memcmp(data + j, "null", 4))) {
                while (j < len && isalpha((unsigned char)data[j])) j++;
                fputs("null", f);
                i = j;
                continue;
            }
        }
        if (json && in_str && c == '\\' && i + 1 < len) { /* an escape: copied whole */
            fputc(c, f);
            fputc(data[i + 1], f);
            i += 2;
            continue;
        }
        if (json && c == '"') in_str = !in_str;
        fputc(c, f);
        i++;
    }
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    if (bad) {
        fprintf(stderr, "%s: %s: write failed\n", cmd, tmp);
        remove(tmp);
        return -1;
    }
    if (dem_io_commit(d, tmp, path)) {
        fprintf(stderr, "%s: %s\n", cmd, dem_ctx_errmsg(d));
        return -1;
    }
    return 0;
}

double cmd_next_due(double t0, double every, double t, double eps)
{
    return mdl_next_due(t0, every, t, eps);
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
    /* GSL's default handler aborts; libraries check every GSL status instead (docs/style.md §3). */
    gsl_set_error_handler_off();
    if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    find_data();
    /* `--version` anywhere before a `--`, for every subcommand alike */
    for (int i = 1; i < argc && strcmp(argv[i], "--"); i++)
        if (!strcmp(argv[i], "--version")) {
            cmd_print_version(stdout);
            return 0;
        }
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++)
        if (name_eq(argv[1], cmds[i].name)) return cmds[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "elevsim: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
