/* The generator of test recordings ("Tests on data with an undeclared effect"):
 * frequency plateaus through the model with effects switched on that the written header does
 * not declare, sampled with clock jitter, plus Gaussian sensor noise and quantisation. By
 * default it integrates the rigid replay model at a 4x finer step than the analysis; with
 * use_drive it runs the belt-resolving drive_ctx (n_nodes belt, CVODE) instead. */
#include <mdl/calibrate.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <drive/drive.h>
#include <mdl/machine.h>
#include <mdl/recording.h>

#include "calibrate/cal_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void mdl_synth_spec_default(mdl_synth_spec *s)
{
    memset(s, 0, sizeof *s);
    snprintf(s->machine, sizeof s->machine, "validation-elevator");
    s->takeup_force_N = NAN;
    static const double st[] = {20, 40, 60, 80, 100, 70, 30};
    s->n_steps = 7;
    memcpy(s->steps_Hz, st, sizeof st);
    s->hold_s = 4;
    s->ramp_Hz_s = 40;
    s->sample_dt_s = 0.02;
    s->jitter_s = 2e-4;
    s->step_dt_s = 2.5e-4;
    s->drive_n_nodes = 100;
    s->drive_rtol = 1e-5;
    int ch[6] = {1, 1, 1, 0, 0, 0};
    double nz[6] = {0.5, 0.002, 0.05, 0.001, 0.01, 2e-5};
    int dec[6] = {1, 4, 2, 4, 3, 6};
    memcpy(s->channels, ch, sizeof ch);
    memcpy(s->noise, nz, sizeof nz);
    memcpy(s->decimals, dec, sizeof dec);
    s->seed = 1;
}

int mdl_synth_add_effect(mdl_ctx *ctx, mdl_synth_spec *s, const char *name, const char *kv)
{
    const drive_effect_type *t = drive_effect_type_find(name);
    if (!t) {
        char list[512] = "";
        const drive_effect_type *const *ty = drive_effect_types();
        for (int e = 0; ty[e]; e++) {
            strncat(list, ty[e]->name, sizeof list - strlen(list) - 3);
            if (ty[e + 1]) strcat(list, ", ");
        }
        return MDL_FAIL(ctx, MDL_E_INPUT, "synth: unknown effect '%s' (known: %s)", name, list);
    }
    if (s->n_eff >= MDL_SYNTH_MAX_EFF)
        return MDL_FAIL(ctx, MDL_E_INPUT, "synth: at most %d effects", MDL_SYNTH_MAX_EFF);
    int e = s->n_eff;
    snprintf(s->eff_name[e], sizeof s->eff_name[e], "%s", name);
    s->eff_n_kv[e] = 0;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", kv ? kv : "");
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        char *eq = strchr(tok, '=');
        if (!eq) return MDL_FAIL(ctx, MDL_E_INPUT, "synth: effect %s: '%s' is not key=value", name, tok);
        *eq = 0;
        int k = -1;
        for (int j = 0; j < t->n_params; j++)
            if (!strcmp(t->params[j].key, tok)) k = j;
        if (k < 0) return MDL_FAIL(ctx, MDL_E_INPUT, "synth: effect %s has no parameter '%s'", name, tok);
        char *end;
        double v = strtod(eq + 1, &end);
        if (end == eq + 1 || *end || !(v >= t->params[k].min && v <= t->params[k].max))
            return MDL_FAIL(ctx, MDL_E_INPUT, "synth: effect %s: %s = '%s': want a number in [%g, %g]",
                            name, tok, eq + 1, t->params[k].min, t->params[k].max);
        if (s->eff_n_kv[e] >= 6) return MDL_FAIL(ctx, MDL_E_INPUT, "synth: effect %s: too many keys", name);
        int q = s->eff_n_kv[e]++;
        snprintf(s->eff_key[e][q], sizeof s->eff_key[e][q], "%s", tok);
        s->eff_val[e][q] = v;
    }
    s->n_eff++;
    return MDL_OK;
}

/* Plateaus joined by ramps at ramp_Hz_s: each ramp starts at the plateau boundary and eats
 * into the next plateau. */
