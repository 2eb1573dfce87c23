/* The measurement loop (docs/calibrate.md): replay, residuals, candidate ranking with the declared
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
#include <gsl/gsl_multifit.h>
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
    o->min_excess_removed = 0.5;
    o->form_unresolved = 0.3;
    o->max_iter = 200;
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
    /* inputs the machine cannot run (a frequency outside the converter's range) are refused
     * before anything is replayed */
    if (!rc) rc = mdl_recording_check_machine(cal->ctx, rec);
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
     * recorded head-shaft torque is replayed as a known input, not a fitted output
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

#define NO_FIELD ((size_t)-1)

/* Declared parameters refitted with every model, so that no effect wins by standing in for a
 * mis-set declared value or for the small structural differences any real rig has from its
 * sheet (a warmer stator, a saturating core, inertia the sheet does not list): the gear
 * efficiency, the four resistances and reactances of the circuit that a no-load and a locked-
 * rotor test would give, and the motor-side inertia. Each carries a prior: the sheet's value
 * with a standard uncertainty (`rel` of it; 0.05 absolute for the efficiency), entered as one
 * extra residual (x - x_sheet) / sd. Without it an empty-rig recording, where only the ratio of
 * a no-load loss to the efficiency is seen, lets the efficiency run to 1. The efficiency lives
 * in [0.3, 1] (logistic transform), the others are positive (log transform). */
static const struct {
    const char *flat, *file_key; /* flat name (mdl_machine_override), key in the machine file */
    size_t off;
    double rel;                  /* prior standard uncertainty, relative (efficiency: absolute) */
} declared[] = {
    {"gear_efficiency", "efficiency:", offsetof(drive_params, gear_efficiency), 0.05},
    {"motor_Rs_ohm", "Rs_ohm:", offsetof(drive_params, motor_Rs_ohm), 0.10},
    {"motor_Rr_ohm", "Rr_ohm:", offsetof(drive_params, motor_Rr_ohm), 0.10},
    {"motor_Xm_ohm", "Xm_ohm:", offsetof(drive_params, motor_Xm_ohm), 0.10},
    {"motor_Rfe_ohm", "Rfe_ohm:", offsetof(drive_params, motor_Rfe_ohm), 0.10},
    {"motor_inertia_kg_m2", "inertia_kg_m2:", offsetof(drive_params, motor_inertia_kg_m2), 0.25},
    /* the converter's voltage at 0 Hz (its boost, less the dead-time drop of a real inverter):
     * absolute sd 5 V, either sign (affine) */
    {"vfd_boost_V", "boost_V:", offsetof(drive_params, vfd_boost_V), 5.0},
    /* not a machine value: the readings' response time (below) */
    {"instrument_lag_s", NULL, NO_FIELD, 0.05},
};
#define NDECL ((int)(sizeof declared / sizeof declared[0]))

int cal_n_declared(void) { return NDECL; }
const char *cal_declared_file_key(int d) { return d >= 0 && d < NDECL ? declared[d].file_key : NULL; }
const char *cal_declared_name(int d) { return d >= 0 && d < NDECL ? declared[d].flat : NULL; }

/* The physical domain of a parameter, as a transform x = x(z) of the unconstrained fit
 * variable z (a trial step can then never leave the domain: James & Roos, MINUIT, CERN D506,
 * "parameter limits"). z = 0 is the start of the transform's scale, not a model. */
double cal_x_of_z(const cal_pspec *q, double z)
{
    switch (q->kind) {
    case CAL_T_LOG: return q->null * exp(z * q->scale / q->null);
    case CAL_T_LOGISTIC: return q->lo + (q->hi - q->lo) / (1 + exp(-z));
    case CAL_T_SOFTPLUS: return q->lo + q->scale * (z > 30 ? z : log1p(exp(z)));
    default: return q->null + q->scale * z;
    }
}

double cal_z_of_x(const cal_pspec *q, double x)
{
    switch (q->kind) {
    case CAL_T_LOG: return x > 0 ? log(x / q->null) * q->null / q->scale : -30;
    case CAL_T_LOGISTIC: {
        double u = (x - q->lo) / (q->hi - q->lo);
        u = fmin(fmax(u, 1e-9), 1 - 1e-9);
        return log(u / (1 - u));
    }
    case CAL_T_SOFTPLUS: {
        double u = (x - q->lo) / q->scale;
        if (u > 30) return u;
        return u > 1e-13 ? log(expm1(u)) : -30;
    }
    default: return (x - q->null) / q->scale;
    }
}

/* Does the effect touch a channel present in some recording (sensor keys per channel)? */
static int sensor_channel(const char *key)
{
    return strstr(key, "power") ? CH_POWER : strstr(key, "current") ? CH_CURRENT : strstr(key, "speed") ? CH_SPEED : -1;
}

static int sensor_key_observed(const mdl_cal *cal, const char *key)
{
    int ch = sensor_channel(key);
    if (ch < 0) return 1;
    for (int i = 0; i < cal->nrec; i++)
        if (cal->r[i].y[ch]) return 1;
    return 0;
}

/* Mean reading of channel ch over the fit recordings (the scale of a sensor offset). */
static double channel_mean(const mdl_cal *cal, int ch)
{
    double s = 0;
    size_t m = 0;
    for (int i = 0; i < cal->nrec; i++)
        for (size_t j = 0; cal->r[i].y[ch] && j < cal->r[i].n; j++)
            if (isfinite(cal->r[i].y[ch][j])) s += fabs(cal->r[i].y[ch][j]), m++;
    return m ? s / (double)m : 1;
}

static cal_pspec *space_add(cal_space *s, int eff, int key, double null, double scale, const char *name)
{
    cal_pspec *q = &s->sp[s->np++];
    memset(q, 0, sizeof *q);
    q->eff = eff;
    q->key = key;
    q->null = null;
    q->scale = scale;
    q->prior_mean = null;
    snprintf(q->name, sizeof q->name, "%s", name);
    return q;
}

/* Sensor effects are plausible only as small calibration errors: a gain within a few per cent
 * of 1 (prior sd 0.04, domain [0.85, 1.15]) and an offset within 2 % of the channel's mean
 * reading (prior sd; domain +-5 sd). A power meter that reads 16 % low is a broken meter, not
 * the explanation of a missing loss. */
static void sensor_prior(const mdl_cal *cal, const char *key, cal_pspec *q)
{
    q->kind = CAL_T_LOGISTIC;
    if (strstr(key, "gain")) {
        q->prior_sd = 0.04;
        q->lo = 0.85, q->hi = 1.15;
        q->scale = 0.01;
    } else {
        double sd = 0.02 * channel_mean(cal, sensor_channel(key));
        q->prior_sd = sd;
        q->lo = -5 * sd, q->hi = 5 * sd;
        q->scale = sd;
    }
}

