/* The measurement loop (issue #5): replay, residuals, candidate ranking with the declared
 * parameters' sensitivities projected out, joint NLS refit (GSL gsl_multifit_nlinear), BIC
 * choice, confounding detection, confidence intervals.
 *
 * Weighting: every residual is divided by its channel's noise level estimated from the data
 * (cal_noise_level), so channels in W, A and rpm are comparable and chi^2 ~ N for a right
 * model. BIC = N ln(chi^2 / N) + k ln N (Schwarz 1978, Gaussian errors with the variance
 * scale unknown), k the number of fitted parameters. */
#include <mdl/calibrate.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <mdl/machine.h>

#include "cal_impl.h"
#include "cal_priv.h"
#include "cal_stats.h"

void mdl_cal_options_default(mdl_cal_options *o)
{
    o->replay_dt_s = 2e-3;
    o->dbic_clear = 10;
    o->dbic_confounded = 10;
    o->n_refit = 3;
    o->max_effects = 3;
    o->lb_lags = 20;
    o->lb_alpha = 0.01;
    o->excess_unresolved = 1.3;
    o->verbose = 0;
}

int mdl_cal_create(mdl_ctx *ctx, const mdl_cal_options *o, mdl_cal **out)
{
    *out = calloc(1, sizeof **out);
    if (!*out) return MDL_FAIL(ctx, MDL_E_NOMEM, "calibrate: out of memory");
    (*out)->ctx = ctx;
    if (o) (*out)->o = *o;
    else mdl_cal_options_default(&(*out)->o);
    return MDL_OK;
}

static void rec_data_free(cal_rec *r)
{
    for (int c = 0; c < NCH; c++) {
        free(r->before[c]);
        free(r->after[c]);
        free(r->work[c]);
    }
    for (int k = 0; k < NST; k++) free(r->st[k]);
    free(r->takeup_scaled);
}

void mdl_cal_free(mdl_cal **cal)
{
    if (!cal || !*cal) return;
    for (int i = 0; i < (*cal)->nrec; i++) rec_data_free(&(*cal)->r[i]);
    free(*cal);
    *cal = NULL;
}

int mdl_cal_apply_header(mdl_ctx *ctx, const mdl_recording *rec, drive_params *p)
{
    const mdl_recording_header *h = mdl_recording_get_header(rec);
    for (int i = 0; i < h->n_overrides; i++) {
        char where[1100];
        snprintf(where, sizeof where, "%s:%d", mdl_recording_get_path(rec), h->override_line[i]);
        int rc = mdl_machine_override(ctx, p, h->override_key[i], h->override_value[i], where);
        if (rc) return rc;
    }
    return MDL_OK;
}

int mdl_cal_add_recording(mdl_cal *cal, const mdl_recording *rec, int use_for_fit)
{
    if (cal->nrec >= MDL_CAL_MAX_REC)
        return MDL_FAIL(cal->ctx, MDL_E_INPUT, "calibrate: more than %d recordings", MDL_CAL_MAX_REC);
    const mdl_recording_header *h = mdl_recording_get_header(rec);
    char path[4096];
    int rc = mdl_machine_path(cal->ctx, h->machine, path, sizeof path);
    if (rc) return rc;
    if (cal->nrec > 0 && strcmp(path, cal->machine_path))
        return MDL_FAIL(cal->ctx, MDL_E_INPUT, "%s: machine '%s' differs from the first recording's (%s): "
                        "recordings analysed together must share a machine",
                        mdl_recording_get_path(rec), h->machine, cal->machine_path);
    cal_rec *r = &cal->r[cal->nrec];
    memset(r, 0, sizeof *r);
    drive_params p;
    rc = mdl_machine_load(cal->ctx, path, &p);
    if (!rc) rc = mdl_machine_load_effects(cal->ctx, path, &r->eff);
    if (!rc) rc = mdl_cal_apply_header(cal->ctx, rec, &p);
    if (rc) return rc;
    snprintf(cal->machine_path, sizeof cal->machine_path, "%s", path);
    r->rec = rec;
    r->p = p;
    r->fit = use_for_fit != 0;
    r->n = mdl_recording_get_n_rows(rec);
    r->t = mdl_recording_get_column(rec, "time_s");
    r->in.n = r->n;
    r->in.t_s = r->t;
    r->in.f_Hz = mdl_recording_get_column(rec, "vfd_frequency_Hz");
    r->in.feed_kg_s = mdl_recording_get_column(rec, "feed_rate_kg_s");
    r->in.takeup_N = mdl_recording_get_column(rec, "takeup_force_N");
    if (!r->in.f_Hz)
        return MDL_FAIL(cal->ctx, MDL_E_INPUT, "%s: no vfd_frequency_Hz column: a drive-only replay "
                        "needs the converter frequency", mdl_recording_get_path(rec));
    /* A coupled recording (particles in the machine: filling is not "none") carries a load the
     * rigid replay cannot predict (scooping, filling drag, the lift of a filling elevator): its
     * recorded head-shaft torque is replayed as a known input and is no longer a fitted output
     * (qs_model.c, "Coupled recordings"). */
    const double *tsh = mdl_recording_get_column(rec, "shaft_torque_Nm");
    if (h->filling[0] && strcmp(h->filling, "none")) {
        if (!tsh)
            return MDL_FAIL(cal->ctx, MDL_E_INPUT, "%s: filling '%s' (a coupled recording) needs a "
                            "shaft_torque_Nm column: the head-shaft torque is the replay's known load",
                            mdl_recording_get_path(rec), h->filling);
        r->in.shaft_torque_N_m = tsh;
        r->torque_input = 1;
    }
    int any = 0;
    for (int c = 0; c < NCH; c++) {
        r->y[c] = mdl_recording_get_column(rec, cal_channel_names[c]);
        if (c == CH_TORQUE && r->torque_input) r->y[c] = NULL;
        if (r->y[c]) {
            any = 1;
            r->noise[c] = cal_noise_level(r->y[c], r->in.f_Hz, r->t, r->n);
            if (!(r->noise[c] > 0)) r->noise[c] = 1e-12 + 1e-6 * fabs(r->y[c][0]);
        }
    }
    if (!any)
        return MDL_FAIL(cal->ctx, MDL_E_INPUT, "%s: no output channel the drive-only replay predicts "
                        "(motor_power_W, motor_current_A, drum_speed_rpm, belt_speed_m_s, "
                        "shaft_torque_Nm, takeup_position_m)", mdl_recording_get_path(rec));
    for (int c = 0; c < NCH; c++) {
        r->before[c] = malloc(r->n * sizeof(double));
        r->after[c] = malloc(r->n * sizeof(double));
        r->work[c] = malloc(r->n * sizeof(double));
        if (!r->before[c] || !r->after[c] || !r->work[c])
            return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
    }
    for (int k = 0; k < NST; k++)
        if (!(r->st[k] = malloc(r->n * sizeof(double))))
            return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
    cal->nrec++;
    return MDL_OK;
}