double mdl_synth_frequency_at(const mdl_synth_spec *s, double t)
{
    int k = (int)floor(t / s->hold_s);
    if (k < 0) return s->steps_Hz[0];
    if (k >= s->n_steps) return s->steps_Hz[s->n_steps - 1];
    double f1 = s->steps_Hz[k];
    if (k == 0) return f1;
    double f0 = s->steps_Hz[k - 1], tau = t - k * s->hold_s, dur = fabs(f1 - f0) / s->ramp_Hz_s;
    if (tau >= dur) return f1;
    return f0 + (f1 - f0) * tau / dur;
}

size_t mdl_synth_schedule(const mdl_synth_spec *s, double *st, double *sf)
{
    size_t ns = 0;
    st[ns] = 0, sf[ns++] = s->steps_Hz[0];
    for (int k = 1; k < s->n_steps; k++) {
        double t0 = k * s->hold_s, dur = fabs(s->steps_Hz[k] - s->steps_Hz[k - 1]) / s->ramp_Hz_s;
        st[ns] = t0, sf[ns++] = s->steps_Hz[k - 1];
        st[ns] = t0 + dur, sf[ns++] = s->steps_Hz[k];
    }
    return ns;
}

/* Sensor noise and quantisation on the true series y (NCH rows, channels of s), then the file:
 * header (machine, filling, the take-up override, a note that never names a hidden effect) and
 * the columns time, frequency, feed (if given) and the channels. y is modified. */
static int write_noisy(mdl_ctx *ctx, const mdl_synth_spec *s, const char *filling, size_t n, const double *t,
                       const double *f, const double *feed, const double *const *yin, gsl_rng *rng,
                       const char *path)
{
    double **y = (double **)yin;
    for (int c = 0; c < NCH; c++) {
        if (!s->channels[c]) continue;
        for (size_t i = 0; i < n; i++) y[c][i] += gsl_ran_gaussian(rng, s->noise[c]);
    }
    mdl_recording_header h;
    memset(&h, 0, sizeof h);
    snprintf(h.machine, sizeof h.machine, "%s", s->machine);
    snprintf(h.filling, sizeof h.filling, "%s", filling);
    if (!isnan(s->takeup_force_N)) {
        snprintf(h.override_key[0], sizeof h.override_key[0], "takeup_force_N");
        h.override_value[0] = s->takeup_force_N;
        h.n_overrides = 1;
    }
    for (int k = 0; k < s->n_overrides && h.n_overrides < MDL_REC_MAX_OVERRIDES; k++) {
        snprintf(h.override_key[h.n_overrides], sizeof h.override_key[0], "%s", s->override_key[k]);
        h.override_value[h.n_overrides++] = s->override_value[k];
    }
    /* the note never names the hidden effect: the analysis must find it */
    if (s->note[0]) snprintf(h.note, sizeof h.note, "%s", s->note);
    else snprintf(h.note, sizeof h.note, "synthetic commissioning run (elevsim synth, seed %lu)", s->seed);
    const char *names[2 + NCH + 1];
    const double *cols[2 + NCH + 1];
    int dig[2 + NCH + 1], nc = 0;
    names[nc] = "time_s", cols[nc] = t, dig[nc++] = 4;
    names[nc] = "vfd_frequency_Hz", cols[nc] = f, dig[nc++] = 2;
    if (feed) names[nc] = "feed_rate_kg_s", cols[nc] = feed, dig[nc++] = 4;
    for (int c = 0; c < NCH; c++)
        if (s->channels[c]) names[nc] = cal_channel_names[c], cols[nc] = y[c], dig[nc++] = s->decimals[c];
    return mdl_recording_write(ctx, path, &h, nc, names, n, cols, dig);
}

