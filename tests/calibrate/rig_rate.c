/* Identification on recordings that elevsim's replay did not make: the independent rig model
 * (rig_model.c: another formulation, other numerics, structural differences, the usual rig
 * protocol) with hidden effects of several sizes, two-effect cases, nulls at three noise
 * levels and two effects the library lacks. Three take-up forces (120, 200, 300 N) are fitted
 * together, as on a commissioning rig.
 *
 * usage: t_mdl_calibrate_rig CASE     one case: prints the analysis, checks its verdict
 *        t_mdl_calibrate_rig gen CASE S   writes the case's recordings only (S: 1 with the
 *                                     structural differences, 0 the rig as declared)
 *        t_mdl_calibrate_rig all      every case: the confusion table and the rates; checks
 *                                     identification >= 90 %, coverage >= 90 %, false
 *                                     positives on nulls <= 5 %, off-library unresolved with
 *                                     the right form >= 90 %
 *        t_mdl_calibrate_rig list     the case names
 * A case counts as identified when the analysis finds its hidden effects (an effect reported
 * with an equivalence group counts as found when the group holds it) and nothing else. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <mdl/calibrate.h>
#include <mdl/recording.h>

#include "check.h"
#include "rig_model.h"

typedef struct {
    const char *name;
    const char *expect;       /* "none", "unresolved", or the library effects, comma-separated */
    const char *form;         /* unresolved: a word the named form must contain */
    double noise;             /* noise scale (1: 0.8 W, 3 mA, 0.06 rpm) */
    rig_effects e;
    const char *truth[4];     /* "effect.key" of the true parameters */
    double truth_val[4];
} rig_case;

static void set_case(rig_case *c, const char *name)
{
    memset(c, 0, sizeof *c);
    rig_effects_none(&c->e);
    c->name = name;
    c->noise = 1;
    c->expect = "none";
}