/* ---------------------------------------------------------------- parameter space */

/* Which keys of an effect are fitted, and the value that switches its contribution off.
 * Geometric and reference keys (a bore, a radius, a frontal area, air density, a reference
 * torque) only scale a fitted coefficient (they enter as a product with it), so fitting them
 * as well would make the fit singular: they stay at their defaults. */
static int key_fitted(const char *key)
{
    static const char *const held[] = {"bore_diameter_m", "drum_radius_m", "air_density_kg_m3",
                                       "frontal_area_m2", "reference_torque_N_m", NULL};
    for (int i = 0; held[i]; i++)
        if (!strcmp(key, held[i])) return 0;
    return 1;
}

static double key_null(const drive_effect_param *pp)
{
    if (strstr(pp->key, "gain")) return 1;   /* sensor gain 1: no effect */
    if (pp->min >= 1) return pp->min;        /* belt creep factor 1: declared slip law */
    return 0;                                /* a loss coefficient or offset of 0 */
}

static double key_scale(const drive_effect_param *pp)
{
    double n = key_null(pp);
    double s = fabs(pp->def - n);
    if (!(s > 0)) s = 0.01 * (pp->max - pp->min);
    return s;
}

/* Declared parameters refitted with every model, so that no effect wins by standing in for a
 * mis-set declared value: the gear efficiency (assumed 0.75), the rotor resistance (slip) and
 * the iron-loss resistance (no-load power) of the assumed circuit. Each carries a prior: the
 * sheet's value with a standard uncertainty `scale` (0.05 in efficiency, 10 % in R_r and R_fe),
 * entered as one extra residual (x - x_sheet) / scale. Without it an empty-rig recording, where
 * only the ratio of a no-load loss to the efficiency is seen, lets the efficiency run to 1. */
static const struct {
    const char *flat;
    size_t off;
    double scale;
} declared[] = {
    {"gear_efficiency", offsetof(drive_params, gear_efficiency), 0.05},
    {"motor_Rr_ohm", offsetof(drive_params, motor_Rr_ohm), 5},
    {"motor_Rfe_ohm", offsetof(drive_params, motor_Rfe_ohm), 400},
};
#define NDECL ((int)(sizeof declared / sizeof declared[0]))

/* Does the effect touch a channel present in some recording (sensor keys per channel)? */
static int sensor_key_observed(const mdl_cal *cal, const char *key)
{
    int ch = strstr(key, "power") ? CH_POWER : strstr(key, "current") ? CH_CURRENT
           : strstr(key, "speed") ? CH_SPEED : -1;
    if (ch < 0) return 1;
    for (int i = 0; i < cal->nrec; i++)
        if (cal->r[i].y[ch]) return 1;
    return 0;
}

static void space_add(cal_space *s, int eff, int key, double null, double scale, const char *name)
{
    cal_pspec *q = &s->sp[s->np++];
    q->eff = eff;
    q->key = key;
    q->null = null;
    q->scale = scale;
    snprintf(q->name, sizeof q->name, "%s", name);
}

/* Parameter space: declared parameters, then the fitted keys of each effect in effs. */
static void space_build(const mdl_cal *cal, cal_space *s, const int *effs, int neff)
{
    s->np = 0;
    for (int d = 0; d < NDECL; d++) {
        double v = *(const double *)((const char *)&cal->r[0].p + declared[d].off);
        space_add(s, -1, d, v, declared[d].scale, declared[d].flat);
    }
    const drive_effect_type *const *ty = drive_effect_types();
    for (int j = 0; j < neff; j++) {
        const drive_effect_type *t = ty[effs[j]];
        for (int k = 0; k < t->n_params; k++) {
            if (!key_fitted(t->params[k].key)) continue;
            if (!strcmp(t->name, "sensor") && !sensor_key_observed(cal, t->params[k].key)) continue;
            if (s->np >= MDL_CAL_MAX_PAR) break;
            char nm[80];
            snprintf(nm, sizeof nm, "%s.%s", t->name, t->params[k].key);
            space_add(s, effs[j], k, key_null(&t->params[k]), key_scale(&t->params[k]), nm);
        }
    }
}