int mdl_synth_write_series(mdl_ctx *ctx, const mdl_synth_spec *s, const char *filling, size_t n,
                           const double *t_s, const double *f_Hz, const double *feed_kg_s,
                           const double *const y[6], const char *path)
{
    if (n < 2) return MDL_FAIL(ctx, MDL_E_INPUT, "synth: need two samples or more");
    double *yy[NCH] = {0};
    int ok = 1;
    for (int c = 0; c < NCH; c++) {
        if (!s->channels[c]) continue;
        if (!y[c]) return MDL_FAIL(ctx, MDL_E_INPUT, "synth: channel %s requested but not given", cal_channel_names[c]);
        ok &= (yy[c] = malloc(n * sizeof(double))) != NULL;
        if (yy[c]) memcpy(yy[c], y[c], n * sizeof(double));
    }
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    int rc;
    if (!ok || !rng) rc = MDL_FAIL(ctx, MDL_E_NOMEM, "synth: out of memory");
    else {
        gsl_rng_set(rng, s->seed);
        rc = write_noisy(ctx, s, filling ? filling : "none", n, t_s, f_Hz, feed_kg_s, (const double *const *)yy, rng,
                         path);
    }
    for (int c = 0; c < NCH; c++) free(yy[c]);
    if (rng) gsl_rng_free(rng);
    return rc;
}