/* Parameter space: declared parameters, then the fitted keys of each effect in effs. */
static void space_build(const mdl_cal *cal, cal_space *s, const int *effs, int neff)
{
    s->np = 0;
    for (int d = 0; d < NDECL; d++) {
        if (cal->decl_held[d]) continue;
        if (declared[d].off == NO_FIELD) {
            /* The instruments' response time: a reading is never the instantaneous value (a power
             * analyser integrates, a tachometer counts pulses over its gate time), modelled as a
             * first-order lag tau of the replayed outputs; 0 (instantaneous samples) at the
             * sheet, prior sd 50 ms, >= 0 (softplus). The fit starts at 1 ms: at exactly 0 the
             * softplus is flat. */
            cal_pspec *q = space_add(s, -1, d, 0.0, 0.01, declared[d].flat);
            q->prior_sd = declared[d].rel;
            q->kind = CAL_T_SOFTPLUS, q->lo = 0, q->hi = INFINITY;
            /* a lag well below the sample interval changes no sample (the response is flat
             * there): fits start at half the first recording's sample interval, the lag of a
             * reading that averages over its interval */
            const cal_rec *r0 = &cal->r[0];
            q->start = r0->n > 1 ? 0.5 * (r0->t[r0->n - 1] - r0->t[0]) / (double)(r0->n - 1) : 0;
            continue;
        }
        double v = *(const double *)((const char *)&cal->r[0].p + declared[d].off);
        int absolute = d == 0 || !strcmp(declared[d].flat, "vfd_boost_V");
        double sd = absolute ? declared[d].rel : declared[d].rel * v;
        cal_pspec *q = space_add(s, -1, d, v, sd, declared[d].flat);
        q->prior_sd = sd;
        if (d == 0) q->kind = CAL_T_LOGISTIC, q->lo = 0.3, q->hi = 1.0;
        else if (absolute) q->kind = CAL_T_AFFINE, q->lo = -INFINITY, q->hi = INFINITY;
        else q->kind = CAL_T_LOG, q->lo = 0, q->hi = INFINITY;
    }
    const drive_effect_type *const *ty = drive_effect_types();
    for (int j = 0; j < neff; j++) {
        const drive_effect_type *t = ty[effs[j]];
        for (int k = 0; k < t->n_params; k++) {
            const drive_effect_param *pp = &t->params[k];
            if (!key_fitted(pp->key)) continue;
            int sensor = !strcmp(t->name, "sensor");
            if (sensor && (!sensor_key_observed(cal, pp->key) || cal->sensor_held[k])) continue;
            if (s->np >= MDL_CAL_MAX_PAR) break;
            char nm[80];
            snprintf(nm, sizeof nm, "%s.%s", t->name, pp->key);
            cal_pspec *q = space_add(s, effs[j], k, key_null(pp), key_scale(pp), nm);
            q->lo = pp->min, q->hi = pp->max;
            if (sensor) sensor_prior(cal, pp->key, q);
            else if (q->null <= pp->min) q->kind = CAL_T_SOFTPLUS; /* a loss >= 0, a factor >= 1 */
            else q->kind = CAL_T_LOGISTIC;
        }
    }
}

static int n_prior(const cal_space *s)
{
    int n = 0;
    for (int j = 0; j < s->np; j++) n += s->sp[j].prior_sd > 0;
    return n;
}

