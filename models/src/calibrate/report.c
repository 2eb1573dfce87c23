/* Reports of the measurement loop: JSON (docs/calibrate.md), Markdown, and the machine file
 * with the chosen effects added. */
#include "atomic_file.h"
#include "cal_priv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cal_stats.h"

/* Outputs are written atomically: into "<path>.tmp", renamed over path once complete, so a
 * reader never sees a half-written report (and an old one survives a failed write). */
static FILE *open_tmp(const char *path, char *tmp, size_t len)
{
    if ((size_t)snprintf(tmp, len, "%s.tmp", path) >= len) return NULL;
    return fopen(tmp, "w");
}

static int close_tmp(mdl_ctx *ctx, FILE *f, const char *tmp, const char *path)
{
    int bad = ferror(f);
    if (fclose(f) || bad || atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        return MDL_FAIL(ctx, MDL_E_IO, "%s: write failed", path);
    }
    return MDL_OK;
}

static const char *verdict_name(mdl_cal_verdict v)
{
    switch (v) {
    case MDL_CAL_FOUND: return "found";
    case MDL_CAL_AMBIGUOUS: return "ambiguous";
    case MDL_CAL_UNRESOLVED: return "unresolved";
    default: return "none";
    }
}

/* JSON string with escapes (RFC 8259 sec. 7). */
static void jstr(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
        else if (c == '\n') fputs("\\n", f);
        else if (c < 0x20) fprintf(f, "\\u%04x", c);
        else fputc(c, f);
    }
    fputc('"', f);
}

/* JSON number; NaN and infinities have no JSON form and are written as null. */
static void jnum(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.9g", v);
    else fputs("null", f);
}

/* Mean residual of a channel binned against the converter frequency (10 Hz bins, 0-110 Hz). */
static void bins(const cal_rec *r, int c, int after, double *mean, int *cnt)
{
    for (int b = 0; b < 11; b++) mean[b] = 0, cnt[b] = 0;
    for (size_t j = 0; j < r->n; j++) {
        double f = r->in.f_Hz[j], e = r->y[c][j] - (after ? r->after[c][j] : r->before[c][j]);
        if (isnan(f) || isnan(e)) continue;
        int b = (int)floor(f / 10);
        if (b < 0 || b > 10) continue;
        mean[b] += e;
        cnt[b]++;
    }
    for (int b = 0; b < 11; b++)
        if (cnt[b]) mean[b] /= cnt[b];
}

static int chan_of(const char *name)
{
    for (int c = 0; c < NCH; c++)
        if (!strcmp(cal_channel_names[c], name)) return c;
    return -1;
}

