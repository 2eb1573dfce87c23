/* The `effects:` section of machine files (models/src/machine.c, docs/machine-format.md) and the
 * fitted machine file that `elevsim calibrate` writes (mdl_cal_write_machine).
 *
 * usage: t_... errors | roundtrip
 *   errors     bad effects sections are refused naming file:line and the key (unknown effect,
 *              unknown parameter, wrong unit suffix, dimensionless key given a unit, value out of
 *              range, not a number, not a map); a good section loads (given keys set, the others
 *              at the type's defaults) and reaches a drive_ctx through mdl_machine_effects_apply.
 *   roundtrip  three synthetic recordings (take-up 120/200/300 N) with a bearing friction the
 *              header does not declare are calibrated; the fitted machine file is written, read
 *              back (same declared refits and effect parameters within 1e-9: 10 significant
 *              digits written), and the belt-resolving drive train run on the recordings' input
 *              with the fitted file reproduces the recorded power, current and speed better than
 *              with the declared file (RMSE figures printed; power RMSE at most 0.7 of the
 *              declared file's at every take-up force, within 1.5x the noise level at 120 N). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <drive/drive.h>
#include <mdl/calibrate.h>
#include <mdl/machine.h>
#include <mdl/recording.h>

#include "check.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The shipped machine file with `extra` appended into path; returns the line number of the
 * first appended line. */
static int write_machine(mdl_ctx *ctx, const char *path, const char *extra)
{
    char src[4096];
    if (mdl_machine_path(ctx, "validation-elevator", src, sizeof src)) return -1;
    FILE *in = fopen(src, "r"), *out = fopen(path, "w");
    if (!in || !out) return -1;
    int lines = 0, c;
    while ((c = fgetc(in)) != EOF) {
        fputc(c, out);
        lines += c == '\n';
    }
    fputs(extra, out);
    fclose(in);
    fclose(out);
    return lines + 1;
}

static void expect_error(mdl_ctx *ctx, const char *extra, int line_off, const char *sub, const char *what)
{
    const char *path = "me_bad.yaml";
    int l0 = write_machine(ctx, path, extra);
    drive_params p;
    int rc = mdl_machine_load(ctx, path, &p);
    char w[300], where[64];
    snprintf(w, sizeof w, "%s: refused", what);
    EXPECT_CODE(rc, MDL_E_INPUT, w);
    printf("     message: %s\n", mdl_ctx_errmsg(ctx));
    snprintf(where, sizeof where, "%s:%d:", path, l0 + line_off);
    snprintf(w, sizeof w, "%s: names file:line", what);
    EXPECT_HAS(mdl_ctx_errmsg(ctx), where, w);
    snprintf(w, sizeof w, "%s: says why", what);
    EXPECT_HAS(mdl_ctx_errmsg(ctx), sub, w);
}

