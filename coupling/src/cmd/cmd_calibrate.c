/* elevsim calibrate [-o DIR] [--check REC.csv]... REC.csv [REC.csv ...]: close the loop on
 * test-rig recordings (models/include/mdl/calibrate.h). Writes DIR/report.json (fields:
 * docs/calibrate.md), DIR/report.md with PNG plots (measured vs model before/after, residuals,
 * ACF/CCF) and DIR/machine.yaml (the machine with the chosen effects added), and prints the
 * verdict and the error per channel before and after on stdout. Exit 0 whatever the verdict,
 * 1 on an error (bad recording: file, line, column), 2 on a usage error. */
#include "cmd.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <plplot.h>

#include <cpl/plot.h>

#include <mdl/calibrate.h>
#include <mdl/recording.h>

/* On stdout for --help, on stderr after a usage error; returns 2. */
static int usage(FILE *f)
{
    fprintf(f,      "usage: elevsim calibrate [-o|--out DIR] [--check REC.csv]... REC.csv [REC.csv ...]\n"
                    "  -o, --out DIR   output directory (default calibrate-out)\n"
                    "  --check REC     a recording for the cross-check only (not fitted)\n"
                    "  --no-plots      skip the PNG plots\n"
                    "  -v              progress on stderr\n");
    return 2;
}

/* Finite (x, y) pairs of a series, for PLplot (which draws NaN as garbage). */
static int finite_xy(size_t n, const double *t, const double *y, double *xo, double *yo)
{
    int m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(t[i]) && isfinite(y[i])) xo[m] = t[i], yo[m++] = y[i];
    return m;
}

static void range(int n, const double *y, double *lo, double *hi)
{
    *lo = INFINITY, *hi = -INFINITY;
    for (int i = 0; i < n; i++) *lo = fmin(*lo, y[i]), *hi = fmax(*hi, y[i]);
    if (!(*hi > *lo)) *lo -= 1, *hi += 1;
    double pad = 0.05 * (*hi - *lo);
    *lo -= pad, *hi += pad;
}

/* Two panels: measured (black), declared model (red), final model (blue); residuals below. */
static int plot_series(const char *path, const char *title, size_t n, const double *t, const double *m,
                       const double *b, const double *a)
{
    double *x = malloc(n * sizeof *x), *y1 = malloc(n * sizeof *y1), *y2 = malloc(n * sizeof *y2),
           *y3 = malloc(n * sizeof *y3), *e = malloc(n * sizeof *e);
    if (!x || !y1 || !y2 || !y3 || !e) {
        free(x), free(y1), free(y2), free(y3), free(e);
        return -1;
    }
    cpl_plot_page pg;
    if (cpl_plot_page_begin(&pg, path, 1000, 750, 1, 2, NULL, 0)) {
        free(x), free(y1), free(y2), free(y3), free(e);
        return -1;
    }
    plscol0(1, 0, 0, 0);
    plscol0(2, 200, 30, 30);
    plscol0(3, 30, 60, 200);
    int k = finite_xy(n, t, m, x, y1);
    double lo, hi, lo2, hi2, lo3, hi3;
    range(k, y1, &lo, &hi);
    int k2 = finite_xy(n, t, b, x, y2), k3 = finite_xy(n, t, a, x, y3);
    range(k2, y2, &lo2, &hi2);
    range(k3, y3, &lo3, &hi3);
    lo = fmin(lo, fmin(lo2, lo3)), hi = fmax(hi, fmax(hi2, hi3));
    k = finite_xy(n, t, m, x, y1);
    plcol0(1);
    plenv(x[0], x[k - 1], lo, hi, 0, 0);
    pllab("time [s]", "", title);
    plline(k, x, y1);
    k = finite_xy(n, t, b, x, y2);
    plcol0(2);
    plline(k, x, y2);
    k = finite_xy(n, t, a, x, y3);
    plcol0(3);
    plline(k, x, y3);
    /* residuals */
    int kb = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(m[i]) && isfinite(b[i])) x[kb] = t[i], y1[kb] = m[i] - b[i], y2[kb++] = m[i] - a[i];
    range(kb, y1, &lo2, &hi2);
    range(kb, y2, &lo3, &hi3);
    plcol0(1);
    plenv(x[0], x[kb - 1], fmin(lo2, lo3), fmax(hi2, hi3), 0, 0);
    pllab("time [s]", "residual", "residual: declared (red), with the effect (blue)");
    plcol0(2);
    plline(kb, x, y1);
    plcol0(3);
    plline(kb, x, y2);
    free(x), free(y1), free(y2), free(y3), free(e);
    return cpl_plot_page_end(&pg, NULL, 0) ? -1 : 0;
}

