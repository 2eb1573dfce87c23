/* design_digging.c: the digging map of a design from coupled boot runs (cpl_design_fit_digging):
 * the filling observer's passes (elevsim fill's <prefix>_fill_summary.json: per pass the work A
 * over the zone's path s and its mean resistance F = A / s) that closed in each run's measuring
 * window, F against v^2 by least squares (GSL's gsl_fit_linear), so F(v) = F0 + c v^2 with the
 * standard errors of both, the scatter of the passes at each speed and the mean path. When the
 * runs' boot beds (boot_bed_mean_kg, the fill level) differ by more than 5 % and three or more
 * runs leave the fit determined, the bed enters as a third term, F = F0 + c v^2 + k (m - m_ref)
 * about the runs' mean bed m_ref (GSL's gsl_multifit_linear). The summaries are JSON, which the
 * YAML reader reads (JSON is YAML's flow style). */
#include <cpl/design.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit.h>
#include <mdl/cfg.h>
#include <mdl/ctx.h>

enum { MAX_PASSES = 100000 };

typedef struct {
    double *v2, *F, *bed, s_sum;
    size_t n;
} passes;

/* The passes of one summary that closed in its window; its speed, count, mean and sd of F. */
static int read_summary(mdl_ctx *m, const char *path, passes *P, double *v, double *bed,
                        size_t *n, double *Fm, double *Fsd)
{
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(m, path, &cfg);
    if (rc) return rc;
    mdl_node *root = mdl_cfg_root(cfg), *list = mdl_node_child(root, "pass");
    double win[2] = {0, 0};
    rc = mdl_node_get_double(m, root, "belt_speed_m_s", MDL_REQUIRED, 1e-6, 1e3, v);
    if (!rc) rc = mdl_node_get_vec(m, root, "measure_window_s", 2, 1, win);
    *bed = NAN; /* optional: summaries before the boot bed was recorded have none */
    if (!rc && mdl_node_child(root, "boot_bed_mean_kg"))
        rc = mdl_node_get_double(m, root, "boot_bed_mean_kg", MDL_REQUIRED, 0, 1e9, bed);
    double s = 0, s2 = 0;
    *n = 0;
    for (size_t i = 0; !rc && list && i < mdl_node_len(list) && P->n < MAX_PASSES; i++) {
        mdl_node *q = mdl_node_at(list, i, NULL);
        double t_out, F, path;
        rc = mdl_node_get_double(m, q, "t_out_s", MDL_REQUIRED, -1e9, 1e9, &t_out);
        if (!rc) rc = mdl_node_get_double(m, q, "force_mean_N", MDL_REQUIRED, -1e9, 1e9, &F);
        if (!rc) rc = mdl_node_get_double(m, q, "path_m", MDL_REQUIRED, 0, 1e6, &path);
        if (rc || t_out < win[0]) continue;
        P->v2[P->n] = *v * *v, P->bed[P->n] = *bed, P->F[P->n++] = F, P->s_sum += path;
        s += F, s2 += F * F, (*n)++;
    }
    mdl_cfg_close(&cfg);
    *Fm = *n ? s / *n : NAN;
    *Fsd = *n > 1 ? sqrt(fmax(s2 / *n - *Fm * *Fm, 0) * *n / (*n - 1)) : NAN;
    return rc;
}

/* The bed term's fit, F = F0 + c v^2 + k (m - m_ref) (gsl_multifit_linear): 1 when the passes
 * determine it (three runs at distinct speeds and beds or more, beds 5 % apart), with the
 * coefficients and their standard errors in b[3], se[3]; 0 to fall back on F0 + c v^2. */
static int fit_bed(const passes *P, int runs, double bmin, double bmax, double bref, double b[3],
                   double se[3])
{
    if (runs < 3 || !(bmax - bmin > 0.05 * bref) || P->n < 4) return 0;
    gsl_matrix *X = gsl_matrix_alloc(P->n, 3), *cov = gsl_matrix_alloc(3, 3);
    gsl_vector *y = gsl_vector_alloc(P->n), *c = gsl_vector_alloc(3);
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(P->n, 3);
    int ok = X && cov && y && c && w;
    for (size_t i = 0; ok && i < P->n; i++) {
        gsl_matrix_set(X, i, 0, 1.0), gsl_matrix_set(X, i, 1, P->v2[i]);
        gsl_matrix_set(X, i, 2, P->bed[i] - bref), gsl_vector_set(y, i, P->F[i]);
    }
    size_t rank = 0;
    double chisq;
    /* tolerance 1e-10 on the singular values: runs on one line in (v^2, m) are rank 2 */
    ok = ok && !gsl_multifit_linear_tsvd(X, y, 1e-10, c, cov, &chisq, &rank, w) && rank == 3;
    for (int k = 0; ok && k < 3; k++) b[k] = gsl_vector_get(c, k), se[k] = sqrt(gsl_matrix_get(cov, k, k));
    gsl_multifit_linear_free(w), gsl_vector_free(c), gsl_vector_free(y);
    gsl_matrix_free(cov), gsl_matrix_free(X);
    return ok;
}