int mdl_synth_write(mdl_ctx *ctx, const mdl_synth_spec *s, const char *path)
{
    if (s->n_steps < 1 || !(s->hold_s > 0) || !(s->sample_dt_s > 0) || !(s->step_dt_s > 0))
        return MDL_FAIL(ctx, MDL_E_INPUT, "synth: need steps, hold_s, sample_dt_s, step_dt_s > 0");
    char mpath[4096];
    drive_params p;
    int rc = mdl_machine_path(ctx, s->machine, mpath, sizeof mpath);
    mdl_machine_effects declared;
    if (!rc) rc = mdl_machine_load(ctx, mpath, &p);
    if (!rc) rc = mdl_machine_load_effects(ctx, mpath, &declared);
    if (!rc && !isnan(s->takeup_force_N)) rc = mdl_machine_override(ctx, &p, "takeup_force_N", s->takeup_force_N, "synth");
    if (rc) return rc;
    double T = s->n_steps * s->hold_s;
    size_t n = (size_t)floor(T / s->sample_dt_s + 1e-9);
    double *t = malloc(n * sizeof *t), *ts = malloc(n * sizeof *ts), *f = malloc(n * sizeof *f);
    double *feed = malloc(n * sizeof *feed), *y[NCH] = {0};
    int ok = t && ts && f && feed;
    for (int c = 0; c < NCH; c++) ok &= (y[c] = malloc(n * sizeof(double))) != NULL;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!ok || !rng) {
        rc = MDL_FAIL(ctx, MDL_E_NOMEM, "synth: out of memory");
        goto out;
    }
    gsl_rng_set(rng, s->seed);
    for (size_t i = 0; i < n; i++) {
        t[i] = i * s->sample_dt_s;
        /* the true instant of sample i; the first stays at 0 so the run starts with the file */
        ts[i] = t[i] + (i ? gsl_ran_gaussian(rng, s->jitter_s) : 0);
        if (i && ts[i] <= ts[i - 1]) ts[i] = ts[i - 1] + 1e-6;
        f[i] = mdl_synth_frequency_at(s, t[i]);
        feed[i] = s->feed_kg_s;
    }
    if (!s->use_drive) {
        cal_qs_model m;
        cal_qs_model_init(&m, &p, s->step_dt_s);
        m.ripple_N_m = s->ripple_N_m;
        cal_qs_model_set_effects(&m, &declared);
        for (int e = 0; e < s->n_eff; e++) {
            int k = cal_effect_index(s->eff_name[e]);
            const drive_effect_type *ty = drive_effect_types()[k];
            m.eff_on[k] = 1;
            for (int q = 0; q < s->eff_n_kv[e]; q++)
                for (int j = 0; j < ty->n_params; j++)
                    if (!strcmp(ty->params[j].key, s->eff_key[e][q])) m.eff_par[k][j] = s->eff_val[e][q];
        }
        /* the input as the generator sees it: the commanded ramp at the fine step */
        size_t nf = (size_t)ceil(T / s->step_dt_s) + 2;
        double *tf = malloc(nf * sizeof *tf), *ff = malloc(nf * sizeof *ff), *qf = malloc(nf * sizeof *qf);
        if (!tf || !ff || !qf) {
            free(tf), free(ff), free(qf);
            rc = MDL_FAIL(ctx, MDL_E_NOMEM, "synth: out of memory");
            goto out;
        }
        for (size_t i = 0; i < nf; i++) {
            tf[i] = i * s->step_dt_s;
            ff[i] = mdl_synth_frequency_at(s, tf[i]);
            qf[i] = s->feed_kg_s;
        }
        cal_qs_inputs in = {nf, tf, ff, qf, NULL, NULL};
        cal_qs_outputs o;
        for (int c = 0; c < NCH; c++) o.y[c] = y[c];
        for (int k = 0; k < NST; k++) o.st[k] = NULL;
        int r = cal_qs_replay(&m, &in, ts, n, &o);
        free(tf), free(ff), free(qf);
        if (r) {
            rc = MDL_FAIL(ctx, MDL_E_NOCONV, "synth: the model went non-finite");
            goto out;
        }
    } else {
        /* the belt-resolving drive train */
        p.n_nodes = s->drive_n_nodes;
        p.rtol = s->drive_rtol;
        drive_ctx *d = NULL;
        int dr = drive_ctx_create(&p, &d);
        double st[MDL_SYNTH_MAX_SCHEDULE], sf[MDL_SYNTH_MAX_SCHEDULE];
        const size_t ns = mdl_synth_schedule(s, st, sf);
        if (!dr) dr = drive_set_schedule(d, ns, st, sf);
        if (!dr && mdl_machine_effects_apply(ctx, &declared, d)) {
            drive_ctx_free(&d);
            rc = MDL_E_INPUT;
            goto out;
        }
        for (int e = 0; !dr && e < s->n_eff; e++) {
            dr = drive_set_effect(d, s->eff_name[e], 1);
            for (int q = 0; !dr && q < s->eff_n_kv[e]; q++)
                dr = drive_set_effect_param(d, s->eff_name[e], s->eff_key[e][q], s->eff_val[e][q]);
        }
        if (!dr) dr = drive_set_initial_speed(d, p.drum_radius_m * 2 * M_PI * s->steps_Hz[0] /
                                                     (0.5 * p.motor_poles) / p.gear_ratio);
        if (!dr && s->feed_kg_s > 0)
            dr = drive_set_head_load(d, p.gravity_m_s2 * p.head_height_m * s->feed_kg_s /
                                            (2 * M_PI * s->steps_Hz[0] / (0.5 * p.motor_poles) / p.gear_ratio));
        if (!dr) dr = drive_ctx_init(d);
        /* settle 2 s at the first frequency is not possible before t = 0 in the drive's clock:
         * the drive starts in steady running (drive_set_initial_speed) */
        for (size_t i = 0; !dr && i < n; i++) {
            if (ts[i] > drive_get_time(d)) dr = drive_advance_to(d, ts[i]);
            drive_outputs o;
            if (!dr) dr = drive_get_outputs(d, &o);
            if (dr) break;
            y[CH_POWER][i] = o.power_meas_W;
            y[CH_CURRENT][i] = o.current_meas_A;
            y[CH_SPEED][i] = o.drum_speed_meas_rpm;
            y[CH_BELT][i] = o.belt_speed_m_s;
            y[CH_TORQUE][i] = o.head_shaft_torque_N_m;
            y[CH_TAKEUP][i] = o.takeup_travel_m;
        }
        if (dr) {
            rc = MDL_FAIL(ctx, MDL_E_NOCONV, "synth: drive: %s", d ? drive_ctx_errmsg(d) : "out of memory");
            drive_ctx_free(&d);
            goto out;
        }
        drive_ctx_free(&d);
    }
    rc = write_noisy(ctx, s, s->filling[0] ? s->filling : "none", n, t, f, s->feed_kg_s > 0 ? feed : NULL, (const double *const *)y, rng, path);
out:
    free(t), free(ts), free(f), free(feed);
    for (int c = 0; c < NCH; c++) free(y[c]);
    if (rng) gsl_rng_free(rng);
    return rc;
}