int mdl_cal_write_json(const mdl_cal *cal, const char *path)
{
    const mdl_cal_result *R = &cal->res;
    char tmp[4200];
    FILE *f = open_tmp(path, tmp, sizeof tmp);
    if (!f) return MDL_FAIL(cal->ctx, MDL_E_IO, "%s: cannot write", path);
    fprintf(f, "{\n  \"format\": \"elevsim-calibrate v1\",\n  \"machine\": ");
    jstr(f, cal->machine_path);
    fprintf(f, ",\n  \"replay_model\": \"rigid-belt declared drive train (qs_model)%s\",\n  \"recordings\": [",
            cal->r[0].torque_input ? ", recorded head-shaft torque as the known load" : "");
    for (int i = 0; i < cal->nrec; i++) {
        fprintf(f, "%s\n    {\"path\": ", i ? "," : "");
        jstr(f, mdl_recording_get_path(cal->r[i].rec));
        fprintf(f, ", \"rows\": %zu, \"used_for_fit\": %s, \"load\": \"%s\"}", cal->r[i].n,
                cal->r[i].fit ? "true" : "false", cal->r[i].torque_input ? "recorded shaft_torque_Nm" : "model");
    }
    fprintf(f, "\n  ],\n  \"verdict\": \"%s\",\n  \"message\": ", verdict_name(R->verdict));
    jstr(f, R->message);
    fprintf(f, ",\n  \"found\": [");
    for (int j = 0; j < R->n_found; j++) {
        fprintf(f, "%s{\"effect\": ", j ? ", " : "");
        jstr(f, R->found[j]);
        fprintf(f, ", \"size_chi2\": ");
        jnum(f, R->found_size[j]);
        fprintf(f, ", \"equivalent\": ");
        jstr(f, R->found_group[j]);
        fputc('}', f);
    }
    fprintf(f, "],\n  \"groups\": ");
    jstr(f, R->groups);
    fprintf(f, ",\n  \"residual_form\": ");
    jstr(f, R->residual_form);
    fprintf(f, ",\n  \"bounds_note\": ");
    jstr(f, R->bounds_note);
    fprintf(f, ",\n  \"declared_note\": ");
    jstr(f, R->declared_note);
    fprintf(f, ",\n  \"ambiguous\": ");
    if (R->ambiguous[0][0]) {
        fprintf(f, "{\"candidates\": [");
        jstr(f, R->ambiguous[0]);
        fprintf(f, ", ");
        jstr(f, R->ambiguous[1]);
        fprintf(f, "], \"discriminator\": ");
        jstr(f, R->discriminator);
        fputc('}', f);
    } else fputs("null", f);
    fprintf(f, ",\n  \"bic_declared\": ");
    jnum(f, R->bic_declared);
    fprintf(f, ",\n  \"bic_final\": ");
    jnum(f, R->bic_final);
    fprintf(f, ",\n  \"delta_bic\": ");
    jnum(f, R->dbic);
    fprintf(f, ",\n  \"residual_white\": %s,\n  \"candidates\": [", R->white_after ? "true" : "false");
    for (int q = 0; q < R->n_cand; q++) {
        fprintf(f, "%s\n    {\"effect\": ", q ? "," : "");
        jstr(f, R->cand[q].effect);
        fprintf(f, ", \"explained\": ");
        jnum(f, R->cand[q].explained);
        fprintf(f, ", \"delta_bic\": ");
        jnum(f, R->cand[q].dbic);
        fputc('}', f);
    }
    fprintf(f, "\n  ],\n  \"parameters\": [");
    for (int j = 0; j < R->n_par; j++) {
        fprintf(f, "%s\n    {\"name\": ", j ? "," : "");
        jstr(f, R->par[j].name);
        fprintf(f, ", \"value\": ");
        jnum(f, R->par[j].value);
        fprintf(f, ", \"std_err\": ");
        jnum(f, R->par[j].std_err);
        fprintf(f, ", \"systematic_err\": ");
        jnum(f, R->par[j].sys_err);
        fprintf(f, ", \"ci95\": [");
        jnum(f, R->par[j].ci_lo);
        fprintf(f, ", ");
        jnum(f, R->par[j].ci_hi);
        fprintf(f, "]}");
    }
    fprintf(f, "\n  ],\n  \"correlation\": [");
    for (int a = 0; a < R->n_par; a++) {
        fprintf(f, "%s\n    [", a ? "," : "");
        for (int b = 0; b < R->n_par; b++) {
            if (b) fprintf(f, ", ");
            jnum(f, R->corr[a][b]);
        }
        fputc(']', f);
    }
    fprintf(f, "\n  ],\n  \"channels\": [");
    for (int k = 0; k < R->n_chan; k++) {
        const mdl_cal_channel *ch = &R->chan[k];
        const cal_rec *r = &cal->r[R->chan_rec[k]];
        fprintf(f, "%s\n    {\"recording\": %d, \"channel\": ", k ? "," : "", R->chan_rec[k]);
        jstr(f, ch->channel);
        fprintf(f, ", \"used_for_fit\": %s, \"samples\": %zu, \"noise\": ", ch->used_for_fit ? "true" : "false", ch->n);
        jnum(f, ch->noise);
        const char *nm[] = {"rmse", "nrmse", "fit_pct", "bias", "ljung_box_p"};
        double bv[] = {ch->rmse, ch->nrmse, ch->fit_pct, ch->bias, ch->lb_p_before};
        double av[] = {ch->rmse_after, ch->nrmse_after, ch->fit_pct_after, ch->bias_after, ch->lb_p_after};
        fprintf(f, ", \"fit_pct_noise_floor\": ");
        jnum(f, ch->fit_pct_floor);
        fprintf(f, ",\n     \"before\": {");
        for (int q = 0; q < 5; q++) {
            fprintf(f, "%s\"%s\": ", q ? ", " : "", nm[q]);
            jnum(f, bv[q]);
        }
        fprintf(f, "},\n     \"after\": {");
        for (int q = 0; q < 5; q++) {
            fprintf(f, "%s\"%s\": ", q ? ", " : "", nm[q]);
            jnum(f, av[q]);
        }
        fprintf(f, "},\n     \"binned_by_frequency_Hz\": [");
        int c = chan_of(ch->channel);
        double mb[11], ma[11];
        int nb[11];
        bins(r, c, 0, mb, nb);
        bins(r, c, 1, ma, nb);
        int first = 1;
        for (int b = 0; b < 11; b++) {
            if (!nb[b]) continue;
            fprintf(f, "%s{\"from\": %d, \"to\": %d, \"n\": %d, \"mean_before\": ", first ? "" : ", ",
                    10 * b, 10 * b + 10, nb[b]);
            jnum(f, mb[b]);
            fprintf(f, ", \"mean_after\": ");
            jnum(f, ma[b]);
            fputc('}', f);
            first = 0;
        }
        fprintf(f, "],\n     \"ccf_max_abs_before\": {");
        /* largest |cross-correlation| within +-20 samples of the declared-model residual with
         * each model state and input */
        double *e = malloc(r->n * sizeof *e), ccf[39];
        for (int s = 0; s < NST && e; s++) {
            for (size_t j = 0; j < r->n; j++) e[j] = r->y[c][j] - r->before[c][j];
            cal_ccf(e, r->st[s], r->n, 20, ccf);
            double m = 0;
            for (int q = 0; q < 39; q++) m = fmax(m, fabs(ccf[q]));
            fprintf(f, "%s\"%s\": ", s ? ", " : "", cal_state_names[s]);
            jnum(f, m);
        }
        free(e);
        fprintf(f, "}}");
    }
    fprintf(f, "\n  ],\n  \"replays\": %ld\n}\n", cal->n_replays);
    return close_tmp(cal->ctx, f, tmp, path);
}

