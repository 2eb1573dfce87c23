/* What form the residual of the final model has, so that an "unresolved" report says what is
 * missing even when the effect library lacks it. The noise-weighted residual of each fitted
 * channel, pooled over the fit recordings, is regressed on the regressors of each form (least
 * squares, a constant per recording always in):
 *   - once / twice per head-drum revolution, once per motor revolution, once per belt loop
 *     (an eccentric drum, a belt splice, a bent shaft): sin and cos of the order's angle, and
 *     the same times the speed (a torque ripple shows in the power times the speed), one set
 *     per recording (each starts at its own phase). The angle is integrated from the
 *     recording's own drum-speed channel where it has one (the replay's speed otherwise), so a
 *     small speed error does not smear the phase over a long record;
 *   - a dependence on speed the model lacks: speed, speed^2, speed^3;
 *   - on the take-up (tension sum), on the acceleration.
 * A form's amplitude is sqrt(explained sum of squares / N) in noise units; it counts when its
 * F test is significant at p < 1e-6 with the residual's effective sample size
 * N (1 - rho1) / (1 + rho1) (rho1 the lag-1 autocorrelation left after the form: a slow
 * structural drift is not a periodic signal). This is order analysis of rotating machinery
 * (Randall, Vibration-based Condition Monitoring, 2nd ed., 2021, ch. 3) by regression. */
#include "cal_priv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { F_DRUM1, F_DRUM2, F_MOTOR, F_LOOP, F_SPEED, F_TENSION, F_ACCEL, NFORM };

static const char *const form_name[NFORM] = {
    "is periodic once per head-drum revolution (drum eccentricity, a splice on the drum)",
    "is periodic twice per head-drum revolution",
    "is periodic once per motor revolution",
    "is periodic once per belt loop (a belt splice)",
    "varies with speed in a way no library effect does",
    "changes with the take-up force (tension)",
    "appears during speed changes (with acceleration)"};

/* Number of regressor columns of form f for nrec recordings (the constants not counted). */
static int form_cols(int f, int nrec)
{
    if (f <= F_LOOP) return 4 * nrec;
    if (f == F_SPEED) return 3;
    return 1;
}

typedef struct {
    size_t n;
    int nrec;
    double *e;              /* weighted residual */
    int *rec;               /* recording of each sample */
    double *w, *th, *S, *acc; /* speed (normalised), drum angle, tension sum (normalised), acceleration */
} pooled;

static void pooled_free(pooled *p)
{
    free(p->e), free(p->rec), free(p->w), free(p->th), free(p->S), free(p->acc);
}

/* Gather channel c of the fit recordings. 0 or -1 (no memory, no samples). */
static int gather(const mdl_cal *cal, int c, pooled *p)
{
    memset(p, 0, sizeof *p);
    size_t n = 0;
    for (int i = 0; i < cal->nrec; i++)
        if (cal->r[i].fit && cal->r[i].y[c]) n += cal->r[i].n;
    if (n < 50) return -1;
    p->e = malloc(n * sizeof(double)), p->rec = malloc(n * sizeof(int));
    p->w = malloc(n * sizeof(double)), p->th = malloc(n * sizeof(double));
    p->S = malloc(n * sizeof(double)), p->acc = malloc(n * sizeof(double));
    if (!p->e || !p->rec || !p->w || !p->th || !p->S || !p->acc) return pooled_free(p), -1;
    double wmax = 0, Smax = 0;
    size_t k = 0;
    for (int i = 0; i < cal->nrec; i++) {
        const cal_rec *r = &cal->r[i];
        if (!r->fit || !r->y[c]) continue;
        const double *rpm = r->y[CH_SPEED];
        double th = 0;
        for (size_t j = 0; j < r->n; j++) {
            double e = (r->y[c][j] - r->after[c][j]) / r->noise[c];
            double wh = r->st[ST_SPEED][j] / r->p.gear_ratio;
            if (j) {
                double dt = r->t[j] - r->t[j - 1];
                double w0 = rpm && isfinite(rpm[j - 1]) ? rpm[j - 1] * M_PI / 30 : r->st[ST_SPEED][j - 1] / r->p.gear_ratio;
                double w1 = rpm && isfinite(rpm[j]) ? rpm[j] * M_PI / 30 : wh;
                th += 0.5 * (w0 + w1) * dt;
            }
            if (!isfinite(e)) continue;
            p->e[k] = e;
            p->rec[k] = i;
            p->w[k] = wh;
            p->th[k] = th;
            p->S[k] = r->st[ST_TENSION][j];
            size_t a = j ? j - 1 : j, b = j + 1 < r->n ? j + 1 : j;
            p->acc[k] = b > a ? (r->st[ST_SPEED][b] - r->st[ST_SPEED][a]) / (r->t[b] - r->t[a]) : 0;
            wmax = fmax(wmax, fabs(wh));
            Smax = fmax(Smax, fabs(p->S[k]));
            k++;
        }
    }
    p->n = k;
    p->nrec = cal->nrec;
    for (size_t j = 0; j < k; j++) {
        if (wmax > 0) p->w[j] /= wmax;
        if (Smax > 0) p->S[j] /= Smax;
    }
    return k >= 50 ? 0 : (pooled_free(p), -1);
}