/* ACF of the residual before/after and the CCF with motor speed (declared model). */
static int plot_corr(const char *path, const char *title, int nlag, const double *acf_b, const double *acf_a,
                     const double *ccf)
{
    double *x = malloc((size_t)(2 * nlag) * sizeof *x);
    if (!x) return -1;
    cpl_plot_page pg;
    if (cpl_plot_page_begin(&pg, path, 1000, 750, 1, 2, NULL, 0)) {
        free(x);
        return -1;
    }
    plscol0(1, 0, 0, 0);
    plscol0(2, 200, 30, 30);
    plscol0(3, 30, 60, 200);
    for (int k = 0; k < nlag; k++) x[k] = k;
    plcol0(1);
    plenv(0, nlag - 1, -1, 1, 0, 0);
    pllab("lag [samples]", "ACF", title);
    plcol0(2);
    plline(nlag, x, acf_b);
    plcol0(3);
    plline(nlag, x, acf_a);
    for (int k = 0; k < 2 * nlag - 1; k++) x[k] = k - (nlag - 1);
    plcol0(1);
    plenv(-(nlag - 1), nlag - 1, -1, 1, 0, 0);
    pllab("lag [samples]", "CCF", "declared-model residual vs motor speed");
    plcol0(2);
    plline(2 * nlag - 1, x, ccf);
    free(x);
    return cpl_plot_page_end(&pg, NULL, 0) ? -1 : 0;
}

typedef struct {
    const char *dir;
    const char *paths[MDL_CAL_MAX_REC];
    int fit[MDL_CAL_MAX_REC], n, plots, verbose;
} opts;

/* The options into o: 0; -1 after --help; 2 after a usage error. */
static int parse_opts(int argc, char **argv, opts *o)
{
    for (int i = 1; i < argc; i++) {
        if ((!strcmp(argv[i], "-o") || !strcmp(argv[i], "--out")) && i + 1 < argc) o->dir = argv[++i];
        else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) return usage(stdout), -1;
        else if (!strcmp(argv[i], "--no-plots")) o->plots = 0;
        else if (!strcmp(argv[i], "-v")) o->verbose = 1;
        else if (!strcmp(argv[i], "-vv")) o->verbose = 2;
        else if ((!strcmp(argv[i], "--check") && i + 1 < argc) || argv[i][0] != '-') {
            int chk = !strcmp(argv[i], "--check");
            if (o->n >= MDL_CAL_MAX_REC) {
                fprintf(stderr, "elevsim calibrate: at most %d recordings\n", MDL_CAL_MAX_REC);
                return 2;
            }
            o->paths[o->n] = chk ? argv[++i] : argv[i];
            o->fit[o->n++] = !chk;
        } else return usage(stderr);
    }
    return o->n ? 0 : usage(stderr);
}

/* Every recording read before anything is analysed (one bad file stops the run), then the
 * calibration run. 0, or 1 (the message in ctx). */
static int calibrate(mdl_ctx *ctx, const opts *o, mdl_recording **rec, mdl_cal **cal)
{
    for (int i = 0; i < o->n; i++)
        if (mdl_recording_open(ctx, o->paths[i], &rec[i])) return 1;
    mdl_cal_options co;
    mdl_cal_options_default(&co);
    co.verbose = o->verbose;
    if (mdl_cal_create(ctx, &co, cal)) return 1;
    for (int i = 0; i < o->n; i++)
        if (mdl_cal_add_recording(*cal, rec[i], o->fit[i])) return 1;
    return mdl_cal_run(*cal) ? 1 : 0;
}

/* The PNGs of one channel of recording r: series and residual correlations; their names
 * into png (strdup'ed, at most 2). Returns how many. */