int mdl_cal_write_markdown(const mdl_cal *cal, const char *path, int n_png, const char *const *png)
{
    const mdl_cal_result *R = &cal->res;
    char tmp[4200];
    FILE *f = open_tmp(path, tmp, sizeof tmp);
    if (!f) return MDL_FAIL(cal->ctx, MDL_E_IO, "%s: cannot write", path);
    fprintf(f, "# elevsim calibrate\n\nMachine: `%s`\n\n", cal->machine_path);
    fprintf(f, "**Verdict: %s** - %s\n\n", verdict_name(R->verdict), R->message);
    if (R->residual_form[0]) fprintf(f, "What is left: %s.\n\n", R->residual_form);
    if (R->groups[0]) fprintf(f, "Equivalent on these recordings (not told apart, never fitted together): %s.\n\n", R->groups);
    if (R->bounds_note[0]) fprintf(f, "At a bound: %s.\n\n", R->bounds_note);
    if (R->declared_note[0]) fprintf(f, "Declared model: %s.\n\n", R->declared_note);
    fprintf(f, "Recordings:\n\n");
    for (int i = 0; i < cal->nrec; i++)
        fprintf(f, "- `%s` (%zu rows)%s\n", mdl_recording_get_path(cal->r[i].rec), cal->r[i].n,
                cal->r[i].fit ? "" : " - cross-check only, not used in the fit");
    fprintf(f, "\nBIC declared (own parameters refitted) %.1f, final %.1f, dBIC %.1f. Residual white "
               "after the fix (Ljung-Box, p >= %g on every fitted channel): %s.\n\n",
            R->bic_declared, R->bic_final, R->dbic, cal->o.lb_alpha, R->white_after ? "yes" : "no");
    fprintf(f, "## Candidates (first step)\n\n| effect | explained (declared sensitivities projected out) | dBIC |\n|---|---|---|\n");
    for (int q = 0; q < R->n_cand; q++)
        fprintf(f, "| %s | %.3f | %s%.1f |\n", R->cand[q].effect, R->cand[q].explained,
                isnan(R->cand[q].dbic) ? "not refitted " : "", isnan(R->cand[q].dbic) ? 0.0 : R->cand[q].dbic);
    fprintf(f, "\n## Parameters (95 %% confidence intervals)\n\n| parameter | value | 95 %% CI |\n|---|---|---|\n");
    for (int j = 0; j < R->n_par; j++)
        fprintf(f, "| %s | %.6g | [%.6g, %.6g] |\n", R->par[j].name, R->par[j].value, R->par[j].ci_lo,
                R->par[j].ci_hi);
    fprintf(f, "\nCorrelations:\n\n|");
    for (int j = 0; j < R->n_par; j++) fprintf(f, " %d |", j + 1);
    fprintf(f, "\n|");
    for (int j = 0; j < R->n_par; j++) fprintf(f, "---|");
    for (int a = 0; a < R->n_par; a++) {
        fprintf(f, "\n|");
        for (int b = 0; b < R->n_par; b++) fprintf(f, " %.2f |", R->corr[a][b]);
    }
    fprintf(f, "\n\n## Error per channel, before -> after\n\n| rec | channel | noise | RMSE | fit %% | bias | "
               "fit %% floor | LB p | fitted |\n|---|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < R->n_chan; k++) {
        const mdl_cal_channel *c = &R->chan[k];
        fprintf(f, "| %d | %s | %.3g | %.4g -> %.4g | %.2f -> %.2f | %.3g -> %.3g | %.2f | %.2g -> %.2g | %s |\n",
                R->chan_rec[k], c->channel, c->noise, c->rmse, c->rmse_after, c->fit_pct, c->fit_pct_after,
                c->bias, c->bias_after, c->fit_pct_floor, c->lb_p_before, c->lb_p_after,
                c->used_for_fit ? "yes" : "cross-check");
    }
    if (n_png > 0) {
        fprintf(f, "\n## Plots\n\n");
        for (int k = 0; k < n_png; k++) fprintf(f, "![%s](%s)\n\n", png[k], png[k]);
    }
    return close_tmp(cal->ctx, f, tmp, path);
}