static int run_errors(mdl_ctx *ctx)
{
    expect_error(ctx, "effects:\n  no_such_effect: {}\n", 1, "effects.no_such_effect: unknown effect (known: bearing_friction",
                 "unknown effect");
    expect_error(ctx, "effects:\n  bearing_friction:\n    friction_coefficient: 0.02\n    foo: 1\n", 3,
                 "effects.bearing_friction: unknown parameter 'foo' (known: friction_coefficient, bore_diameter_m, viscous_N_m_s)",
                 "unknown parameter");
    expect_error(ctx, "effects:\n  bearing_friction:\n    viscous_N_m: 0.005\n", 2,
                 "effects.bearing_friction.viscous_N_m: wrong unit: the key is viscous_N_m_s", "wrong unit suffix");
    expect_error(ctx, "effects:\n  drum_bending: {tension_coefficient_N: 0.004}\n", 1,
                 "wrong unit: the key is tension_coefficient (dimensionless", "unit on a dimensionless key");
    expect_error(ctx, "effects:\n  bearing_friction: {friction_coefficient: 0.5}\n", 1,
                 "effects.bearing_friction.friction_coefficient = 0.5: must be in [0, 0.1]", "value out of range");
    expect_error(ctx, "effects:\n  air_drag: {drag_coefficient: big}\n", 1, "effects.air_drag.drag_coefficient",
                 "not a number");
    expect_error(ctx, "effects: [bearing_friction]\n", 0, "effects: must be a map", "section not a map");
    expect_error(ctx, "effects:\n  air_drag: 3\n", 1, "effects.air_drag: must be a map of parameters",
                 "effect not a map");
    /* a good section */
    const char *path = "me_good.yaml";
    write_machine(ctx, path,
                  "effects:\n  bearing_friction: {friction_coefficient: 0.02, viscous_N_m_s: 0.004}\n  air_drag:\n");
    drive_params p;
    mdl_machine_effects e;
    EXPECT_CODE(mdl_machine_load(ctx, path, &p), MDL_OK, "machine file with effects loads");
    EXPECT_CODE(mdl_machine_load_effects(ctx, path, &e), MDL_OK, "its effects read");
    EXPECT_TRUE(e.n == 2 && !strcmp(e.type[0]->name, "bearing_friction") && !strcmp(e.type[1]->name, "air_drag"),
                "two effects, in file order");
    if (e.n != 2) return check_summary();
    EXPECT_ABS(e.par[0][0], 0.02, 0, "bearing_friction.friction_coefficient as given");
    EXPECT_ABS(e.par[0][1], drive_effect_type_find("bearing_friction")->params[1].def, 0,
               "bearing_friction.bore_diameter_m at the type's default");
    EXPECT_ABS(e.par[0][2], 0.004, 0, "bearing_friction.viscous_N_m_s as given");
    EXPECT_ABS(e.par[1][1], drive_effect_type_find("air_drag")->params[1].def, 0, "air_drag: {} -> defaults");
    p.n_nodes = 40;
    drive_ctx *d = NULL;
    int rc = drive_ctx_create(&p, &d);
    EXPECT_CODE(rc, DRIVE_OK, "drive from the machine file");
    EXPECT_CODE(mdl_machine_effects_apply(ctx, &e, d), MDL_OK, "effects applied to the drive");
    int on = 0, off = 1;
    double mu = 0;
    drive_get_effect(d, "bearing_friction", &on);
    drive_get_effect(d, "gear_churning", &off);
    drive_get_effect_param(d, "bearing_friction", "friction_coefficient", &mu);
    EXPECT_TRUE(on && !off, "drive: bearing_friction on, gear_churning off");
    EXPECT_ABS(mu, 0.02, 0, "drive: friction_coefficient");
    drive_ctx_free(&d);
    return check_summary();
}

/* The belt-resolving drive on recording rec's input (its frequency column as the schedule,
 * started in steady running); RMSE of power, current and drum speed against the recording. */
static int drive_rmse(mdl_ctx *ctx, const char *machine, const mdl_recording *rec, double rmse[3])
{
    drive_params p;
    mdl_machine_effects e;
    int rc = mdl_machine_load(ctx, machine, &p);
    if (!rc) rc = mdl_machine_load_effects(ctx, machine, &e);
    if (!rc) rc = mdl_cal_apply_header(ctx, rec, &p);
    if (rc) return rc;
    p.n_nodes = 100; /* the drive's node count of the replay */
    size_t n = mdl_recording_get_n_rows(rec);
    const double *t = mdl_recording_get_column(rec, "time_s"), *f = mdl_recording_get_column(rec, "vfd_frequency_Hz");
    const double *y[3] = {mdl_recording_get_column(rec, "motor_power_W"), mdl_recording_get_column(rec, "motor_current_A"),
                          mdl_recording_get_column(rec, "drum_speed_rpm")};
    drive_ctx *d = NULL;
    rc = drive_ctx_create(&p, &d);
    if (!rc) rc = drive_set_schedule(d, n, t, f);
    if (!rc) rc = mdl_machine_effects_apply(ctx, &e, d) ? DRIVE_E_INPUT : 0;
    if (!rc) rc = drive_set_initial_speed(d, p.drum_radius_m * 2 * M_PI * f[0] / (0.5 * p.motor_poles) / p.gear_ratio);
    if (!rc) rc = drive_ctx_init(d);
    double ss[3] = {0};
    for (size_t i = 0; !rc && i < n; i++) {
        if (t[i] > drive_get_time(d)) rc = drive_advance_to(d, t[i]);
        drive_outputs o;
        if (!rc) rc = drive_get_outputs(d, &o);
        double m[3] = {o.power_meas_W, o.current_meas_A, o.drum_speed_meas_rpm};
        for (int c = 0; c < 3; c++) ss[c] += (y[c][i] - m[c]) * (y[c][i] - m[c]);
    }
    if (rc) printf("drive: %s\n", d ? drive_ctx_errmsg(d) : "out of memory");
    for (int c = 0; c < 3; c++) rmse[c] = sqrt(ss[c] / n);
    drive_ctx_free(&d);
    return rc;
}