/* The replay model of recording i at parameter values x (unscaled). */
static void model_at(const mdl_cal *cal, int i, const cal_space *s, const double *x, cal_qs_model *m)
{
    cal_qs_model_init(m, &cal->r[i].p, cal->o.replay_dt_s);
    cal_qs_model_set_effects(m, &cal->r[i].eff);
    for (int j = 0; j < s->np; j++) {
        const cal_pspec *q = &s->sp[j];
        if (q->eff < 0) *(double *)((char *)&m->p + declared[q->key].off) = x[j];
        else {
            m->eff_on[q->eff] = 1;
            m->eff_par[q->eff][q->key] = x[j];
        }
    }
}

int cal_replay_rec(const mdl_cal *cal, int i, const cal_space *s, const double *x, double *const *y,
                   const cal_qs_inputs *in)
{
    cal_qs_model m;
    model_at(cal, i, s, x, &m);
    cal_qs_outputs o;
    for (int c = 0; c < NCH; c++) o.y[c] = y[c];
    for (int k = 0; k < NST; k++) o.st[k] = NULL;
    return cal_qs_replay(&m, in ? in : &cal->r[i].in, NULL, 0, &o);
}

/* Replay recording i at x into outputs y (rows NULL allowed) and states st (may be NULL). */
static int replay(const mdl_cal *cal, int i, const cal_space *s, const double *x, double *const *y,
                  double *const *st)
{
    cal_qs_model m;
    model_at(cal, i, s, x, &m);
    cal_qs_outputs o;
    for (int c = 0; c < NCH; c++) o.y[c] = y[c];
    for (int k = 0; k < NST; k++) o.st[k] = st ? st[k] : NULL;
    return cal_qs_replay(&m, &cal->r[i].in, NULL, 0, &o);
}

/* Weighted residual vector over the fit recordings: (y - yhat) / noise, missing samples 0. */
static size_t n_resid(const mdl_cal *cal, int fit_only)
{
    size_t n = NDECL; /* the priors of the declared parameters */
    for (int i = 0; i < cal->nrec; i++) {
        if (fit_only && !cal->r[i].fit) continue;
        for (int c = 0; c < NCH; c++)
            if (cal->r[i].y[c]) n += cal->r[i].n;
    }
    return n;
}

static int resid(mdl_cal *cal, const cal_space *s, const double *x, double *f)
{
    size_t k = 0;
    for (int j = 0; j < NDECL; j++) f[k++] = (x[j] - s->sp[j].null) / s->sp[j].scale;
    for (int i = 0; i < cal->nrec; i++) {
        cal_rec *r = &cal->r[i];
        if (!r->fit) continue;
        if (replay(cal, i, s, x, r->work, NULL)) return -1;
        for (int c = 0; c < NCH; c++) {
            if (!r->y[c]) continue;
            for (size_t j = 0; j < r->n; j++) {
                double e = (r->y[c][j] - r->work[c][j]) / r->noise[c];
                f[k++] = isnan(e) ? 0 : e;
            }
        }
    }
    cal->n_replays++;
    return 0;
}

static size_t n_valid(const mdl_cal *cal)
{
    size_t n = 0;
    for (int i = 0; i < cal->nrec; i++) {
        if (!cal->r[i].fit) continue;
        for (int c = 0; c < NCH; c++)
            if (cal->r[i].y[c])
                for (size_t j = 0; j < cal->r[i].n; j++) n += !isnan(cal->r[i].y[c][j]);
    }
    return n;
}

/* ---------------------------------------------------------------- NLS */

typedef struct {
    mdl_cal *cal;
    const cal_space *s;
    double *x;
} nls_data;

static int nls_f(const gsl_vector *z, void *data, gsl_vector *f)
{
    nls_data *d = data;
    for (int j = 0; j < d->s->np; j++) d->x[j] = d->s->sp[j].null + d->s->sp[j].scale * gsl_vector_get(z, j);
    for (int j = 0; j < d->s->np; j++)
        if (d->s->sp[j].eff < 0 && !(d->x[j] > 0)) return GSL_EDOM; /* declared values stay > 0 */
    if (resid(d->cal, d->s, d->x, f->data)) return GSL_EDOM;
    return GSL_SUCCESS;
}

/* Forward-difference Jacobian with an absolute step in scaled units. GSL's own difference
 * Jacobian steps by h |x_j|, which collapses to round-off when a parameter starts at its null
 * value and sits a hair off zero after the first iteration. */