#define NCASE 32
static int build_cases(rig_case *cs)
{
    int n = 0;
    rig_case *c;
#define NEW(nm) c = &cs[n++]; set_case(c, nm)
    NEW("churn_small"); c->expect = "gear_churning";
    c->e.churn_T0_N_m = 0.02, c->e.churn_k_N_m_s = 1e-4;
    c->truth[0] = "gear_churning.torque_N_m", c->truth_val[0] = 0.02;
    c->truth[1] = "gear_churning.viscous_N_m_s", c->truth_val[1] = 1e-4;
    NEW("churn_large"); c->expect = "gear_churning";
    c->e.churn_T0_N_m = 0.05, c->e.churn_k_N_m_s = 2e-4;
    c->truth[0] = "gear_churning.torque_N_m", c->truth_val[0] = 0.05;
    c->truth[1] = "gear_churning.viscous_N_m_s", c->truth_val[1] = 2e-4;
    NEW("bearing_small"); c->expect = "bearing_friction";
    c->e.bearing_mu = 0.02, c->e.bearing_c_N_m_s = 0.002;
    c->truth[0] = "bearing_friction.friction_coefficient", c->truth_val[0] = 0.02;
    c->truth[1] = "bearing_friction.viscous_N_m_s", c->truth_val[1] = 0.002;
    NEW("bearing_large"); c->expect = "bearing_friction";
    c->e.bearing_mu = 0.05, c->e.bearing_c_N_m_s = 0.005;
    c->truth[0] = "bearing_friction.friction_coefficient", c->truth_val[0] = 0.05;
    c->truth[1] = "bearing_friction.viscous_N_m_s", c->truth_val[1] = 0.005;
    NEW("bending_small"); c->expect = "drum_bending";
    c->e.bend_cT = 0.003, c->e.bend_F0_N = 0.5;
    c->truth[0] = "drum_bending.tension_coefficient", c->truth_val[0] = 0.003;
    c->truth[1] = "drum_bending.constant_force_N", c->truth_val[1] = 0.5;
    NEW("bending_large"); c->expect = "drum_bending";
    c->e.bend_cT = 0.006, c->e.bend_F0_N = 1;
    c->truth[0] = "drum_bending.tension_coefficient", c->truth_val[0] = 0.006;
    c->truth[1] = "drum_bending.constant_force_N", c->truth_val[1] = 1;
    NEW("air_drag"); c->expect = "air_drag";
    c->e.air_Cd = 4;
    c->truth[0] = "air_drag.drag_coefficient", c->truth_val[0] = 4;
    NEW("power_gain"); c->expect = "sensor";
    c->e.power_gain = 1.04;
    c->truth[0] = "sensor.power_gain", c->truth_val[0] = 1.04;
    NEW("tach_gain"); c->expect = "sensor";
    c->e.tach_gain = 1.01;
    c->truth[0] = "sensor.speed_gain", c->truth_val[0] = 1.01;
    NEW("bending_and_tach"); c->expect = "drum_bending,sensor";
    c->e.bend_cT = 0.004, c->e.bend_F0_N = 1, c->e.tach_gain = 1.01;
    c->truth[0] = "drum_bending.tension_coefficient", c->truth_val[0] = 0.004;
    c->truth[1] = "drum_bending.constant_force_N", c->truth_val[1] = 1;
    c->truth[2] = "sensor.speed_gain", c->truth_val[2] = 1.01;
    NEW("churn_and_air"); c->expect = "gear_churning,air_drag";
    c->e.churn_T0_N_m = 0.02, c->e.churn_k_N_m_s = 1e-4, c->e.air_Cd = 4;
    c->truth[0] = "gear_churning.torque_N_m", c->truth_val[0] = 0.02;
    c->truth[1] = "gear_churning.viscous_N_m_s", c->truth_val[1] = 1e-4;
    c->truth[2] = "air_drag.drag_coefficient", c->truth_val[2] = 4;
    static const char *const nulls[6] = {"null_quiet_a", "null_quiet_b", "null_a", "null_b", "null_noisy_a",
                                         "null_noisy_b"};
    for (int k = 0; k < 6; k++) {
        NEW(nulls[k]);
        c->noise = k < 2 ? 0.5 : k < 4 ? 1 : 2;
    }
    NEW("ripple_0.3"); c->expect = "unresolved", c->form = "revolution", c->e.ripple_N_m = 0.3;
    NEW("ripple_0.6"); c->expect = "unresolved", c->form = "revolution", c->e.ripple_N_m = 0.6;
    NEW("ripple_1.0"); c->expect = "unresolved", c->form = "revolution", c->e.ripple_N_m = 1.0;
    NEW("seal_drag_2N"); c->expect = "unresolved", c->form = "speed", c->e.stribeck_N = 2;
    NEW("seal_drag_4N"); c->expect = "unresolved", c->form = "speed", c->e.stribeck_N = 4;
#undef NEW
    return n;
}

typedef struct {
    int verdict_ok;      /* identified / none / unresolved with the form */
    int n_truth, n_cov;  /* true parameters in the final fit, and inside their 95 % intervals */
    double wall_s;
} case_out;

static int expected_found(const rig_case *c, const mdl_cal_result *R)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", c->expect);
    int n_exp = 0, all = 1;
    for (char *t = strtok(buf, ","); t; t = strtok(NULL, ","), n_exp++) {
        int named = 0;
        for (int j = 0; j < R->n_found; j++) named |= !strcmp(R->found[j], t) || strstr(R->found_group[j], t) != NULL;
        if (R->verdict == MDL_CAL_AMBIGUOUS) named |= !strcmp(R->ambiguous[0], t) || !strcmp(R->ambiguous[1], t);
        all &= named;
    }
    /* "ambiguous" names the found effect with its equivalent on these recordings and the
     * measurement that separates them: right when the hidden effect is one of the two */
    return (R->verdict == MDL_CAL_FOUND || R->verdict == MDL_CAL_AMBIGUOUS) && all && R->n_found == n_exp;
}