/* The replay model of recording i at parameter values x (unscaled). */
static void model_at(const mdl_cal *cal, int i, const cal_space *s, const double *x, cal_qs_model *m)
{
    cal_qs_model_init(m, &cal->r[i].p, cal->o.replay_dt_s);
    m->dt_slow_s = 2 * cal->o.replay_dt_s;
    cal_qs_model_set_effects(m, &cal->r[i].eff);
    for (int j = 0; j < s->np; j++) {
        const cal_pspec *q = &s->sp[j];
        if (q->eff < 0 && declared[q->key].off == NO_FIELD) m->lag_s = x[j];
        else if (q->eff < 0) *(double *)((char *)&m->p + declared[q->key].off) = x[j];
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

/* Length of the data part of the residual: (y - yhat) / noise over the fit recordings. */
static size_t n_data(const mdl_cal *cal)
{
    size_t n = 0;
    for (int i = 0; i < cal->nrec; i++) {
        if (!cal->r[i].fit) continue;
        for (int c = 0; c < NCH; c++)
            if (cal->r[i].y[c]) n += cal->r[i].n;
    }
    return n;
}

/* The whole residual of space s: its priors first, then the data. */
static size_t n_resid(const mdl_cal *cal, const cal_space *s) { return (size_t)n_prior(s) + n_data(cal); }

/* Weighted residual at x: priors (if with_priors) then data, missing samples 0. 0, or -1 when
 * a replay went non-finite. */
static int resid_x(mdl_cal *cal, const cal_space *s, const double *x, double *f, int with_priors)
{
    size_t k = 0;
    for (int j = 0; with_priors && j < s->np; j++)
        if (s->sp[j].prior_sd > 0) f[k++] = (x[j] - s->sp[j].prior_mean) / s->sp[j].prior_sd;
    /* the recordings replay independently, each into its own work rows: one per thread, and
     * the residual is assembled afterwards in recording order (the same for any thread count) */
    int bad = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(| : bad)
    for (int i = 0; i < cal->nrec; i++)
        if (cal->r[i].fit) bad |= replay(cal, i, s, x, cal->r[i].work, NULL) != 0;
    cal->n_replays++;
    if (bad) return -1;
    for (int i = 0; i < cal->nrec; i++) {
        cal_rec *r = &cal->r[i];
        if (!r->fit) continue;
        for (int c = 0; c < NCH; c++) {
            if (!r->y[c]) continue;
            for (size_t j = 0; j < r->n; j++) {
                double e = (r->y[c][j] - r->work[c][j]) / r->noise[c];
                f[k++] = isnan(e) ? 0 : e;
            }
        }
    }
    return 0;
}

static int resid(mdl_cal *cal, const cal_space *s, const double *x, double *f) { return resid_x(cal, s, x, f, 1); }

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

/* Residual at the fit variables z. A replay that goes non-finite (a trial step into a model
 * that runs away) returns a residual of 1e8 everywhere instead of an error status: the trust
 * region driver then rejects the step and shrinks its radius, as for any step that increases
 * the cost (GSL's driver does not shrink on an error status; it would retry the same trial). */
static int nls_f(const gsl_vector *z, void *data, gsl_vector *f)
{
    nls_data *d = data;
    for (int j = 0; j < d->s->np; j++) d->x[j] = cal_x_of_z(&d->s->sp[j], gsl_vector_get(z, j));
    if (resid(d->cal, d->s, d->x, f->data)) gsl_vector_set_all(f, 1e8);
    return GSL_SUCCESS;
}

/* Forward-difference Jacobian in z with an absolute step: GSL's own difference Jacobian steps by
 * h |z_j|, which collapses to round-off where z_j sits near 0. */
static int nls_df(const gsl_vector *z, void *data, gsl_matrix *J)
{
    size_t n = J->size1, p = J->size2;
    gsl_vector *f0 = gsl_vector_alloc(n), *f1 = gsl_vector_alloc(n), *zz = gsl_vector_alloc(p);
    int rc = GSL_SUCCESS;
    if (!f0 || !f1 || !zz) rc = GSL_ENOMEM;
    if (!rc) rc = nls_f(z, data, f0);
    for (size_t j = 0; !rc && j < p; j++) {
        const double h = 1e-4;
        gsl_vector_memcpy(zz, z);
        gsl_vector_set(zz, j, gsl_vector_get(z, j) + h);
        rc = nls_f(zz, data, f1);
        for (size_t i = 0; !rc && i < n; i++) gsl_matrix_set(J, i, j, (f1->data[i] - f0->data[i]) / h);
    }
    if (f0) gsl_vector_free(f0);
    if (f1) gsl_vector_free(f1);
    if (zz) gsl_vector_free(zz);
    return rc;
}

/* Forward-difference Jacobian in x of the whole residual at x (f0: the residual there). */
static int x_jacobian(mdl_cal *cal, const cal_space *s, const double *x, const gsl_vector *f0,
                      gsl_vector *f1, gsl_matrix *J)
{
    const size_t p = (size_t)s->np, n = f0->size;
    double xx[MDL_CAL_MAX_PAR];
    int rc = 0;
    for (size_t j = 0; !rc && j < p; j++) {
        memcpy(xx, x, sizeof(double) * p);
        double h = 1e-4 * s->sp[j].scale;
        xx[j] += h;
        rc = resid(cal, s, xx, f1->data);
        for (size_t i = 0; !rc && i < n; i++) gsl_matrix_set(J, i, j, (f1->data[i] - f0->data[i]) / h);
    }
    return rc;
}

/* Declared values that are neither refitted nor determined by the recordings, with the
 * standard uncertainty of a data sheet (relative, 1 sd): weighed masses 5 %, drum inertias
 * computed from drawings 10 %, the leakage reactances that a locked-rotor test splits only by
 * convention 10 %, the pitch radius 0.5 %. A structural difference of the rig in them biases
 * the fit; the intervals carry it as "consider parameters" (Schmidt 1966; Tapley, Schutz and
 * Born, Statistical Orbit Determination, 2004, sec. 6.2): the optimum's linearised shift when
 * value c moves by its sd, dx_c = -(J^T J)^-1 J^T dr_c, and the variance sum_c dx_c^2 added
 * to the statistical one. */
static const struct {
    size_t off;
    double rel;
} consider[] = {
    {offsetof(drive_params, belt_mass_kg_m), 0.05},
    {offsetof(drive_params, bucket_mass_kg), 0.05},
    {offsetof(drive_params, head_inertia_kg_m2), 0.10},
    {offsetof(drive_params, boot_inertia_kg_m2), 0.10},
    {offsetof(drive_params, motor_Xls_ohm), 0.10},
    {offsetof(drive_params, motor_Xlr_ohm), 0.10},
    {offsetof(drive_params, drum_radius_m), 0.005},
};

/* Scale declared value c by (1 + f) in every recording's parameters. */
static void consider_scale(mdl_cal *cal, int c, double f)
{
    for (int i = 0; i < cal->nrec; i++) *(double *)((char *)&cal->r[i].p + consider[c].off) *= 1 + f;
}

/* var[j] += sum_c dx_c[j]^2 at the optimum x (J, cov = (J^T J)^-1 and f0 from x_covariance). */
static int consider_var(mdl_cal *cal, const cal_space *s, const double *x, const gsl_matrix *J,
                        const gsl_matrix *cov, const gsl_vector *f0, gsl_vector *f1,
                        gsl_vector *g, double *var)
{
    const size_t p = (size_t)s->np, n = f0->size;
    for (size_t c = 0; c < sizeof consider / sizeof consider[0]; c++) {
        double saved[MDL_CAL_MAX_REC];
        for (int i = 0; i < cal->nrec && i < MDL_CAL_MAX_REC; i++)
            saved[i] = *(double *)((char *)&cal->r[i].p + consider[c].off);
        consider_scale(cal, (int)c, consider[c].rel);
        int rc = resid(cal, s, x, f1->data);
        for (int i = 0; i < cal->nrec && i < MDL_CAL_MAX_REC; i++)
            *(double *)((char *)&cal->r[i].p + consider[c].off) = saved[i];
        if (rc) continue; /* a replay that runs away at +1 sd: no linear estimate */
        for (size_t i = 0; i < n; i++) f1->data[i] -= f0->data[i];
        gsl_blas_dgemv(CblasTrans, 1.0, J, f1, 0.0, g); /* J^T dr */
        for (size_t j = 0; j < p; j++) {
            double dx = 0;
            for (size_t k = 0; k < p; k++) dx -= gsl_matrix_get(cov, j, k) * gsl_vector_get(g, k);
            var[j] += dx * dx;
        }
    }
    return 0;
}

/* Covariance of the physical parameters at the optimum x: a Jacobian in x itself (the
 * transform's derivative vanishes at a bound, so the z Jacobian would give no interval there),
 * scaled by the residual variance chi2 / (N - p); also the Gauss-Newton step the data ask for
 * from x when no bound holds them (x + step: how far past a bound the data would go). */
static int x_covariance(mdl_cal *cal, const cal_space *s, const double *x, size_t n, cal_fitres *fit,
                        double *sys_var)
{
    size_t p = (size_t)s->np;
    gsl_matrix *J = gsl_matrix_alloc(n, p), *cov = gsl_matrix_alloc(p, p);
    gsl_vector *f0 = gsl_vector_alloc(n), *f1 = gsl_vector_alloc(n), *g = gsl_vector_alloc(p);
    int rc = 0;
    if (!J || !cov || !f0 || !f1 || !g) rc = -1;
    if (!rc) rc = resid(cal, s, x, f0->data);
    if (!rc) rc = x_jacobian(cal, s, x, f0, f1, J);
    if (!rc) {
        gsl_multifit_nlinear_covar(J, 1e-12, cov);
        double s2 = fit->chi2 / (double)(fit->N > p ? fit->N - p : 1);
        /* a residual that is not white (structure the model lacks, a drift) carries fewer
         * independent samples than it has: the variance grows by the factor (1 + rho1) /
         * (1 - rho1) of an AR(1) residual with lag-1 autocorrelation rho1 (the effective sample
         * size N (1 - rho1) / (1 + rho1); Bayley & Hammersley 1946) */
        double a0 = 0, a1 = 0;
        for (size_t i = 0; i < n; i++) a0 += f0->data[i] * f0->data[i];
        for (size_t i = 1; i < n; i++) a1 += f0->data[i] * f0->data[i - 1];
        double rho = a0 > 0 ? a1 / a0 : 0;
        if (rho > 0 && rho < 0.99) s2 *= (1 + rho) / (1 - rho);
        else if (rho >= 0.99) s2 *= 199;
        for (size_t j = 0; j < p; j++) fit->se[j] = sqrt(fabs(gsl_matrix_get(cov, j, j)) * s2);
        for (size_t a = 0; a < p; a++)
            for (size_t b = 0; b < p; b++) {
                double caa = gsl_matrix_get(cov, a, a), cbb = gsl_matrix_get(cov, b, b);
                fit->corr[a][b] = caa > 0 && cbb > 0 ? gsl_matrix_get(cov, a, b) / sqrt(caa * cbb) : 0;
            }
        gsl_blas_dgemv(CblasTrans, 1.0, J, f0, 0.0, g); /* J^T f */
        for (size_t j = 0; j < p; j++) {
            double st = 0;
            for (size_t k = 0; k < p; k++) st -= gsl_matrix_get(cov, j, k) * gsl_vector_get(g, k);
            fit->free_step[j] = st;
        }
        if (sys_var) {
            for (size_t j = 0; j < p; j++) sys_var[j] = 0;
            rc = consider_var(cal, s, x, J, cov, f0, f1, g, sys_var);
        }
    }
    if (J) gsl_matrix_free(J);
    if (cov) gsl_matrix_free(cov);
    if (f0) gsl_vector_free(f0);
    if (f1) gsl_vector_free(f1);
    if (g) gsl_vector_free(g);
    return rc;
}

/* chi^2 of the data part alone at x (priors left out). */
static double chi2_data(mdl_cal *cal, const cal_space *s, const double *x)
{
    size_t n = n_data(cal);
    double *f = malloc(n * sizeof *f), c2 = NAN;
    if (f && !resid_x(cal, s, x, f, 0)) {
        c2 = 0;
        for (size_t i = 0; i < n; i++) c2 += f[i] * f[i];
    }
    free(f);
    return c2;
}

/* Fit space s from x0 (physical values; NULL: declared values and nulls). Fills fit; a fit
 * that did not converge by the driver's own tests within max_iter iterations, restarted twice
 * from where it stopped, has fit->converged 0
 * and is never used as a result. MDL_OK, MDL_E_NOMEM. */
int cal_fit(mdl_cal *cal, const cal_space *s, const double *x0, cal_fitres *fit)
{
    size_t n = n_resid(cal, s), p = (size_t)s->np;
    double x[MDL_CAL_MAX_PAR] = {0};
    memset(fit, 0, sizeof *fit);
    if (p == 0) { /* nothing these recordings determine: the declared model as it is */
        fit->N = n_valid(cal);
        fit->chi2 = fit->chi2_data = chi2_data(cal, s, x);
        fit->bic = (double)fit->N * log(fit->chi2 / (double)fit->N);
        fit->converged = isfinite(fit->chi2);
        return MDL_OK;
    }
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
    if (!w || !z) {
        if (w) gsl_multifit_nlinear_free(w);
        if (z) gsl_vector_free(z);
        return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory (n=%zu, p=%zu)", n, p);
    }
    for (size_t j = 0; j < p; j++) {
        const cal_pspec *q = &s->sp[j];
        double v = x0 ? x0[j] : q->null;
        /* a softplus is flat at its bound: a start there could never move */
        double vmin = fmax(q->lo + 0.1 * q->scale, q->start);
        if (q->kind == CAL_T_SOFTPLUS && v < vmin) v = vmin;
        gsl_vector_set(z, j, cal_z_of_x(q, v));
    }
    int info = 0;
    int rc = gsl_multifit_nlinear_init(z, &fdf, w);
    if (!rc) rc = gsl_multifit_nlinear_driver(cal->o.max_iter, 1e-6, 1e-6, 1e-10, NULL, NULL, &info, w);
    /* out of iterations while still moving (a long curved valley, a region shrunk by the
     * failed steps of a start far from the optimum): restart from where it stopped with a
     * fresh trust region and scaling, twice at most (More 1978, "The Levenberg-Marquardt
     * algorithm": the region's radius is a property of the start, not of the problem) */
    double c_prev = NAN;
    for (int again = 0; again < 2 && rc == GSL_EMAXITER && gsl_multifit_nlinear_niter(w) > 1; again++) {
        gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &c_prev);
        gsl_vector_memcpy(z, gsl_multifit_nlinear_position(w));
        rc = gsl_multifit_nlinear_init(z, &fdf, w);
        if (!rc) rc = gsl_multifit_nlinear_driver(cal->o.max_iter, 1e-6, 1e-6, 1e-10, NULL, NULL, &info, w);
        if (cal->o.verbose > 1)
            fprintf(stderr, "  fit: restarted after %d iterations: %s\n", cal->o.max_iter, gsl_strerror(rc));
    }
    /* still moving after the restarts, but the cost no longer falls: the steps run along a
     * direction the data do not determine (a logistic or log parameter walking into its flat
     * tail). The optimum of the cost is reached (MINPACK's ftol test, More, Garbow & Hillstrom
     * 1980: relative reduction below 1e-9 over a whole round) */
    if (rc == GSL_EMAXITER && isfinite(c_prev)) {
        double c_now;
        gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &c_now);
        if (c_prev - c_now <= 1e-9 * c_prev) rc = GSL_SUCCESS;
        if (cal->o.verbose > 1)
            fprintf(stderr, "  fit: cost %.12g after the last round, %.12g before: %s\n", c_now, c_prev,
                    rc == GSL_SUCCESS ? "stalled, converged in the cost" : "still falling");
    }
    /* converged: one of the driver's tests passed (small step, small gradient), or no step
     * lowers the cost any more (GSL_ENOPROG: the trust region shrank to nothing at the
     * optimum, where the difference Jacobian's round-off is all that is left) */
    fit->converged = rc == GSL_SUCCESS || rc == GSL_ENOPROG;
    fit->status = rc;
    fit->niter = (int)gsl_multifit_nlinear_niter(w);
    /* no step on the first iteration (the driver's GSL_EMAXITER with info GSL_ENOPROG): the
     * start may already be the optimum (a declared model whose parameters these data do not
     * move); the driver's own gradient test on the start point tells */
    if (!fit->converged && fit->niter <= 1 && info == GSL_ENOPROG) {
        gsl_vector *g = gsl_vector_alloc(p);
        if (g) {
            gsl_blas_dgemv(CblasTrans, 1.0, gsl_multifit_nlinear_jac(w), gsl_multifit_nlinear_residual(w), 0.0, g);
            double fnorm = gsl_blas_dnrm2(gsl_multifit_nlinear_residual(w)), gmax = 0;
            for (size_t j = 0; j < p; j++)
                gmax = fmax(gmax, fabs(gsl_vector_get(g, j)) * fmax(fabs(gsl_vector_get(gsl_multifit_nlinear_position(w), j)), 1));
            fit->converged = gmax <= 1e-6 * fmax(0.5 * fnorm * fnorm, 1);
            gsl_vector_free(g);
        }
    }
    gsl_vector *zs = gsl_multifit_nlinear_position(w);
    gsl_vector *f = gsl_multifit_nlinear_residual(w);
    double chi2;
    gsl_blas_ddot(f, f, &chi2);
    for (size_t j = 0; j < p; j++) fit->x[j] = cal_x_of_z(&s->sp[j], gsl_vector_get(zs, j));
    gsl_multifit_nlinear_free(w);
    gsl_vector_free(z);
    size_t N = n_valid(cal);
    fit->np = s->np;
    fit->chi2 = chi2;
    fit->N = N;
    fit->bic = (double)N * log(chi2 / (double)N) + (double)p * log((double)N);
    fit->chi2_data = chi2_data(cal, s, fit->x);
    if (!isfinite(chi2) || chi2 >= 1e15) fit->converged = 0;
    if (fit->converged && x_covariance(cal, s, fit->x, n, fit, NULL)) fit->converged = 0;
    if (cal->o.verbose > 1)
        fprintf(stderr, "  fit: %d parameters, %s after %d iterations (%s), chi2 %g\n", s->np,
                fit->converged ? "converged" : "NOT converged", fit->niter, gsl_strerror(rc), chi2);
    for (int j = 0; cal->o.verbose > 2 && j < s->np; j++)
        fprintf(stderr, "    %-40s %.6g (prior %.4g sd %.3g)\n", s->sp[j].name, fit->x[j], s->sp[j].prior_mean,
                s->sp[j].prior_sd);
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

/* Least-squares coefficients c of E c ~ v (E n x ne, copied), for the linearised start. */
static void lin_coef(const gsl_matrix *E, const gsl_vector *v, double *c)
{
    size_t n = E->size1, p = E->size2;
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, p);
    gsl_vector *cv = gsl_vector_alloc(p);
    gsl_matrix *cov = gsl_matrix_alloc(p, p);
    double chisq;
    size_t rank;
    for (size_t j = 0; j < p; j++) c[j] = 1;
    if (w && cv && cov && !gsl_multifit_linear_tsvd(E, v, 1e-8, cv, cov, &chisq, &rank, w))
        for (size_t j = 0; j < p; j++) c[j] = gsl_vector_get(cv, j);
    if (w) gsl_multifit_linear_free(w);
    if (cv) gsl_vector_free(cv);
    if (cov) gsl_matrix_free(cov);
}

