/* design_digging.c: the digging map of a design from coupled boot runs (cpl_design_fit_digging):
 * the filling observer's passes (elevsim fill's <prefix>_fill_summary.json: per pass the work A
 * over the zone's path s and its mean resistance F = A / s) that closed in each run's measuring
 * window, F against v^2 by least squares (GSL's gsl_fit_linear), so F(v) = F0 + c v^2 with the
 * standard errors of both, the scatter of the passes at each speed and the mean path. The
 * summaries are JSON, which the YAML reader reads (JSON is YAML's flow style). */
#include <cpl/design.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>
#include <mdl/cfg.h>
#include <mdl/ctx.h>

enum { MAX_PASSES = 100000 };

typedef struct {
    double *v2, *F, s_sum;
    size_t n;
} passes;

/* The passes of one summary that closed in its window; its speed, count, mean and sd of F. */
static int read_summary(mdl_ctx *m, const char *path, passes *P, double *v, size_t *n,
                        double *Fm, double *Fsd)
{
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(m, path, &cfg);
    if (rc) return rc;
    mdl_node *root = mdl_cfg_root(cfg), *list = mdl_node_child(root, "pass");
    double win[2] = {0, 0};
    rc = mdl_node_get_double(m, root, "belt_speed_m_s", MDL_REQUIRED, 1e-6, 1e3, v);
    if (!rc) rc = mdl_node_get_vec(m, root, "measure_window_s", 2, 1, win);
    double s = 0, s2 = 0;
    *n = 0;
    for (size_t i = 0; !rc && list && i < mdl_node_len(list) && P->n < MAX_PASSES; i++) {
        mdl_node *q = mdl_node_at(list, i, NULL);
        double t_out, F, path;
        rc = mdl_node_get_double(m, q, "t_out_s", MDL_REQUIRED, -1e9, 1e9, &t_out);
        if (!rc) rc = mdl_node_get_double(m, q, "force_mean_N", MDL_REQUIRED, -1e9, 1e9, &F);
        if (!rc) rc = mdl_node_get_double(m, q, "path_m", MDL_REQUIRED, 0, 1e6, &path);
        if (rc || t_out < win[0]) continue;
        P->v2[P->n] = *v * *v, P->F[P->n++] = F, P->s_sum += path;
        s += F, s2 += F * F, (*n)++;
    }
    mdl_cfg_close(&cfg);
    *Fm = *n ? s / *n : NAN;
    *Fsd = *n > 1 ? sqrt(fmax(s2 / *n - *Fm * *Fm, 0) * *n / (*n - 1)) : NAN;
    return rc;
}

int cpl_design_fit_digging(const char *const *summaries, int n, FILE *out, char *err, size_t len)
{
    mdl_ctx *m = NULL;
    passes P = {malloc(MAX_PASSES * sizeof(double)), malloc(MAX_PASSES * sizeof(double)), 0, 0};
    double vmin = INFINITY, vmax = 0;
    int rc = mdl_ctx_create(&m) || !P.v2 || !P.F ? CPL_E_NOMEM : CPL_OK, speeds = 0;
    fprintf(out, "# digging map from %d coupled run%s (elevsim design --fit-digging)\n"
                 "#   belt speed [m/s]  passes  F mean [N]  F sd [N]\n", n, n > 1 ? "s" : "");
    for (int i = 0; !rc && i < n; i++) {
        double v, Fm, Fsd;
        size_t k;
        if (read_summary(m, summaries[i], &P, &v, &k, &Fm, &Fsd)) {
            rc = CPL_E_INPUT;
            snprintf(err, len, "%s", mdl_ctx_errmsg(m));
            break;
        }
        fprintf(out, "#   %16.4f  %6zu  %10.4g  %8.3g   %s\n", v, k, Fm, Fsd, summaries[i]);
        if (k) vmin = fmin(vmin, v), vmax = fmax(vmax, v), speeds++;
    }
    double F0 = NAN, c = 0, c00 = NAN, c01, c11 = 0, sumsq;
    if (!rc && speeds == 0)
        rc = CPL_E_INPUT, snprintf(err, len, "no pass closed in the runs' measuring windows");
    else if (!rc && speeds == 1) { /* one speed: a constant map, its error from the passes */
        double s = 0, s2 = 0;
        for (size_t i = 0; i < P.n; i++) s += P.F[i], s2 += P.F[i] * P.F[i];
        F0 = s / P.n;
        c00 = P.n > 1 ? fmax(s2 / P.n - F0 * F0, 0) / (P.n - 1) : NAN;
    } else if (!rc)
        gsl_fit_linear(P.v2, 1, P.F, 1, P.n, &F0, &c, &c00, &c01, &c11, &sumsq);
    if (!rc)
        fprintf(out, "design:\n  digging:                      # %zu passes at %d speed%s; "
                     "standard errors F0 %.3g N, c %.3g N s2/m2\n    F0_N: %.6g\n"
                     "    c_N_s2_m2: %.6g\n    path_m: %.6g\n    speed_range_m_s: [%.4g, %.4g]\n"
                     "    source: \"elevsim fill: %d run%s\"\n",
                P.n, speeds, speeds > 1 ? "s" : "", sqrt(c00), sqrt(c11), F0, c,
                P.s_sum / P.n, vmin, vmax, n, n > 1 ? "s" : "");
    free(P.v2), free(P.F);
    mdl_ctx_free(&m);
    return rc;
}