/* A top-level key line (`effects:`): no indentation, not a comment. */
static int top_key(const char *line, const char *key)
{
    size_t n = strlen(key);
    return !strncmp(line, key, n) && line[n] == ':';
}

static void write_effect(FILE *f, const drive_effect_type *t, const double *par, const mdl_cal_result *R)
{
    fprintf(f, "  %s:\n", t->name);
    for (int k = 0; k < t->n_params; k++) {
        char nm[96];
        snprintf(nm, sizeof nm, "%s.%s", t->name, t->params[k].key);
        int q = -1;
        for (int j = 0; R && j < R->n_par; j++)
            if (!strcmp(R->par[j].name, nm)) q = j;
        /* 10 significant digits: the file reads back to the fitted value within 1e-9. A fit a
         * hair outside the type's range (a friction of -1e-4 whose interval holds 0: the fit is
         * unconstrained, calibrate.c keeps it only if its 95 % interval meets the range) is
         * written at the bound, which the reader accepts, and the comment says so. */
        const drive_effect_param *pp = &t->params[k];
        if (q >= 0) {
            double v = R->par[q].value, w = fmin(fmax(v, pp->min), pp->max);
            if (w != v)
                fprintf(f, "    %s: %.10g   # fitted %.6g, at the range bound; 95 %% CI [%.4g, %.4g]\n",
                        pp->key, w, v, R->par[q].ci_lo, R->par[q].ci_hi);
            else
                fprintf(f, "    %s: %.10g   # fitted, 95 %% CI [%.4g, %.4g]\n", pp->key, v,
                        R->par[q].ci_lo, R->par[q].ci_hi);
        }
        else
            fprintf(f, "    %s: %.10g\n", t->params[k].key, par[k]);
    }
}

int mdl_cal_write_machine(const mdl_cal *cal, const char *path)
{
    FILE *in = fopen(cal->machine_path, "r");
    if (!in) return MDL_FAIL(cal->ctx, MDL_E_IO, "%s: cannot read", cal->machine_path);
    char tmp[4200];
    FILE *f = open_tmp(path, tmp, sizeof tmp);
    if (!f) {
        fclose(in);
        return MDL_FAIL(cal->ctx, MDL_E_IO, "%s: cannot write", path);
    }
    const mdl_cal_result *R = &cal->res;
    /* refitted declared values replace the file's (the keys are unique in a machine file) */

    char line[1024];
    int in_effects = 0;
    while (fgets(line, sizeof line, in)) {
        /* the file's own effects block is rewritten below (declared + found) */
        if (top_key(line, "effects")) {
            in_effects = 1;
            continue;
        }
        if (in_effects) {
            if (line[0] == ' ' || line[0] == '\t' || line[0] == '\n' || line[0] == '#') continue;
            in_effects = 0;
        }
        char *k = line;
        while (*k == ' ') k++;
        int done = 0;
        for (int d = 0; d < cal_n_declared() && !done; d++) {
            const char *key = cal_declared_file_key(d);
            if (!key || strncmp(k, key, strlen(key))) continue;
            for (int j = 0; j < R->n_par; j++)
                if (!strcmp(R->par[j].name, cal_declared_name(d))) {
                    fprintf(f, "%.*s%s %.10g  # refitted by elevsim calibrate (95 %% CI [%.4g, %.4g])\n",
                            (int)(k - line), line, key, R->par[j].value, R->par[j].ci_lo,
                            R->par[j].ci_hi);
                    done = 1;
                }
        }
        if (!done) fputs(line, f);
    }
    fclose(in);
    fprintf(f, "# elevsim calibrate: %s\n", R->message);
    const mdl_machine_effects *de = &cal->r[0].eff;
    if (de->n || R->n_found) {
        /* read by the machine reader (docs/machine-format.md, effects:); `elevsim drive` applies
         * them, as any user of mdl_machine_load_effects + mdl_machine_effects_apply */
        fprintf(f, "effects:\n");
        if (de->n) fprintf(f, "  # declared in %s\n", cal->machine_path);
        for (int j = 0; j < de->n; j++) write_effect(f, de->type[j], de->par[j], NULL);
        const drive_effect_type *const *ty = drive_effect_types();
        if (R->n_found) fprintf(f, "  # found by elevsim calibrate, in order of size\n");
        for (int j = 0; j < R->n_found; j++) {
            const drive_effect_type *t = ty[cal_effect_index(R->found[j])];
            double def[DRIVE_EFFECT_MAX_PARAMS];
            for (int k = 0; k < t->n_params; k++) def[k] = t->params[k].def;
            write_effect(f, t, def, R);
        }
    }
    return close_tmp(cal->ctx, f, tmp, path);
}