/* Rank the effects not in the current model: for each, the fraction of the current residual
 * (with the current model's own sensitivities projected out) that the span of the effect's
 * sensitivities explains (the error-reduction ratio of Billings, Nonlinear System
 * Identification, 2013, ch. 3, for a block of regressors). Also, per candidate: the linearised
 * size of its parameters (physical values, in the order the candidate adds them to the space:
 * the start of its fit), and the part of the residual it explains (proj, n_data values each;
 * NULL: not wanted), from which effects equivalent on these recordings are told. */
int cal_rank(mdl_cal *cal, const cal_space *cur, const double *xcur, const int *cand, int ncand,
             double *explained, double (*xlin)[MDL_CAL_MAX_PAR], double *proj)
{
    size_t n = n_data(cal);
    gsl_vector *r0 = gsl_vector_alloc(n), *col = gsl_vector_alloc(n), *rp = gsl_vector_alloc(n);
    gsl_matrix *Q = gsl_matrix_alloc(n, (size_t)cur->np);
    int rc = MDL_OK;
    if (!r0 || !col || !rp || !Q) {
        rc = MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
        goto out;
    }
    if (resid_x(cal, cur, xcur, r0->data, 0)) {
        rc = MDL_FAIL(cal->ctx, MDL_E_NOCONV, "calibrate: replay failed");
        goto out;
    }
    /* the current model's own sensitivities (declared parameters and effects already in) */
    double x[MDL_CAL_MAX_PAR];
    for (int j = 0; j < cur->np; j++) {
        memcpy(x, xcur, sizeof(double) * (size_t)cur->np);
        x[j] += 1e-3 * cur->sp[j].scale;
        resid_x(cal, cur, x, col->data, 0);
        for (size_t i = 0; i < n; i++) gsl_matrix_set(Q, i, (size_t)j, col->data[i] - r0->data[i]);
    }
    int rq = basis(Q, 1e-8);
    gsl_vector_memcpy(rp, r0);
    project_out(Q, rq, rp);
    double rr;
    gsl_blas_ddot(rp, rp, &rr);
    for (int e = 0; e < ncand; e++) {
        explained[e] = 0;
        if (proj) memset(proj + (size_t)e * n, 0, n * sizeof(double));
        cal_space s;
        space_build(cal, &s, &cand[e], 1);
        /* the candidate on top of the current model (its effects stay as fitted) */
        cal_space both = *cur;
        double xb[MDL_CAL_MAX_PAR];
        memcpy(xb, xcur, sizeof(double) * (size_t)cur->np);
        for (int j = 0; j < s.np && both.np < MDL_CAL_MAX_PAR; j++) {
            if (s.sp[j].eff < 0) continue;
            both.sp[both.np] = s.sp[j];
            xb[both.np++] = s.sp[j].null;
        }
        int ne = both.np - cur->np;
        if (ne <= 0) continue;
        gsl_matrix *E = gsl_matrix_alloc(n, (size_t)ne), *E2 = gsl_matrix_alloc(n, (size_t)ne);
        if (!E || !E2) {
            if (E) gsl_matrix_free(E);
            rc = MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
            goto out;
        }
        for (int j = 0; j < ne; j++) {
            int jj = cur->np + j;
            /* the effect switched on at one scale step (a typical size) from its null value:
             * a secant, not a tangent, because some effects (smoothed Coulomb terms, atanh
             * creep) are flat at zero; the residual falls where the effect explains it */
            xb[jj] += both.sp[jj].scale;
            resid_x(cal, &both, xb, col->data, 0);
            xb[jj] = both.sp[jj].null;
            gsl_vector_sub(col, r0);
            gsl_vector_scale(col, -1);
            project_out(Q, rq, col);
            gsl_matrix_set_col(E, (size_t)j, col);
        }
        gsl_matrix_memcpy(E2, E);
        double c[MDL_CAL_MAX_PAR];
        lin_coef(E2, rp, c);
        for (int j = 0; j < ne; j++) {
            const cal_pspec *q = &both.sp[cur->np + j];
            double v = q->null + q->scale * c[j];
            /* inside the domain: a loss the linearisation makes negative starts small */
            if (q->kind == CAL_T_SOFTPLUS && v <= q->lo) v = q->lo + 0.1 * q->scale;
            if (q->kind == CAL_T_LOGISTIC) v = fmin(fmax(v, q->lo + 0.01 * (q->hi - q->lo)), q->hi - 0.01 * (q->hi - q->lo));
            if (xlin) xlin[e][j] = v;
        }
        int re = basis(E, 1e-8);
        double ex = 0;
        for (int j = 0; j < re; j++) {
            gsl_vector_view cj = gsl_matrix_column(E, (size_t)j);
            double a;
            gsl_blas_ddot(&cj.vector, rp, &a);
            ex += a * a;
            if (proj) {
                gsl_vector_view pv = gsl_vector_view_array(proj + (size_t)e * n, n);
                gsl_blas_daxpy(a, &cj.vector, &pv.vector);
            }
        }
        explained[e] = rr > 0 ? ex / rr : 0;
        gsl_matrix_free(E);
        gsl_matrix_free(E2);
    }
out:
    if (Q) gsl_matrix_free(Q);
    if (r0) gsl_vector_free(r0);
    if (col) gsl_vector_free(col);
    if (rp) gsl_vector_free(rp);
    return rc;
}