int cpl_design_fit_digging(const char *const *summaries, int n, FILE *out, char *err, size_t len)
{
    mdl_ctx *m = NULL;
    passes P = {malloc(MAX_PASSES * sizeof(double)), malloc(MAX_PASSES * sizeof(double)),
                malloc(MAX_PASSES * sizeof(double)), 0, 0};
    double vmin = INFINITY, vmax = 0, bmin = INFINITY, bmax = 0, bsum = 0;
    int rc = mdl_ctx_create(&m) || !P.v2 || !P.F || !P.bed ? CPL_E_NOMEM : CPL_OK, speeds = 0;
    int runs = 0, beds = 1;
    fprintf(out, "# digging map from %d coupled run%s (elevsim design --fit-digging)\n"
                 "#   belt speed [m/s]  boot bed [kg]  passes  F mean [N]  F sd [N]\n", n,
            n > 1 ? "s" : "");
    for (int i = 0; !rc && i < n; i++) {
        double v, bed, Fm, Fsd;
        size_t k;
        if (read_summary(m, summaries[i], &P, &v, &bed, &k, &Fm, &Fsd)) {
            rc = CPL_E_INPUT;
            snprintf(err, len, "%s", mdl_ctx_errmsg(m));
            break;
        }
        fprintf(out, "#   %16.4f  %13.4g  %6zu  %10.4g  %8.3g   %s\n", v, bed, k, Fm, Fsd,
                summaries[i]);
        if (!k) continue;
        vmin = fmin(vmin, v), vmax = fmax(vmax, v), speeds++, runs++;
        if (isnan(bed)) beds = 0;
        else bmin = fmin(bmin, bed), bmax = fmax(bmax, bed), bsum += bed;
    }
    double F0 = NAN, c = 0, c00 = NAN, c01, c11 = 0, sumsq, b[3], se[3];
    const double bref = runs ? bsum / runs : NAN;
    const int with_bed = !rc && beds && fit_bed(&P, runs, bmin, bmax, bref, b, se);
    if (!rc && speeds == 0)
        rc = CPL_E_INPUT, snprintf(err, len, "no pass closed in the runs' measuring windows");
    else if (with_bed)
        F0 = b[0], c = b[1], c00 = se[0] * se[0], c11 = se[1] * se[1];
    else if (!rc && vmin == vmax) { /* one speed: a constant map, its error from the passes */
        double s = 0, s2 = 0;
        for (size_t i = 0; i < P.n; i++) s += P.F[i], s2 += P.F[i] * P.F[i];
        F0 = s / P.n;
        c00 = P.n > 1 ? fmax(s2 / P.n - F0 * F0, 0) / (P.n - 1) : NAN;
    } else if (!rc)
        gsl_fit_linear(P.v2, 1, P.F, 1, P.n, &F0, &c, &c00, &c01, &c11, &sumsq);
    if (!rc)
        fprintf(out, "design:\n  digging:                      # %zu passes at %d run%s; "
                     "standard errors F0 %.3g N, c %.3g N s2/m2%s\n    F0_N: %.6g\n"
                     "    c_N_s2_m2: %.6g\n    path_m: %.6g\n    speed_range_m_s: [%.4g, %.4g]\n",
                P.n, speeds, speeds > 1 ? "s" : "", sqrt(c00), sqrt(c11),
                with_bed ? ", k below" : "", F0, c, P.s_sum / P.n, vmin, vmax);
    if (!rc && with_bed)
        fprintf(out, "    bed_N_kg: %.6g              # standard error %.3g N/kg\n"
                     "    bed_ref_kg: %.6g\n    bed_range_kg: [%.4g, %.4g]\n", b[2], se[2], bref,
                bmin, bmax);
    if (!rc)
        fprintf(out, "    source: \"elevsim fill: %d run%s\"\n", n, n > 1 ? "s" : "");
    if (!rc && !with_bed && beds && runs > 1 && bmax - bmin > 0.05 * bref)
        fprintf(out, "# the beds differ (%.4g .. %.4g kg) but the runs do not determine a bed term "
                     "(three runs at distinct speeds and beds needed): F0 + c v^2 only\n", bmin,
                bmax);
    free(P.v2), free(P.F), free(P.bed);
    mdl_ctx_free(&m);
    return rc;
}