static int nls_df(const gsl_vector *z, void *data, gsl_matrix *J)
{
    nls_data *d = data;
    size_t n = J->size1, p = J->size2;
    gsl_vector *f0 = gsl_vector_alloc(n), *f1 = gsl_vector_alloc(n), *zz = gsl_vector_alloc(p);
    int rc = GSL_SUCCESS;
    if (!f0 || !f1 || !zz) rc = GSL_ENOMEM;
    if (!rc) rc = nls_f(z, data, f0);
    for (size_t j = 0; !rc && j < p; j++) {
        const double h = 1e-4; /* scaled units: 1e-4 of a typical size */
        gsl_vector_memcpy(zz, z);
        gsl_vector_set(zz, j, gsl_vector_get(z, j) + h);
        rc = nls_f(zz, data, f1);
        if (rc) { /* at a bound: step the other way */
            gsl_vector_set(zz, j, gsl_vector_get(z, j) - h);
            rc = nls_f(zz, data, f1);
            if (!rc) gsl_vector_scale(f1, -1), gsl_vector_add(f1, f0), gsl_vector_add(f1, f0);
        }
        for (size_t i = 0; !rc && i < n; i++) gsl_matrix_set(J, i, j, (f1->data[i] - f0->data[i]) / h);
    }
    (void)d;
    if (f0) gsl_vector_free(f0);
    if (f1) gsl_vector_free(f1);
    if (zz) gsl_vector_free(zz);
    return rc;
}

/* Fit space s starting from x0 (unscaled; NULL: declared values and nulls). Fills fit. */
int cal_fit(mdl_cal *cal, const cal_space *s, const double *x0, cal_fitres *fit)
{
    size_t n = n_resid(cal, 1), p = (size_t)s->np;
    double x[MDL_CAL_MAX_PAR];
    gsl_multifit_nlinear_fdf fdf;
    nls_data d = {cal, s, x};
    fdf.f = nls_f;
    fdf.df = nls_df;
    fdf.fvv = NULL;
    fdf.n = n;
    fdf.p = p;
    fdf.params = &d;
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    fp.scale = gsl_multifit_nlinear_scale_more;
    gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, p);
    gsl_vector *z = gsl_vector_alloc(p);
    gsl_matrix *cov = gsl_matrix_alloc(p, p);
    if (!w || !z || !cov) {
        if (w) gsl_multifit_nlinear_free(w);
        if (z) gsl_vector_free(z);
        if (cov) gsl_matrix_free(cov);
        return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory (n=%zu, p=%zu)", n, p);
    }
    for (size_t j = 0; j < p; j++) {
        double v = x0 ? x0[j] : s->sp[j].null;
        gsl_vector_set(z, j, (v - s->sp[j].null) / s->sp[j].scale);
    }
    int rc = gsl_multifit_nlinear_init(z, &fdf, w), info = 0;
    if (!rc) rc = gsl_multifit_nlinear_driver(60, 1e-8, 1e-8, 1e-10, NULL, NULL, &info, w);
    if (rc && rc != GSL_EMAXITER) {
        gsl_multifit_nlinear_free(w);
        gsl_vector_free(z);
        gsl_matrix_free(cov);
        return MDL_FAIL(cal->ctx, MDL_E_NOCONV, "calibrate: NLS fit of %d parameters failed: %s",
                        s->np, gsl_strerror(rc));
    }
    gsl_vector *zs = gsl_multifit_nlinear_position(w);
    gsl_vector *f = gsl_multifit_nlinear_residual(w);
    gsl_matrix *J = gsl_multifit_nlinear_jac(w);
    double chi2;
    gsl_blas_ddot(f, f, &chi2);
    gsl_multifit_nlinear_covar(J, 1e-12, cov);
    if (cal->o.verbose > 1)
        for (size_t j = 0; j < p; j++) {
            gsl_vector_view c = gsl_matrix_column(J, j);
            fprintf(stderr, "  fit: %s = %g: |J| %g cov %g info %d iter %zu chi2 %g\n", s->sp[j].name,
                    s->sp[j].null + s->sp[j].scale * gsl_vector_get(gsl_multifit_nlinear_position(w), j),
                    gsl_blas_dnrm2(&c.vector), gsl_matrix_get(cov, j, j), info,
                    gsl_multifit_nlinear_niter(w), chi2);
        }
    size_t N = n_valid(cal);
    fit->np = s->np;
    fit->chi2 = chi2;
    fit->N = N;
    fit->bic = (double)N * log(chi2 / (double)N) + (double)p * log((double)N);
    /* covariance scaled by the residual variance (chi2 / (N - p)): robust to a misjudged
     * noise level; 95 % intervals from the normal quantile 1.96 (N >> p) */
    double s2 = chi2 / (double)(N > p ? N - p : 1);
    for (size_t j = 0; j < p; j++) {
        double sc = s->sp[j].scale;
        fit->x[j] = s->sp[j].null + sc * gsl_vector_get(zs, j);
        fit->se[j] = sqrt(fabs(gsl_matrix_get(cov, j, j)) * s2) * sc;
    }
    for (size_t a = 0; a < p; a++)
        for (size_t b = 0; b < p; b++) {
            double caa = gsl_matrix_get(cov, a, a), cbb = gsl_matrix_get(cov, b, b);
            fit->corr[a][b] = caa > 0 && cbb > 0 ? gsl_matrix_get(cov, a, b) / sqrt(caa * cbb) : 0;
        }
    gsl_multifit_nlinear_free(w);
    gsl_vector_free(z);
    gsl_matrix_free(cov);
    return MDL_OK;
}

/* ---------------------------------------------------------------- ranking */