/* Are candidates a and b equivalent on these recordings: do they explain the same part of the
 * residual, to within tol of its size? Then no fit tells them apart, and they must never be
 * fitted together (their sum is singular). */
static int equivalent(const double *pa, const double *pb, size_t n, double tol)
{
    double d = 0, a = 0, b = 0;
    for (size_t i = 0; i < n; i++) {
        d += (pa[i] - pb[i]) * (pa[i] - pb[i]);
        a += pa[i] * pa[i];
        b += pb[i] * pb[i];
    }
    return a > 0 && b > 0 && d <= tol * tol * fmax(a, b);
}

/* ---------------------------------------------------------------- the loop */

static void fill_channels(mdl_cal *cal, int after_only);

int cal_space_for(const mdl_cal *cal, const int *effs, int neff, cal_space *s)
{
    space_build(cal, s, effs, neff);
    return s->np;
}

/* A fit explains a missing effect only when no sensor parameter sits at its plausibility bound
 * (a gain of 0.85 or 1.15, an offset of 5 sd): there it stands in for something else. The
 * number of such parameters; with hold, they are marked in cal->sensor_held, so that the next
 * fit of the sensor leaves them at their null (a meter that reads right) and fits the others. */
static int sensor_at_bound(mdl_cal *cal, const cal_space *s, const cal_fitres *f, int hold)
{
    int n = 0;
    for (int j = 0; j < s->np; j++) {
        const cal_pspec *q = &s->sp[j];
        if (q->eff < 0 || q->kind != CAL_T_LOGISTIC || !(q->prior_sd > 0)) continue;
        double m = 0.02 * (q->hi - q->lo);
        if (f->x[j] < q->lo + m || f->x[j] > q->hi - m) {
            n++;
            if (hold) cal->sensor_held[q->key] = 1;
        }
    }
    return n;
}