static int channel_plots(const mdl_cal *cal, const char *dir, int r, const char *ch, char **png)
{
    size_t m;
    const double *t, *y, *b, *a;
    int npng = 0;
    if (mdl_cal_get_series(cal, r, ch, &m, &t, &y, &b, &a)) return 0;
    char name[256], title[300], p[4096];
    snprintf(name, sizeof name, "rec%d_%s.png", r, ch);
    snprintf(title, sizeof title, "rec %d %s: measured (black), declared (red), fixed (blue)", r, ch);
    snprintf(p, sizeof p, "%s/%s", dir, name);
    if (!plot_series(p, title, m, t, y, b, a)) png[npng++] = strdup(name);
    enum { NL = 40 };
    double acf_b[NL], acf_a[NL], ccf[2 * NL - 1];
    if (!mdl_cal_get_correlations(cal, r, ch, 0, NL, 0, acf_b, ccf) &&
        !mdl_cal_get_correlations(cal, r, ch, 1, NL, 0, acf_a, NULL)) {
        snprintf(name, sizeof name, "rec%d_%s_acf.png", r, ch);
        snprintf(title, sizeof title, "rec %d %s: residual ACF, declared (red) and fixed (blue)", r, ch);
        snprintf(p, sizeof p, "%s/%s", dir, name);
        if (!plot_corr(p, title, NL, acf_b, acf_a, ccf)) png[npng++] = strdup(name);
    }
    return npng;
}

/* The reports (JSON, Markdown naming the npng PNGs, the fitted machine file). 0 or 1. */
static int write_reports(mdl_cal *cal, const char *dir, int npng, char **png)
{
    char p[4096];
    snprintf(p, sizeof p, "%s/report.json", dir);
    if (mdl_cal_write_json(cal, p)) return 1;
    snprintf(p, sizeof p, "%s/report.md", dir);
    if (mdl_cal_write_markdown(cal, p, npng, (const char *const *)png)) return 1;
    snprintf(p, sizeof p, "%s/machine.yaml", dir);
    return mdl_cal_write_machine(cal, p) ? 1 : 0;
}

static void print_result(const mdl_cal_result *R, const char *dir)
{
    printf("%s\n", R->message);
    for (int j = 0; j < R->n_par; j++)
        printf("  %-36s %12.6g  95%% CI [%.6g, %.6g]\n", R->par[j].name, R->par[j].value, R->par[j].ci_lo,
               R->par[j].ci_hi);
    printf("  %-4s %-18s %10s %22s %18s %s\n", "rec", "channel", "noise", "RMSE before -> after",
           "fit % before->after", "(floor)");
    for (int k = 0; k < R->n_chan; k++) {
        const mdl_cal_channel *c = &R->chan[k];
        printf("  %-4d %-18s %10.3g %10.4g -> %-10.4g %8.2f -> %-8.2f (%.2f)%s\n", R->chan_rec[k], c->channel,
               c->noise, c->rmse, c->rmse_after, c->fit_pct, c->fit_pct_after, c->fit_pct_floor,
               c->used_for_fit ? "" : " cross-check");
    }
    printf("dBIC %.1f; residual white after: %s; reports in %s/\n", R->dbic, R->white_after ? "yes" : "no", dir);
}

/* Plots, reports and the printed result of a finished calibration: 0, or 1 after a message. */
static int report(mdl_ctx *ctx, mdl_cal *cal, const opts *o)
{
    const mdl_cal_result *R = mdl_cal_get_result(cal);
    char *png[64];
    int npng = 0;
    for (int k = 0; o->plots && k < R->n_chan && npng < 62; k++)
        npng += channel_plots(cal, o->dir, R->chan_rec[k], R->chan[k].channel, png + npng);
    const int rc = write_reports(cal, o->dir, npng, png);
    for (int k = 0; k < npng; k++) free(png[k]);
    if (rc) return fprintf(stderr, "elevsim calibrate: %s\n", mdl_ctx_errmsg(ctx)), 1;
    print_result(R, o->dir);
    return 0;
}

int cmd_calibrate(int argc, char **argv)
{
    opts o = {.dir = "calibrate-out", .plots = 1};
    int rc = parse_opts(argc, argv, &o);
    if (rc) return rc < 0 ? 0 : rc;
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 1;
    mdl_recording *rec[MDL_CAL_MAX_REC] = {0};
    mdl_cal *cal = NULL;
    rc = calibrate(ctx, &o, rec, &cal);
    if (!rc && mkdir(o.dir, 0777) && errno != EEXIST) {
        fprintf(stderr, "elevsim calibrate: cannot create %s: %s\n", o.dir, strerror(errno));
        rc = 1;
    } else if (rc) fprintf(stderr, "elevsim calibrate: %s\n", mdl_ctx_errmsg(ctx));
    else rc = report(ctx, cal, &o);
    mdl_cal_free(&cal);
    for (int i = 0; i < o.n; i++) mdl_recording_close(&rec[i]);
    mdl_ctx_free(&ctx);
    return rc;
}