/* Orthonormal basis of the columns of A (n x p) by SVD, dropping singular values below
 * tol * s_max. Returns the rank; the basis is in the first columns of U (A overwritten). */
static int basis(gsl_matrix *A, double tol)
{
    size_t p = A->size2;
    gsl_matrix *V = gsl_matrix_alloc(p, p);
    gsl_vector *S = gsl_vector_alloc(p), *wk = gsl_vector_alloc(p);
    gsl_linalg_SV_decomp(A, V, S, wk);
    double smax = gsl_vector_get(S, 0);
    int r = 0;
    for (size_t j = 0; j < p; j++)
        if (gsl_vector_get(S, j) > tol * smax && smax > 0) r++;
    gsl_matrix_free(V);
    gsl_vector_free(S);
    gsl_vector_free(wk);
    return r;
}

/* Remove from v its projection on the first r columns of Q. */
static void project_out(const gsl_matrix *Q, int r, gsl_vector *v)
{
    for (int j = 0; j < r; j++) {
        gsl_vector_const_view q = gsl_matrix_const_column(Q, (size_t)j);
        double a;
        gsl_blas_ddot(&q.vector, v, &a);
        gsl_blas_daxpy(-a, &q.vector, v);
    }
}

/* Rank the effects not in the current model: for each, the fraction of the current residual
 * (with the current model's own sensitivities projected out) that the span of the effect's
 * sensitivities explains (the error-reduction ratio of Billings, Nonlinear System
 * Identification, 2013, ch. 3, for a block of regressors). */
