/* scooping_support.h: what the long coupled validations (scooping, direct flow) share: a number from a JSON summary,
 * the mean of a CSV column over a time window, and the empty elevator's electric power at a
 * converter frequency over a window (the drive train alone, same machine, no loads). */
#ifndef ELEVSIM_TESTS_SCOOPING_SUPPORT_H
#define ELEVSIM_TESTS_SCOOPING_SUPPORT_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <drive/ctx.h>
#include <mdl/machine.h>

static inline double json_num(const char *path, const char *key)
{
    FILE *f = fopen(path, "r");
    if (!f) return NAN;
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    char pat[128];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = strstr(buf, pat);
    return p ? atof(p + strlen(pat)) : NAN;
}

/* Mean of a CSV column (header row, comma separated) over t in [t0, t1]. */
static inline double csv_mean(const char *path, const char *col, double t0, double t1)
{
    FILE *f = fopen(path, "r");
    if (!f) return NAN;
    static char line[4096];
    int ci = -1, c = 0;
    if (fgets(line, sizeof line, f))
        for (char *tok = strtok(line, ",\n"); tok; tok = strtok(NULL, ",\n"), c++)
            if (!strcmp(tok, col)) ci = c;
    double s = 0;
    long n = 0;
    while (ci >= 0 && fgets(line, sizeof line, f)) {
        double t = atof(line), x = NAN;
        char *p = line;
        for (int k = 0; k < ci && p; k++) p = strchr(p + 1, ',');
        if (p) x = atof(p + (ci > 0));
        if (t >= t0 && t <= t1 && isfinite(x)) s += x, n++;
    }
    fclose(f);
    return n ? s / n : NAN;
}

static inline double empty_power_window(double f, double v, double T, double t0)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    char path[4096];
    drive_params p;
    mdl_machine_path(m, "validation-elevator", path, sizeof path);
    mdl_machine_load(m, path, &p);
    mdl_ctx_free(&m);
    drive_ctx *d = NULL;
    const double ts[1] = {0}, f0[1] = {f};
    double s = 0;
    int n = 0;
    if (drive_ctx_create(&p, &d) || drive_set_schedule(d, 1, ts, f0) ||
        drive_set_initial_speed(d, v) || drive_ctx_init(d)) {
        drive_ctx_free(&d);
        return NAN;
    }
    for (int k = 1; k * 1e-3 <= T + 1e-9; k++) {
        if (drive_advance_to(d, k * 1e-3)) break;
        if (k * 1e-3 < t0 - 1e-9) continue;
        drive_outputs o;
        drive_get_outputs(d, &o);
        s += o.power_W, n++;
    }
    drive_ctx_free(&d);
    return n ? s / n : NAN;
}

#endif