static int run_case(const rig_case *c, int idx, case_out *o, int verbose)
{
    memset(o, 0, sizeof *o);
    static const double forces[3] = {120, 200, 300};
    mdl_ctx *ctx = NULL;
    mdl_ctx_create(&ctx);
    mdl_recording *rec[3] = {0};
    struct timespec t0, t1;
    for (int k = 0; k < 3; k++) {
        char path[256], err[512];
        snprintf(path, sizeof path, "rig_%s_%d.csv", c->name, (int)forces[k]);
        rig_run r = {forces[k], {0.8 * c->noise, 0.003 * c->noise, 0.06 * c->noise}, 0, 1};
        r.seed = 7000 + 100 * (unsigned long)idx + (unsigned long)k;
        if (rig_write_recording(&c->e, &r, path, err, sizeof err) || mdl_recording_open(ctx, path, &rec[k])) {
            printf("FAIL %s: rig recording: %s %s\n", c->name, err, mdl_ctx_errmsg(ctx));
            return -1;
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t0);
    mdl_cal *cal = NULL;
    /* RIG_VERBOSE=1|2: calibrate's progress lines on stderr (the fits' details at 2) */
    mdl_cal_options opt;
    mdl_cal_options_default(&opt);
    opt.verbose = getenv("RIG_VERBOSE") ? atoi(getenv("RIG_VERBOSE")) : 0;
    int rc = mdl_cal_create(ctx, &opt, &cal);
    for (int k = 0; k < 3 && !rc; k++) rc = mdl_cal_add_recording(cal, rec[k], 1);
    if (!rc) rc = mdl_cal_run(cal);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    o->wall_s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    if (rc) {
        printf("FAIL %s: calibrate: %s\n", c->name, mdl_ctx_errmsg(ctx));
        return -1;
    }
    const mdl_cal_result *R = mdl_cal_get_result(cal);
    if (!strcmp(c->expect, "none")) o->verdict_ok = R->verdict == MDL_CAL_NONE_FOUND;
    else if (!strcmp(c->expect, "unresolved"))
        o->verdict_ok = R->verdict == MDL_CAL_UNRESOLVED && strstr(R->residual_form, c->form) != NULL;
    else o->verdict_ok = expected_found(c, R);
    for (int k = 0; k < 4 && c->truth[k]; k++)
        for (int j = 0; j < R->n_par; j++) {
            if (strcmp(R->par[j].name, c->truth[k])) continue;
            o->n_truth++;
            int in = c->truth_val[k] >= R->par[j].ci_lo && c->truth_val[k] <= R->par[j].ci_hi;
            o->n_cov += in;
            if (verbose)
                printf("  %-40s true %-10g fitted %-12.6g [%.6g, %.6g] %s\n", c->truth[k], c->truth_val[k],
                       R->par[j].value, R->par[j].ci_lo, R->par[j].ci_hi, in ? "covered" : "NOT covered");
        }
    if (verbose) {
        printf("%s: %s\n  form: %s\n", c->name, R->message, R->residual_form[0] ? R->residual_form : "-");
        for (int j = 0; j < R->n_par; j++)
            printf("    %-40s %12.6g [%.6g, %.6g]\n", R->par[j].name, R->par[j].value, R->par[j].ci_lo, R->par[j].ci_hi);
        if (R->bounds_note[0]) printf("  bounds: %s\n", R->bounds_note);
        if (R->declared_note[0]) printf("  declared: %s\n", R->declared_note);
        printf("  %s (%.1f s)\n", o->verdict_ok ? "right" : "WRONG", o->wall_s);
    }
    mdl_cal_free(&cal);
    for (int k = 0; k < 3; k++) mdl_recording_close(&rec[k]);
    mdl_ctx_free(&ctx);
    return 0;
}

int main(int argc, char **argv)
{
    rig_case cs[NCASE];
    int n = build_cases(cs);
    if (argc < 2) {
        fprintf(stderr, "usage: %s CASE | all | list\n", argv[0]);
        return 2;
    }
    if (!strcmp(argv[1], "gen") && argc > 3) {
        /* gen CASE STRUCTURAL: write the case's three recordings only (for elevsim calibrate) */
        for (int i = 0; i < n; i++) {
            if (strcmp(argv[2], cs[i].name)) continue;
            for (int k = 0; k < 3; k++) {
                char path[256], err[512];
                double F = k == 0 ? 120 : k == 1 ? 200 : 300;
                snprintf(path, sizeof path, "rig_%s_%d.csv", cs[i].name, (int)F);
                rig_run r = {F, {0.8 * cs[i].noise, 0.003 * cs[i].noise, 0.06 * cs[i].noise}, 7000 + (unsigned long)k,
                             atoi(argv[3])};
                if (rig_write_recording(&cs[i].e, &r, path, err, sizeof err)) return fprintf(stderr, "%s\n", err), 1;
                printf("%s\n", path);
            }
            return 0;
        }
        return 2;
    }
    if (!strcmp(argv[1], "list")) {
        for (int i = 0; i < n; i++) printf("%s\n", cs[i].name);
        return 0;
    }
    int all = !strcmp(argv[1], "all");
    int lib = 0, lib_ok = 0, nul = 0, nul_fp = 0, off = 0, off_ok = 0, nt = 0, ncov = 0, ran = 0;
    double wall = 0;
    for (int i = 0; i < n; i++) {
        if (!all && strcmp(argv[1], cs[i].name)) continue;
        case_out o;
        if (run_case(&cs[i], i, &o, 1)) return 1;
        ran++;
        wall += o.wall_s;
        nt += o.n_truth, ncov += o.n_cov;
        if (!strcmp(cs[i].expect, "none")) nul++, nul_fp += !o.verdict_ok;
        else if (!strcmp(cs[i].expect, "unresolved")) off++, off_ok += o.verdict_ok;
        else lib++, lib_ok += o.verdict_ok;
        if (!all) {
            char what[200];
            snprintf(what, sizeof what, "%s: verdict as expected (%s)", cs[i].name, cs[i].expect);
            EXPECT_TRUE(o.verdict_ok, what);
            /* coverage is a rate over the set (all); one case prints it */
            if (o.n_truth) printf("%s: true values inside the 95 %% intervals: %d of %d\n", cs[i].name, o.n_cov, o.n_truth);
        }
    }
    if (!ran) {
        fprintf(stderr, "no case '%s' (try list)\n", argv[1]);
        return 2;
    }
    printf("\nrig set: %d cases, %.1f s of analysis (%.1f s per calibrate call)\n", ran, wall, wall / ran);
    printf("| class | cases | right | rate |\n|---|---|---|---|\n");
    if (lib) printf("| library effects identified | %d | %d | %.0f %% |\n", lib, lib_ok, 100.0 * lib_ok / lib);
    if (nul) printf("| nulls: false positives | %d | %d | %.0f %% |\n", nul, nul_fp, 100.0 * nul_fp / nul);
    if (off) printf("| off-library: unresolved, form named | %d | %d | %.0f %% |\n", off, off_ok, 100.0 * off_ok / off);
    if (nt) printf("| true values inside 95 %% CI | %d | %d | %.0f %% |\n", nt, ncov, 100.0 * ncov / nt);
    if (all) {
        EXPECT_TRUE(lib_ok >= 0.9 * lib, "library effects identified >= 90 %");
        EXPECT_TRUE(nul_fp <= 0.05 * nul, "false positives on nulls <= 5 %");
        EXPECT_TRUE(off_ok >= 0.9 * off, "off-library cases unresolved with the form named >= 90 %");
        EXPECT_TRUE(ncov >= 0.9 * nt, "interval coverage >= 90 %");
    }
    return check_summary();
}