int cal_rank(mdl_cal *cal, const cal_space *cur, const double *xcur, const int *cand, int ncand,
             double *explained)
{
    size_t n = n_resid(cal, 1);
    gsl_vector *r0 = gsl_vector_alloc(n), *col = gsl_vector_alloc(n), *rp = gsl_vector_alloc(n);
    gsl_matrix *Q = gsl_matrix_alloc(n, (size_t)cur->np);
    int rc = MDL_OK;
    if (!r0 || !col || !rp || !Q) {
        rc = MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
        goto out;
    }
    if (resid(cal, cur, xcur, r0->data)) {
        rc = MDL_FAIL(cal->ctx, MDL_E_NOCONV, "calibrate: replay failed");
        goto out;
    }
    /* the current model's own sensitivities (declared parameters and effects already in) */
    double x[MDL_CAL_MAX_PAR];
    for (int j = 0; j < cur->np; j++) {
        memcpy(x, xcur, sizeof(double) * (size_t)cur->np);
        x[j] += 1e-3 * cur->sp[j].scale;
        resid(cal, cur, x, col->data);
        for (size_t i = 0; i < n; i++) gsl_matrix_set(Q, i, (size_t)j, col->data[i] - r0->data[i]);
    }
    int rq = basis(Q, 1e-8);
    gsl_vector_memcpy(rp, r0);
    project_out(Q, rq, rp);
    double rr;
    gsl_blas_ddot(rp, rp, &rr);
    for (int e = 0; e < ncand; e++) {
        explained[e] = 0;
        cal_space s;
        space_build(cal, &s, &cand[e], 1);
        /* the candidate on top of the current model (its effects stay as fitted) */
        cal_space both = *cur;
        double xb[MDL_CAL_MAX_PAR];
        memcpy(xb, xcur, sizeof(double) * (size_t)cur->np);
        for (int j = NDECL; j < s.np && both.np < MDL_CAL_MAX_PAR; j++) {
            both.sp[both.np] = s.sp[j];
            xb[both.np++] = s.sp[j].null;
        }
        int ne = both.np - cur->np;
        if (ne <= 0) continue;
        gsl_matrix *E = gsl_matrix_alloc(n, (size_t)ne);
        if (!E) { rc = MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory"); goto out; }
        for (int j = 0; j < ne; j++) {
            int jj = cur->np + j;
            /* the effect switched on at one scale step (a typical size) from its null value:
             * a secant, not a tangent, because some effects (smoothed Coulomb terms, atanh
             * creep) are flat at zero */
            xb[jj] += both.sp[jj].scale;
            resid(cal, &both, xb, col->data);
            xb[jj] = both.sp[jj].null;
            gsl_vector_sub(col, r0);
            project_out(Q, rq, col);
            gsl_matrix_set_col(E, (size_t)j, col);
        }
        int re = basis(E, 1e-8);
        double ex = 0;
        for (int j = 0; j < re; j++) {
            gsl_vector_view c = gsl_matrix_column(E, (size_t)j);
            double a;
            gsl_blas_ddot(&c.vector, rp, &a);
            ex += a * a;
        }
        explained[e] = rr > 0 ? ex / rr : 0;
        gsl_matrix_free(E);
    }
out:
    if (Q) gsl_matrix_free(Q);
    if (r0) gsl_vector_free(r0);
    if (col) gsl_vector_free(col);
    if (rp) gsl_vector_free(rp);
    return rc;
}

/* ---------------------------------------------------------------- the loop */

static void fill_channels(mdl_cal *cal, int after_only);

int cal_space_for(const mdl_cal *cal, const int *effs, int neff, cal_space *s)
{
    space_build(cal, s, effs, neff);
    return s->np;
}

/* A fit is physical when no parameter's 95 % interval lies wholly outside its allowed range
 * (the effect type's [min, max]; an efficiency in (0, 1]). An effect that only helps with a
 * negative friction or a gain of 3 is no explanation: it is dropped, not reported. */
static int fit_in_range(const cal_space *s, const cal_fitres *f)
{
    const drive_effect_type *const *ty = drive_effect_types();
    for (int j = 0; j < s->np; j++) {
        double lo = f->x[j] - 1.96 * f->se[j], hi = f->x[j] + 1.96 * f->se[j], mn, mx;
        if (s->sp[j].eff < 0) {
            if (s->sp[j].key != 0) continue; /* resistances: only > 0, checked in the fit */
            mn = 0.01, mx = 1;
        } else {
            mn = ty[s->sp[j].eff]->params[s->sp[j].key].min;
            mx = ty[s->sp[j].eff]->params[s->sp[j].key].max;
        }
        if (!isfinite(f->x[j]) || hi < mn || lo > mx) return 0;
    }
    return 1;
}

/* Start vector for a space: the current fit's values for the effects already in, the sheet's
 * values for the declared parameters (the refitted baseline has bent them to absorb the very
 * effect being tried, a poor start), nulls for the new effect. */
static void start_from(const cal_space *s, double *x, const cal_space *prev, const double *xp)
{
    for (int j = 0; j < s->np; j++) {
        x[j] = s->sp[j].null;
        if (s->sp[j].eff < 0) continue;
        for (int k = 0; prev && k < prev->np; k++)
            if (!strcmp(prev->sp[k].name, s->sp[j].name)) x[j] = xp[k];
    }
}

int mdl_cal_run(mdl_cal *cal)
{
    mdl_cal_result *R = &cal->res;
    memset(R, 0, sizeof *R);
    int nfit = 0;
    for (int i = 0; i < cal->nrec; i++) nfit += cal->r[i].fit;
    if (!nfit) return MDL_FAIL(cal->ctx, MDL_E_INPUT, "calibrate: no recording to fit");
    /* step 1-2: the declared model as given */
    cal_space s0;
    space_build(cal, &s0, NULL, 0);
    double x0[MDL_CAL_MAX_PAR];
    for (int j = 0; j < s0.np; j++) x0[j] = s0.sp[j].null;
    for (int i = 0; i < cal->nrec; i++)
        if (replay(cal, i, &s0, x0, cal->r[i].before, cal->r[i].st))
            return MDL_FAIL(cal->ctx, MDL_E_NOCONV, "%s: replay of the declared model went non-finite",
                            mdl_recording_get_path(cal->r[i].rec));
    /* the declared model with its own parameters refitted: the baseline every effect must beat */
    cal_fitres base;
    int rc = cal_fit(cal, &s0, x0, &base);
    if (rc) return rc;
    R->bic_declared = base.bic;
    cal_space cur = s0;
    cal_fitres curfit = base;
    int effs[MDL_CAL_MAX_FOUND], neff = 0;
    const drive_effect_type *const *ty = drive_effect_types();
    int ntypes = 0;
    while (ty[ntypes]) ntypes++;
    int ambiguous = 0;
    for (int step = 0; step < cal->o.max_effects && step < MDL_CAL_MAX_FOUND; step++) {
        int cand[CAL_MAX_EFF] = {0}, nc = 0; /* = {0}: GCC -O2 sees no bound on nc */
        for (int e = 0; e < ntypes; e++) {
            int in = 0;
            for (int j = 0; j < neff; j++) in |= effs[j] == e;
            /* an effect the machine file declares is part of the declared model */
            for (int j = 0; j < cal->r[0].eff.n; j++) in |= cal->r[0].eff.type[j] == ty[e];
            if (!in) cand[nc++] = e;
        }
        double ex[CAL_MAX_EFF];
        rc = cal_rank(cal, &cur, curfit.x, cand, nc, ex);
        if (rc) return rc;
        /* order candidates by explained fraction */
        int ord[CAL_MAX_EFF];
        for (int k = 0; k < nc; k++) ord[k] = k;
        for (int a = 0; a < nc; a++)
            for (int b = a + 1; b < nc; b++)
                if (ex[ord[b]] > ex[ord[a]]) { int t = ord[a]; ord[a] = ord[b]; ord[b] = t; }
        double dbic[CAL_MAX_EFF];
        cal_fitres fits[CAL_MAX_EFF];
        for (int k = 0; k < nc; k++) dbic[k] = NAN;
        int best = -1, second = -1;
        for (int q = 0; q < nc && q < cal->o.n_refit; q++) {
            int k = ord[q];
            int e2[MDL_CAL_MAX_FOUND + 1];
            memcpy(e2, effs, sizeof(int) * (size_t)neff);
            e2[neff] = cand[k];
            cal_space s;
            space_build(cal, &s, e2, neff + 1);
            double xs[MDL_CAL_MAX_PAR];
            start_from(&s, xs, &cur, curfit.x);
            if (cal->o.verbose) fprintf(stderr, "calibrate: step %d: refit with %s (%d parameters)\n",
                                        step + 1, ty[cand[k]]->name, s.np);
            if (cal_fit(cal, &s, xs, &fits[k])) continue; /* a failed fit is no candidate */
            if (!fit_in_range(&s, &fits[k])) {
                if (cal->o.verbose) fprintf(stderr, "calibrate: %s: fitted values out of range, dropped\n",
                                            ty[cand[k]]->name);
                continue;
            }
            dbic[k] = curfit.bic - fits[k].bic;
            if (best < 0 || dbic[k] > dbic[best]) { second = best; best = k; }
            else if (second < 0 || dbic[k] > dbic[second]) second = k;
        }
        if (step == 0) {
            R->n_cand = nc;
            for (int q = 0; q < nc; q++) {
                int k = ord[q];
                snprintf(R->cand[q].effect, sizeof R->cand[q].effect, "%s", ty[cand[k]]->name);
                R->cand[q].explained = ex[k];
                R->cand[q].dbic = dbic[k];
            }
        }
        if (best < 0 || !(dbic[best] > cal->o.dbic_clear)) break;
        if (second >= 0 && dbic[second] > cal->o.dbic_clear &&
            dbic[best] - dbic[second] < cal->o.dbic_confounded && !ambiguous) {
            ambiguous = 1;
            snprintf(R->ambiguous[0], sizeof R->ambiguous[0], "%s", ty[cand[best]]->name);
            snprintf(R->ambiguous[1], sizeof R->ambiguous[1], "%s", ty[cand[second]]->name);
            int ea[MDL_CAL_MAX_FOUND + 1], eb[MDL_CAL_MAX_FOUND + 1];
            memcpy(ea, effs, sizeof(int) * (size_t)neff);
            memcpy(eb, effs, sizeof(int) * (size_t)neff);
            ea[neff] = cand[best];
            eb[neff] = cand[second];
            cal_space sa, sb;
            space_build(cal, &sa, ea, neff + 1);
            space_build(cal, &sb, eb, neff + 1);
            cal_discriminate(cal, &sa, fits[best].x, &sb, fits[second].x, R->discriminator,
                             sizeof R->discriminator);
        }
        effs[neff++] = cand[best];
        space_build(cal, &cur, effs, neff);
        curfit = fits[best];
    }
    /* order found effects by size: chi2 increase when each is switched back to null */
    R->n_found = neff;
    double fbase[MDL_CAL_MAX_PAR];
    memcpy(fbase, curfit.x, sizeof fbase);
    size_t nr = n_resid(cal, 1);
    double *f = malloc(nr * sizeof *f);
    if (!f) return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
    double size[MDL_CAL_MAX_FOUND];
    for (int j = 0; j < neff; j++) {
        double x[MDL_CAL_MAX_PAR];
        memcpy(x, fbase, sizeof x);
        for (int k = 0; k < cur.np; k++)
            if (cur.sp[k].eff == effs[j]) x[k] = cur.sp[k].null;
        resid(cal, &cur, x, f);
        double c2 = 0;
        for (size_t i = 0; i < nr; i++) c2 += f[i] * f[i];
        size[j] = c2 - curfit.chi2;
    }
    free(f);
    int ord[MDL_CAL_MAX_FOUND];
    for (int j = 0; j < neff; j++) ord[j] = j;
    for (int a = 0; a < neff; a++)
        for (int b = a + 1; b < neff; b++)
            if (size[ord[b]] > size[ord[a]]) { int t = ord[a]; ord[a] = ord[b]; ord[b] = t; }
    for (int j = 0; j < neff; j++) {
        snprintf(R->found[j], sizeof R->found[j], "%s", ty[effs[ord[j]]]->name);
        R->found_size[j] = size[ord[j]];
    }
    R->bic_final = curfit.bic;
    R->dbic = R->bic_declared - R->bic_final;
    R->n_par = cur.np;
    for (int j = 0; j < cur.np; j++) {
        mdl_cal_param *p = &R->par[j];
        snprintf(p->name, sizeof p->name, "%s", cur.sp[j].name);
        p->value = curfit.x[j];
        p->std_err = curfit.se[j];
        p->ci_lo = p->value - 1.96 * p->std_err;
        p->ci_hi = p->value + 1.96 * p->std_err;
        for (int k = 0; k < cur.np; k++) R->corr[j][k] = curfit.corr[j][k];
    }
    cal->final = cur;
    memcpy(cal->xfinal, curfit.x, sizeof cal->xfinal);
    for (int i = 0; i < cal->nrec; i++)
        if (replay(cal, i, &cur, curfit.x, cal->r[i].after, NULL))
            return MDL_FAIL(cal->ctx, MDL_E_NOCONV, "%s: replay of the final model went non-finite",
                            mdl_recording_get_path(cal->r[i].rec));
    fill_channels(cal, 0);
    /* verdict */
    int structured = 0;
    R->white_after = 1;
    for (int c = 0; c < R->n_chan; c++) {
        const mdl_cal_channel *ch = &R->chan[c];
        if (!ch->used_for_fit) continue;
        int white = !(ch->lb_p_after < cal->o.lb_alpha);
        if (!white) R->white_after = 0;
        if (!white && ch->rmse_after > cal->o.excess_unresolved * ch->noise) structured = 1;
    }
    char list[200] = "";
    for (int j = 0; j < neff; j++) {
        strncat(list, R->found[j], sizeof list - strlen(list) - 3);
        if (j + 1 < neff) strcat(list, ", ");
    }
    if (structured) {
        R->verdict = MDL_CAL_UNRESOLVED;
        snprintf(R->message, sizeof R->message,
                 "unresolved: the residual stays structured%s%s (see the channels' Ljung-Box and "
                 "the binned residual)", neff ? " after adding " : " and no library effect explains it",
                 neff ? list : "");
    } else if (ambiguous) {
        R->verdict = MDL_CAL_AMBIGUOUS;
        snprintf(R->message, sizeof R->message,
                 "ambiguous: %s and %s explain the data equally well (confounded); %s",
                 R->ambiguous[0], R->ambiguous[1], R->discriminator);
    } else if (neff) {
        R->verdict = MDL_CAL_FOUND;
        snprintf(R->message, sizeof R->message, "missing effect found: %s (dBIC %.1f)", list, R->dbic);
    } else {
        R->verdict = MDL_CAL_NONE_FOUND;
        snprintf(R->message, sizeof R->message,
                 "no missing effect found: no candidate beats the declared model by dBIC > %g",
                 cal->o.dbic_clear);
    }
    int driven = 0;
    for (int i = 0; i < cal->nrec; i++) driven |= cal->r[i].torque_input;
    if (driven)
        strncat(R->message, " [head-shaft torque replayed as the load: effects behind the shaft "
                "(drums, belt, material) are inside it and not identifiable here]",
                sizeof R->message - strlen(R->message) - 1);
    return MDL_OK;
}

static void fill_channels(mdl_cal *cal, int unused)
{
    (void)unused;
    mdl_cal_result *R = &cal->res;
    R->n_chan = 0;
    double *e = NULL;
    for (int i = 0; i < cal->nrec; i++) {
        cal_rec *r = &cal->r[i];
        free(e);
        e = malloc(r->n * sizeof *e);
        if (!e) return;
        for (int c = 0; c < NCH; c++) {
            if (!r->y[c]) continue;
            mdl_cal_channel *ch = &R->chan[R->n_chan];
            R->chan_rec[R->n_chan++] = i;
            memset(ch, 0, sizeof *ch);
            snprintf(ch->channel, sizeof ch->channel, "%s", cal_channel_names[c]);
            ch->used_for_fit = r->fit;
            ch->noise = r->noise[c];
            cal_metrics(r->y[c], r->before[c], r->n, &ch->rmse, &ch->nrmse, &ch->bias, &ch->n);
            cal_metrics(r->y[c], r->after[c], r->n, &ch->rmse_after, &ch->nrmse_after, &ch->bias_after,
                        &ch->n);
            ch->fit_pct = 100 * (1 - ch->nrmse);
            ch->fit_pct_after = 100 * (1 - ch->nrmse_after);
            ch->fit_pct_floor = ch->nrmse > 0 ? 100 * (1 - ch->nrmse * ch->noise / ch->rmse) : NAN;
            for (size_t j = 0; j < r->n; j++) e[j] = r->y[c][j] - r->before[c][j];
            ch->lb_p_before = cal_ljung_box_p(e, r->n, cal->o.lb_lags);
            for (size_t j = 0; j < r->n; j++) e[j] = r->y[c][j] - r->after[c][j];
            ch->lb_p_after = cal_ljung_box_p(e, r->n, cal->o.lb_lags);
        }
    }
    free(e);
}

const mdl_cal_result *mdl_cal_get_result(const mdl_cal *cal) { return &cal->res; }

const char *mdl_cal_state_name(int k) { return k >= 0 && k < NST ? cal_state_names[k] : NULL; }

static int chan_index(const char *name)
{
    for (int c = 0; c < NCH; c++)
        if (!strcmp(cal_channel_names[c], name)) return c;
    return -1;
}

int mdl_cal_get_series(const mdl_cal *cal, int rec, const char *channel, size_t *n, const double **t_s,
                       const double **meas, const double **before, const double **after)
{
    int c = chan_index(channel);
    if (rec < 0 || rec >= cal->nrec || c < 0 || !cal->r[rec].y[c])
        return MDL_FAIL(cal->ctx, MDL_E_INPUT, "calibrate: recording %d has no channel '%s'", rec, channel);
    const cal_rec *r = &cal->r[rec];
    *n = r->n;
    *t_s = r->t;
    *meas = r->y[c];
    *before = r->before[c];
    *after = r->after[c];
    return MDL_OK;
}

int mdl_cal_get_correlations(const mdl_cal *cal, int rec, const char *channel, int after, int nlag,
                             int state, double *acf, double *ccf)
{
    int c = chan_index(channel);
    if (rec < 0 || rec >= cal->nrec || c < 0 || !cal->r[rec].y[c] || nlag < 1 || state < 0 || state >= NST)
        return MDL_FAIL(cal->ctx, MDL_E_INPUT, "calibrate: no channel '%s' in recording %d (or bad lag/state)",
                        channel, rec);
    const cal_rec *r = &cal->r[rec];
    double *e = malloc(r->n * sizeof *e);
    if (!e) return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
    for (size_t j = 0; j < r->n; j++) e[j] = r->y[c][j] - (after ? r->after[c][j] : r->before[c][j]);
    int rc = 0;
    if (acf) rc = cal_acf(e, r->n, nlag, acf);
    if (ccf && !rc) rc = cal_ccf(e, r->st[state], r->n, nlag, ccf);
    free(e);
    return rc ? MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory") : MDL_OK;
}