/* Start vector for a space: the current fit's values for the effects already in, the sheet's
 * values for the declared parameters (the refitted baseline has bent them to absorb the very
 * effect being tried, a poor start), xnew (the linearised size, times `mult`) for the new. */
static void start_from(const cal_space *s, double *x, const cal_space *prev, const double *xp, const double *xnew,
                       double mult)
{
    int knew = 0;
    for (int j = 0; j < s->np; j++) {
        const cal_pspec *q = &s->sp[j];
        x[j] = q->null;
        if (q->eff < 0) continue;
        int found = 0;
        for (int k = 0; prev && k < prev->np; k++)
            if (!strcmp(prev->sp[k].name, q->name)) x[j] = xp[k], found = 1;
        if (found) continue;
        double v = xnew ? q->null + mult * (xnew[knew] - q->null) : q->null + q->scale;
        if (q->kind == CAL_T_SOFTPLUS && v <= q->lo) v = q->lo + 0.1 * q->scale;
        if (q->kind == CAL_T_LOGISTIC) v = fmin(fmax(v, q->lo + 0.01 * (q->hi - q->lo)), q->hi - 0.01 * (q->hi - q->lo));
        x[j] = v;
        knew++;
    }
}

/* Several starts (the linearised size, half and twice it, the effect's typical size): the
 * converged fit with the lowest chi^2. Later starts run only when the first did not converge. */
static int fit_multistart(mdl_cal *cal, const cal_space *s, const cal_space *cur, const cal_fitres *curfit,
                          const double *xlin, cal_fitres *best)
{
    static const double mult[3] = {1, 0.5, 2};
    best->converged = 0;
    for (int a = 0; a < 4; a++) {
        double xs[MDL_CAL_MAX_PAR];
        start_from(s, xs, cur, curfit->x, a < 3 ? xlin : NULL, a < 3 ? mult[a] : 1);
        cal_fitres f;
        int rc = cal_fit(cal, s, xs, &f);
        if (rc) return rc;
        if (f.converged && (!best->converged || f.chi2 < best->chi2)) *best = f;
        /* done when converged no worse than the model without the effect (which the larger
         * model holds: the effect at its null), else a local minimum: try the next start */
        if (best->converged && best->chi2 <= curfit->chi2 * (1 + 1e-9)) break;
    }
    return MDL_OK;
}

/* Fraction of the structured excess chi^2_data - N of `cur` that `next` removes. A missing
 * effect removes most of it; a candidate that only trims the small structural differences every
 * real rig has from its sheet (chi^2 a few per cent above N, not noise, so BIC alone rewards
 * any extra parameter when N is 10^5) removes little. */
static double excess_removed(const cal_fitres *cur, const cal_fitres *next)
{
    double ex = cur->chi2_data - (double)cur->N;
    /* an excess within 3 standard deviations of chi^2 (sqrt(2 N)) is noise: the residual is at
     * the noise and BIC alone decides (1 = the whole excess) */
    if (ex < 3 * sqrt(2.0 * (double)cur->N)) return 1;
    return (cur->chi2_data - next->chi2_data) / ex;
}

static int at_noise(const cal_fitres *f)
{
    return f->chi2_data - (double)f->N < 3 * sqrt(2.0 * (double)f->N);
}

static void names_append(char *buf, size_t len, const char *name)
{
    if (buf[0]) strncat(buf, ", ", len - strlen(buf) - 1);
    strncat(buf, name, len - strlen(buf) - 1);
}

/* Declared values the final fit holds at a bound of their domain (the efficiency at 1, say):
 * which, and how far past it the data would take them (the free Gauss-Newton step). */
static void bounds_note(const cal_space *s, const cal_fitres *f, char *buf, size_t len)
{
    buf[0] = 0;
    for (int j = 0; j < s->np; j++) {
        const cal_pspec *q = &s->sp[j];
        if (q->kind != CAL_T_LOGISTIC || q->eff >= 0) continue;
        double m = 1e-3 * (q->hi - q->lo);
        if (f->x[j] > q->lo + m && f->x[j] < q->hi - m) continue;
        char one[200];
        snprintf(one, sizeof one, "%s held at its bound %.4g (the data would take it to %.4g)", q->name,
                 f->x[j], f->x[j] + f->free_step[j]);
        names_append(buf, len, one);
    }
}

/* The declared refit that did not converge: the values it moved more than 3 prior sd from the
 * sheet, or to a bound of their domain, with where they stopped. */
static void declared_walk_note(const cal_space *s, const cal_fitres *f, char *buf, size_t len)
{
    snprintf(buf, len, "the declared model alone does not fit these recordings (its refit did not converge: "
             "%s after %d iterations)", gsl_strerror(f->status), f->niter);
    char list[400] = "";
    for (int j = 0; j < s->np; j++) {
        const cal_pspec *q = &s->sp[j];
        if (q->eff >= 0 || !(q->prior_sd > 0)) continue;
        double nsd = (f->x[j] - q->prior_mean) / q->prior_sd;
        int at_bound = q->kind == CAL_T_LOGISTIC && (f->x[j] < q->lo + 1e-3 * (q->hi - q->lo) ||
                                                      f->x[j] > q->hi - 1e-3 * (q->hi - q->lo));
        if (fabs(nsd) < 3 && !at_bound) continue;
        char one[120];
        snprintf(one, sizeof one, "%s %.4g (sheet %.4g, %+.1f sd%s)", q->name, f->x[j], q->prior_mean, nsd,
                 at_bound ? ", at its bound" : "");
        names_append(list, sizeof list, one);
    }
    if (list[0]) {
        strncat(buf, ": it walks ", len - strlen(buf) - 1);
        strncat(buf, list, len - strlen(buf) - 1);
    }
}