static int run_roundtrip(mdl_ctx *ctx)
{
    mdl_synth_spec s;
    mdl_synth_spec_default(&s);
    static const double steps[] = {20, 60, 100, 40, 80};
    s.n_steps = 5;
    memcpy(s.steps_Hz, steps, sizeof steps);
    s.hold_s = 3;
    if (mdl_synth_add_effect(ctx, &s, "bearing_friction", "friction_coefficient=0.03,viscous_N_m_s=0.005")) {
        printf("%s\n", mdl_ctx_errmsg(ctx));
        return 1;
    }
    static const double forces[] = {120, 200, 300};
    mdl_recording *rec[3] = {0};
    for (int k = 0; k < 3; k++) {
        char path[64];
        snprintf(path, sizeof path, "me_rt_%d.csv", (int)forces[k]);
        s.takeup_force_N = forces[k];
        s.seed = 700 + (unsigned long)k;
        if (mdl_synth_write(ctx, &s, path) || mdl_recording_open(ctx, path, &rec[k])) {
            printf("synth: %s\n", mdl_ctx_errmsg(ctx));
            return 1;
        }
    }
    mdl_cal *cal = NULL;
    int rc = mdl_cal_create(ctx, NULL, &cal);
    for (int k = 0; k < 3 && !rc; k++) rc = mdl_cal_add_recording(cal, rec[k], 1);
    if (!rc) rc = mdl_cal_run(cal);
    EXPECT_CODE(rc, MDL_OK, "calibrate runs");
    if (rc) return printf("%s\n", mdl_ctx_errmsg(ctx)), check_summary();
    const mdl_cal_result *R = mdl_cal_get_result(cal);
    printf("verdict: %s\n", R->message);
    EXPECT_TRUE(R->verdict == MDL_CAL_FOUND && R->n_found >= 1 && !strcmp(R->found[0], "bearing_friction"),
                "bearing_friction found");
    const char *mp = "me_rt.machine.yaml";
    EXPECT_CODE(mdl_cal_write_machine(cal, mp), MDL_OK, "fitted machine file written");
    drive_params p;
    mdl_machine_effects e;
    EXPECT_CODE(mdl_machine_load(ctx, mp, &p), MDL_OK, "fitted machine file loads");
    EXPECT_CODE(mdl_machine_load_effects(ctx, mp, &e), MDL_OK, "its effects section reads");
    printf("     %s\n", mdl_ctx_errmsg(ctx));
    /* every fitted parameter reads back: declared refits by field, effects by name.key */
    for (int j = 0; j < R->n_par; j++) {
        const char *nm = R->par[j].name, *dot = strchr(nm, '.');
        double got = NAN, want = R->par[j].value;
        if (!dot) {
            if (!strcmp(nm, "gear_efficiency")) got = p.gear_efficiency;
            else if (!strcmp(nm, "motor_Rr_ohm")) got = p.motor_Rr_ohm;
            else if (!strcmp(nm, "motor_Rfe_ohm")) got = p.motor_Rfe_ohm;
            else if (!strcmp(nm, "motor_Rs_ohm")) got = p.motor_Rs_ohm;
            else if (!strcmp(nm, "motor_Xm_ohm")) got = p.motor_Xm_ohm;
            else if (!strcmp(nm, "motor_inertia_kg_m2")) got = p.motor_inertia_kg_m2;
            else if (!strcmp(nm, "vfd_boost_V")) got = p.vfd_boost_V;
            else if (!strcmp(nm, "instrument_lag_s")) continue; /* the readings', not the machine's */
        } else {
            for (int q = 0; q < e.n; q++) {
                if (strncmp(e.type[q]->name, nm, (size_t)(dot - nm)) || e.type[q]->name[dot - nm]) continue;
                for (int k = 0; k < e.type[q]->n_params; k++)
                    if (!strcmp(e.type[q]->params[k].key, dot + 1)) {
                        got = e.par[q][k];
                        /* written at the range bound when the unconstrained fit is a hair outside */
                        want = fmin(fmax(want, e.type[q]->params[k].min), e.type[q]->params[k].max);
                    }
            }
        }
        char what[160];
        snprintf(what, sizeof what, "round trip %s", nm);
        EXPECT_REL(got, want, 1e-9, what);
    }
    EXPECT_TRUE(e.n == R->n_found, "as many effects in the file as found");
    /* the drive train with each file on the recordings' input */
    char decl[4096];
    mdl_machine_path(ctx, "validation-elevator", decl, sizeof decl);
    static const char *const chn[3] = {"motor_power_W", "motor_current_A", "drum_speed_rpm"};
    for (int k = 0; k < 3; k++) {
        double rd[3], rf[3];
        int a = drive_rmse(ctx, decl, rec[k], rd), b = drive_rmse(ctx, mp, rec[k], rf);
        EXPECT_TRUE(!a && !b, "drive runs with the declared and the fitted file");
        double noise = NAN;
        for (int c = 0; c < R->n_chan; c++)
            if (R->chan_rec[c] == k && !strcmp(R->chan[c].channel, chn[0])) noise = R->chan[c].noise;
        for (int c = 0; c < 3; c++)
            printf("     rec %d (%g N) %-16s drive RMSE: declared file %.5g, fitted file %.5g\n", k, forces[k], chn[c],
                   rd[c], rf[c]);
        char what[200];
        snprintf(what, sizeof what, "rec %d: drive with the fitted file: power RMSE <= 0.7 x the declared file's", k);
        EXPECT_TRUE(rf[0] <= 0.7 * rd[0], what);
        /* at 120 N within 1.5 x the noise; at 200 and 300 N the drive train's own drag from the
         * take-up length map (docs/calibrate.md, "The drive train's take-up creep drag": 0.5 and
         * 1.3 W at 60 Hz, growing ~ u^2 with the take-up travel u) comes on top, which neither
         * the rigid generator of these recordings nor the fitted file has */
        if (k == 0) {
            snprintf(what, sizeof what, "rec %d: drive with the fitted file: power RMSE / noise level", k);
            EXPECT_ABS(rf[0] / noise, 1.0, 0.5, what);
        }
        snprintf(what, sizeof what, "rec %d: drive with the fitted file: current and speed RMSE not worse", k);
        EXPECT_TRUE(rf[1] <= 1.05 * rd[1] && rf[2] <= 1.05 * rd[2], what);
    }
    mdl_cal_free(&cal);
    for (int k = 0; k < 3; k++) mdl_recording_close(&rec[k]);
    return check_summary();
}

int main(int argc, char **argv)
{
    mdl_ctx *ctx = NULL;
    mdl_ctx_create(&ctx);
    int rc = argc > 1 && !strcmp(argv[1], "errors") ? run_errors(ctx)
           : argc > 1 && !strcmp(argv[1], "roundtrip") ? run_roundtrip(ctx) : 2;
    mdl_ctx_free(&ctx);
    return rc;
}