/* Fill row j of X: a constant per recording, then the columns of form f (f < 0: none). */
static void row(const pooled *p, const mdl_cal *cal, int f, size_t j, gsl_matrix *X)
{
    int nrec = p->nrec, col = nrec;
    for (int i = 0; i < nrec; i++) gsl_matrix_set(X, j, (size_t)i, p->rec[j] == i);
    if (f < 0) return;
    if (f <= F_LOOP) {
        const drive_params *P = &cal->r[p->rec[j]].p;
        double ord = f == F_DRUM1 ? 1 : f == F_DRUM2 ? 2 : f == F_MOTOR ? P->gear_ratio
                   : 2 * M_PI * P->drum_radius_m / P->belt_length_m;
        double a = ord * p->th[j], s = sin(a), c = cos(a);
        for (int i = 0; i < nrec; i++) {
            int on = p->rec[j] == i;
            gsl_matrix_set(X, j, (size_t)(col + 4 * i), on ? s : 0);
            gsl_matrix_set(X, j, (size_t)(col + 4 * i + 1), on ? c : 0);
            gsl_matrix_set(X, j, (size_t)(col + 4 * i + 2), on ? p->w[j] * s : 0);
            gsl_matrix_set(X, j, (size_t)(col + 4 * i + 3), on ? p->w[j] * c : 0);
        }
    } else if (f == F_SPEED) {
        double w = p->w[j];
        gsl_matrix_set(X, j, (size_t)col, w);
        gsl_matrix_set(X, j, (size_t)col + 1, w * w);
        gsl_matrix_set(X, j, (size_t)col + 2, w * w * w);
    } else if (f == F_TENSION) gsl_matrix_set(X, j, (size_t)col, p->S[j]);
    else gsl_matrix_set(X, j, (size_t)col, p->acc[j]);
}

/* Residual sum of squares after regressing e on form f (and the constants); the residual of the
 * regression into out (may be NULL). NAN on failure. */
static double rss(const pooled *p, const mdl_cal *cal, int f, double *out)
{
    size_t n = p->n, k = (size_t)(p->nrec + (f < 0 ? 0 : form_cols(f, p->nrec)));
    gsl_matrix *X = gsl_matrix_alloc(n, k), *cov = gsl_matrix_alloc(k, k);
    gsl_vector *c = gsl_vector_alloc(k), *r = gsl_vector_alloc(n);
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, k);
    double chisq = NAN;
    size_t rank;
    if (X && cov && c && r && w) {
        for (size_t j = 0; j < n; j++) row(p, cal, f, j, X);
        gsl_vector_view y = gsl_vector_view_array(p->e, n);
        if (!gsl_multifit_linear_tsvd(X, &y.vector, 1e-10, c, cov, &chisq, &rank, w) && out) {
            gsl_multifit_linear_residuals(X, &y.vector, c, r);
            memcpy(out, r->data, n * sizeof(double));
        }
    }
    if (X) gsl_matrix_free(X);
    if (cov) gsl_matrix_free(cov);
    if (c) gsl_vector_free(c);
    if (r) gsl_vector_free(r);
    if (w) gsl_multifit_linear_free(w);
    return chisq;
}

static double rho1(const double *e, size_t n)
{
    double s0 = 0, s1 = 0;
    for (size_t i = 0; i < n; i++) s0 += e[i] * e[i];
    for (size_t i = 1; i < n; i++) s1 += e[i] * e[i - 1];
    return s0 > 0 ? s1 / s0 : 0;
}

/* Amplitude and direction (speed form: +1 larger in size at high speed, -1 at low) of form f. */
static double form_amplitude(const pooled *p, const mdl_cal *cal, int f, double base, double *scratch, int *dir)
{
    double r = rss(p, cal, f, scratch);
    if (!isfinite(r) || !isfinite(base) || r >= base) return 0;
    double q = rho1(scratch, p->n);
    if (q < 0) q = 0;
    double neff = (double)p->n * (1 - q) / (1 + q);
    int k = form_cols(f, p->nrec);
    if (neff < 3.0 * k + 10) return 0;
    double F = ((base - r) / k) / (r / ((double)p->n - k - p->nrec));
    double pv = gsl_cdf_fdist_Q(F * neff / (double)p->n, k, neff - k - p->nrec);
    if (!(pv < 1e-6)) return 0;
    if (dir) {
        /* the fitted speed component: mean of (e - residual) over the slowest and fastest thirds */
        double lo = 0, hi = 0;
        size_t nl = 0, nh = 0;
        for (size_t j = 0; j < p->n; j++) {
            double comp = p->e[j] - scratch[j];
            if (p->w[j] < 0.45) lo += comp, nl++;
            if (p->w[j] > 0.75) hi += comp, nh++;
        }
        /* where the missing part is larger in size, whatever its sign on this channel */
        *dir = fabs(nh ? hi / nh : 0) >= fabs(nl ? lo / nl : 0) ? 1 : -1;
    }
    return sqrt((base - r) / (double)p->n);
}

double cal_residual_forms(const mdl_cal *cal, char *buf, size_t len)
{
    buf[0] = 0;
    double best = 0;
    int best_f = -1, best_c = -1, best_dir = 0;
    for (int c = 0; c < NCH; c++) {
        pooled p;
        if (gather(cal, c, &p)) continue;
        double *scratch = malloc(p.n * sizeof *scratch);
        if (!scratch) {
            pooled_free(&p);
            continue;
        }
        double base = rss(&p, cal, -1, scratch);
        for (int f = 0; f < NFORM; f++) {
            int dir = 0;
            double a = form_amplitude(&p, cal, f, base, scratch, f == F_SPEED ? &dir : NULL);
            if (a > best) best = a, best_f = f, best_c = c, best_dir = dir;
        }
        free(scratch);
        pooled_free(&p);
    }
    if (best_f >= 0)
        snprintf(buf, len, "the residual %s%s, %.2f sigma on %s", form_name[best_f],
                 best_f == F_SPEED ? (best_dir > 0 ? ", larger at high speed" : ", larger at low speed") : "", best,
                 cal_channel_names[best_c]);
    return best;
}