int mdl_cal_run(mdl_cal *cal)
{
    mdl_cal_result *R = &cal->res;
    memset(R, 0, sizeof *R);
    memset(cal->decl_held, 0, sizeof cal->decl_held);
    memset(cal->sensor_held, 0, sizeof cal->sensor_held);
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
    /* identifiability of the declared parameters: one that moves the residual by less than one
     * noise unit in all (root sum of squares) when changed by its prior's sd is not determined
     * by these recordings (the iron-loss resistance on a speed-only recording, the inertia on
     * steady readings): it is held at the sheet's value, not refitted. The test runs with
     * every candidate loss on at its typical size: the slip, and so the rotor resistance, only
     * shows under a load, and an empty rig's only load is the loss being looked for. */
    {
        size_t nd = n_data(cal);
        double *f0 = malloc(nd * sizeof *f0), *f1 = malloc(nd * sizeof *f1);
        if (!f0 || !f1) {
            free(f0), free(f1);
            return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
        }
        const drive_effect_type *const *tyr = drive_effect_types();
        int all[CAL_MAX_EFF], na = 0;
        for (int e = 0; tyr[e] && e < CAL_MAX_EFF; e++)
            if (tyr[e]->eval) all[na++] = e; /* physical effects (sensors load nothing) */
        cal_space sref;
        space_build(cal, &sref, all, na);
        double xr[MDL_CAL_MAX_PAR];
        for (int j = 0; j < sref.np; j++) xr[j] = sref.sp[j].eff < 0 ? sref.sp[j].null : sref.sp[j].null + sref.sp[j].scale;
        int ok = !resid_x(cal, &sref, xr, f0, 0);
        for (int j = 0; ok && j < sref.np; j++) {
            if (sref.sp[j].eff >= 0) continue;
            double xx[MDL_CAL_MAX_PAR];
            memcpy(xx, xr, sizeof xx);
            xx[j] = sref.sp[j].null + sref.sp[j].prior_sd;
            if (resid_x(cal, &sref, xx, f1, 0)) continue;
            double ss = 0;
            for (size_t i = 0; i < nd; i++) ss += (f1[i] - f0[i]) * (f1[i] - f0[i]);
            if (sqrt(ss) < 1) {
                cal->decl_held[sref.sp[j].key] = 1;
                if (cal->o.verbose) fprintf(stderr, "calibrate: %s not determined by these recordings (a 1-sd "
                                            "change moves the residual by %.2g noise units): held\n",
                                            sref.sp[j].name, sqrt(ss));
            }
        }
        free(f0), free(f1);
        space_build(cal, &s0, NULL, 0);
        for (int j = 0; j < s0.np; j++) x0[j] = s0.sp[j].null;
    }
    /* the declared model with its own parameters refitted: the baseline every effect must beat */
    cal_fitres base;
    int rc = cal_fit(cal, &s0, x0, &base);
    if (rc) return rc;
    if (!base.converged) {
        /* the declared model cannot reach these recordings with its values in their domain (a
         * tachometer reading 1 % fast asks for a negative slip: the rotor resistance walks to
         * 0 and the fit never stops). The point reached is the reference every effect must
         * beat: its cost is an upper bound of the declared model's, and what was still falling
         * is the declared values' walk, which the note names. */
        if (!isfinite(base.chi2))
            return MDL_FAIL(cal->ctx, MDL_E_NOCONV, "calibrate: the refit of the declared parameters went "
                            "non-finite (%s after %d iterations)", gsl_strerror(base.status), base.niter);
        declared_walk_note(&s0, &base, R->declared_note, sizeof R->declared_note);
        if (cal->o.verbose) fprintf(stderr, "calibrate: %s\n", R->declared_note);
    }
    R->bic_declared = base.bic;
    cal_space cur = s0;
    cal_fitres curfit = base;
    int effs[MDL_CAL_MAX_FOUND], neff = 0;
    char group_of[MDL_CAL_MAX_FOUND][160] = {{0}};
    const drive_effect_type *const *ty = drive_effect_types();
    int ntypes = 0;
    while (ty[ntypes]) ntypes++;
    int excluded[CAL_MAX_EFF] = {0}; /* equivalent to an effect already found */
    char noconv[256] = "";
    int ambiguous = 0;
    size_t nd = n_data(cal);
    double *proj = malloc((size_t)CAL_MAX_EFF * nd * sizeof *proj);
    if (!proj) return MDL_FAIL(cal->ctx, MDL_E_NOMEM, "calibrate: out of memory");
    for (int step = 0; step < cal->o.max_effects && step < MDL_CAL_MAX_FOUND; step++) {
        int cand[CAL_MAX_EFF] = {0}, nc = 0; /* = {0}: GCC -O2 sees no bound on nc */
        for (int e = 0; e < ntypes; e++) {
            int in = excluded[e];
            for (int j = 0; j < neff; j++) in |= effs[j] == e;
            /* an effect the machine file declares is part of the declared model */
            for (int j = 0; j < cal->r[0].eff.n; j++) in |= cal->r[0].eff.type[j] == ty[e];
            if (!in) cand[nc++] = e;
        }
        if (!nc) break;
        double ex[CAL_MAX_EFF], xlin[CAL_MAX_EFF][MDL_CAL_MAX_PAR];
        rc = cal_rank(cal, &cur, curfit.x, cand, nc, ex, xlin, proj);
        if (rc) break;
        int ord[CAL_MAX_EFF];
        for (int k = 0; k < nc; k++) ord[k] = k;
        for (int a = 0; a < nc; a++)
            for (int b = a + 1; b < nc; b++)
                if (ex[ord[b]] > ex[ord[a]]) { int t = ord[a]; ord[a] = ord[b]; ord[b] = t; }
        /* identifiability: a candidate that explains the same part of the residual as a better-
         * ranked one is its equivalent on these recordings, reported in its group, not fitted */
        int leader[CAL_MAX_EFF];
        char grp[CAL_MAX_EFF][160];
        for (int q = 0; q < nc; q++) {
            int k = ord[q];
            leader[k] = k;
            grp[k][0] = 0;
            for (int q2 = 0; q2 < q && leader[k] == k; q2++) {
                int l = ord[q2];
                if (leader[l] == l && ex[k] > 0.05 && equivalent(proj + (size_t)l * nd, proj + (size_t)k * nd, nd, 0.05))
                    leader[k] = l, names_append(grp[l], sizeof grp[l], ty[cand[k]]->name);
            }
        }
        double dbic[CAL_MAX_EFF], frac[CAL_MAX_EFF];
        cal_fitres fits[CAL_MAX_EFF];
        for (int k = 0; k < nc; k++) dbic[k] = frac[k] = NAN;
        int best = -1, second = -1, tried = 0;
        for (int q = 0; q < nc && tried < cal->o.n_refit; q++) {
            int k = ord[q];
            if (leader[k] != k) continue;
            tried++;
            int e2[MDL_CAL_MAX_FOUND + 1];
            memcpy(e2, effs, sizeof(int) * (size_t)neff);
            e2[neff] = cand[k];
            cal_space s;
            space_build(cal, &s, e2, neff + 1);
            if (cal->o.verbose) fprintf(stderr, "calibrate: step %d: refit with %s (%d parameters)\n",
                                        step + 1, ty[cand[k]]->name, s.np);
            rc = fit_multistart(cal, &s, &cur, &curfit, xlin[k], &fits[k]);
            if (rc) break;
            /* the sensor with the values its fit drove to their bound held, until none is
             * there (each round holds at least one more; a sensor has a handful) */
            for (int round = 0; round < 6 && fits[k].converged && sensor_at_bound(cal, &s, &fits[k], 1); round++) {
                space_build(cal, &s, e2, neff + 1);
                if (cal->o.verbose)
                    fprintf(stderr, "calibrate: %s: a sensor value at its plausibility bound: held at "
                            "its null, refit with %d parameters\n", ty[cand[k]]->name, s.np);
                rc = s.np > cur.np ? fit_multistart(cal, &s, &cur, &curfit, NULL, &fits[k]) : 0;
                if (rc) break;
                if (s.np <= cur.np) fits[k].converged = 0;
            }
            if (rc) break;
            if (!fits[k].converged) {
                names_append(noconv, sizeof noconv, ty[cand[k]]->name);
                continue;
            }
            if (sensor_at_bound(cal, &s, &fits[k], 0)) {
                if (cal->o.verbose) fprintf(stderr, "calibrate: %s: a sensor value at its plausibility bound, dropped\n",
                                            ty[cand[k]]->name);
                continue;
            }
            dbic[k] = curfit.bic - fits[k].bic;
            frac[k] = excess_removed(&curfit, &fits[k]);
            if (cal->o.verbose) fprintf(stderr, "calibrate: %s: dBIC %.1f, removes %.0f %% of the excess "
                                        "(chi2_data - N = %.1f, 3 sqrt(2N) = %.1f)\n", ty[cand[k]]->name, dbic[k],
                                        100 * frac[k], fits[k].chi2_data - (double)fits[k].N,
                                        3 * sqrt(2.0 * (double)fits[k].N));
            if (best < 0 || dbic[k] > dbic[best]) { second = best; best = k; }
            else if (second < 0 || dbic[k] > dbic[second]) second = k;
        }
        if (rc) break;
        if (step == 0) {
            R->n_cand = nc;
            for (int q = 0; q < nc; q++) {
                int k = ord[q];
                snprintf(R->cand[q].effect, sizeof R->cand[q].effect, "%s", ty[cand[k]]->name);
                R->cand[q].explained = ex[k];
                R->cand[q].dbic = dbic[k];
            }
            for (int q = 0; q < nc; q++) {
                int k = ord[q];
                if (!grp[k][0]) continue;
                char one[200];
                snprintf(one, sizeof one, "%s = %s", ty[cand[k]]->name, grp[k]);
                if (R->groups[0]) strncat(R->groups, "; ", sizeof R->groups - strlen(R->groups) - 1);
                strncat(R->groups, one, sizeof R->groups - strlen(R->groups) - 1);
            }
        }
        if (best < 0 || !(dbic[best] > cal->o.dbic_clear) || !(frac[best] >= cal->o.min_excess_removed)) break;
        /* confounded: the runner-up (of another group) is within dbic_confounded of the winner,
         * or both bring the residual to the noise (chi^2_data within 3 sqrt(2 N) of N): then
         * what tells them apart is the declared values' priors, not the data */
        int both_at_noise = second >= 0 && at_noise(&fits[best]) && at_noise(&fits[second]);
        if (second >= 0 && dbic[second] > cal->o.dbic_clear && frac[second] >= cal->o.min_excess_removed &&
            (dbic[best] - dbic[second] < cal->o.dbic_confounded || both_at_noise) && !ambiguous) {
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
        snprintf(group_of[neff], sizeof group_of[neff], "%s", grp[best]);
        for (int k = 0; k < nc; k++)
            if (leader[k] == best) excluded[cand[k]] = 1;
        effs[neff++] = cand[best];
        space_build(cal, &cur, effs, neff);
        curfit = fits[best];
    }
    free(proj);
    if (rc) return rc;
    /* order found effects by size: chi2 increase when each is switched back to null */
    R->n_found = neff;
    double fbase[MDL_CAL_MAX_PAR];
    memcpy(fbase, curfit.x, sizeof fbase);
    size_t nr = n_resid(cal, &cur);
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
        snprintf(R->found_group[j], sizeof R->found_group[j], "%s", group_of[ord[j]]);
        R->found_size[j] = size[ord[j]];
    }
    R->bic_final = curfit.bic;
    R->dbic = R->bic_declared - R->bic_final;
    R->n_par = cur.np;
    /* the final intervals carry the declared values the fit cannot see (consider_var) */
    double sys_var[MDL_CAL_MAX_PAR] = {0};
    if (curfit.converged) {
        cal_fitres tmp = curfit;
        if (x_covariance(cal, &cur, curfit.x, n_resid(cal, &cur), &tmp, sys_var))
            for (int j = 0; j < cur.np; j++) sys_var[j] = 0;
    }
    for (int j = 0; j < cur.np; j++) {
        mdl_cal_param *p = &R->par[j];
        snprintf(p->name, sizeof p->name, "%s", cur.sp[j].name);
        p->value = curfit.x[j];
        p->sys_err = sqrt(sys_var[j]);
        p->std_err = sqrt(curfit.se[j] * curfit.se[j] + sys_var[j]);
        p->ci_lo = p->value - 1.96 * p->std_err;
        p->ci_hi = p->value + 1.96 * p->std_err;
        for (int k = 0; k < cur.np; k++) R->corr[j][k] = curfit.corr[j][k];
    }
    bounds_note(&cur, &curfit, R->bounds_note, sizeof R->bounds_note);
    /* a found effect with an equivalent on these recordings: the verdict is "ambiguous", the
     * two are named, and the equivalent is fitted in its place once, so that the measurement
     * that would tell them apart can be named */
    for (int j = 0; j < neff && !ambiguous; j++) {
        int k = ord[j];
        if (!group_of[k][0]) continue;
        char first[40];
        snprintf(first, sizeof first, "%.*s", (int)strcspn(group_of[k], ","), group_of[k]);
        int alt = cal_effect_index(first);
        if (alt < 0) continue;
        int eb[MDL_CAL_MAX_FOUND];
        memcpy(eb, effs, sizeof(int) * (size_t)neff);
        eb[k] = alt;
        cal_space sb;
        space_build(cal, &sb, eb, neff);
        cal_fitres fb;
        double xs[MDL_CAL_MAX_PAR];
        start_from(&sb, xs, &cur, curfit.x, NULL, 1);
        if (cal_fit(cal, &sb, xs, &fb) || !fb.converged) continue;
        ambiguous = 1;
        snprintf(R->ambiguous[0], sizeof R->ambiguous[0], "%s", ty[effs[k]]->name);
        snprintf(R->ambiguous[1], sizeof R->ambiguous[1], "%s", first);
        cal_discriminate(cal, &cur, curfit.x, &sb, fb.x, R->discriminator, sizeof R->discriminator);
    }
    cal->final = cur;
    memcpy(cal->xfinal, curfit.x, sizeof cal->xfinal);
    for (int i = 0; i < cal->nrec; i++)
        if (replay(cal, i, &cur, curfit.x, cal->r[i].after, NULL))
            return MDL_FAIL(cal->ctx, MDL_E_NOCONV, "%s: replay of the final model went non-finite",
                            mdl_recording_get_path(cal->r[i].rec));
    fill_channels(cal, 0);
    /* verdict: the residual left is structured when it is not white and clearly above the
     * noise, or when a named form (a rotation order, a dependence on speed, tension or
     * acceleration) explains a sizeable part of it */
    double form_sigma = cal_residual_forms(cal, R->residual_form, sizeof R->residual_form);
    int structured = form_sigma >= cal->o.form_unresolved;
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
        if (R->found_group[j][0]) {
            strncat(list, " (= ", sizeof list - strlen(list) - 1);
            strncat(list, R->found_group[j], sizeof list - strlen(list) - 1);
            strncat(list, " on these recordings)", sizeof list - strlen(list) - 1);
        }
        if (j + 1 < neff) strncat(list, ", ", sizeof list - strlen(list) - 1);
    }
    if (structured) {
        char why[320] = "";
        if (!neff && noconv[0]) snprintf(why, sizeof why, "; the fits of %s did not converge", noconv);
        else if (!neff) snprintf(why, sizeof why, "; no library effect explains it");
        R->verdict = MDL_CAL_UNRESOLVED;
        /* a long effect list can fill the message: it is then cut at its size */
        if (snprintf(R->message, sizeof R->message,
                     "unresolved: the residual stays structured%s%s%s: %s",
                     neff ? " after adding " : "", neff ? list : "", why,
                     R->residual_form[0] ? R->residual_form
                                         : "not white (see the channels' Ljung-Box)") >=
            (int)sizeof R->message)
            R->message[sizeof R->message - 2] = '.';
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
                 "no missing effect found: no candidate beats the declared model by dBIC > %g and "
                 "removes %.0f %% of its residual's excess over the noise",
                 cal->o.dbic_clear, 100 * cal->o.min_excess_removed);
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
