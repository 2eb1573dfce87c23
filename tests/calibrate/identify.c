/* Closing the loop on synthetic recordings with effects the header does not declare:
 * three recordings of the same frequency steps at take-up forces 120, 200 and 300 N, generated
 * by `elevsim synth`'s library call at a 4x finer step than the analysis and with sensor noise,
 * quantisation and clock jitter, are analysed together.
 *
 * usage: t_... <hidden> <channels> <expect> [order=a,b] [feed=<kg/s>] [forces=1]
 *   hidden   "none", or effects "name:key=value,...+name:key=value", or "ripple:<N m>" (a torque
 *            ripple the library cannot express)
 *   channels comma list of power,current,speed,belt,torque,takeup
 *   expect   found | none | unresolved | ambiguous
 *   order    for found: the effects in the order of size the analysis must report
 *   feed     a constant direct feed (an analytic load: lift torque on the head shaft)
 *   forces=1 one take-up force (200 N) instead of three: load-dependent and constant losses
 *            are then confounded, and the analysis must say so (expect ambiguous)
 *   seed=N   noise seed of the first recording (default 1000; the identification-rate study
 *            repeats each case over seeds)
 *   coupled=1 the header says filling: direct-flow (a coupled recording): the analysis replays
 *            the recorded head-shaft torque as the known load (give the torque channel)
 * Checks: the verdict; for found, the hidden effect chosen (or named in an ambiguous pair, where
 * it is confounded on these data); the true value of every fitted effect parameter inside its
 * 95 % interval; each fitted channel's residual RMS within 10 % of the noise level (fit % at the
 * noise floor); a fourth recording (250 N, not fitted) cross-checked to the same tolerance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mdl/calibrate.h>
#include <mdl/machine.h>
#include <mdl/recording.h>

#include "check.h"

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: %s hidden channels expect [order]\n", argv[0]);
        return 2;
    }
    const char *hidden = argv[1], *expect = argv[3], *order = NULL;
    int one_force = 0, coupled = 0;
    unsigned long seed0 = 1000;
    double feed = 0;
    for (int i = 4; i < argc; i++) {
        if (!strncmp(argv[i], "order=", 6)) order = argv[i] + 6;
        else if (!strncmp(argv[i], "feed=", 5)) feed = atof(argv[i] + 5);
        else if (!strcmp(argv[i], "forces=1")) one_force = 1;
        else if (!strncmp(argv[i], "seed=", 5)) seed0 = strtoul(argv[i] + 5, NULL, 10);
        else if (!strcmp(argv[i], "coupled=1")) coupled = 1;
    }
    mdl_ctx *ctx = NULL;
    mdl_ctx_create(&ctx);
    mdl_synth_spec s;
    mdl_synth_spec_default(&s);
    if (coupled) snprintf(s.filling, sizeof s.filling, "direct-flow");
    /* 15 s of steps (20, 60, 100, 40, 80 Hz, 3 s each, 40 Hz/s ramps): low and high speed, up
     * and down steps, so speed-dependent, load-dependent and constant losses differ */
    static const double steps[] = {20, 60, 100, 40, 80};
    s.n_steps = 5;
    memcpy(s.steps_Hz, steps, sizeof steps);
    s.hold_s = 3;
    s.feed_kg_s = feed;
    memset(s.channels, 0, sizeof s.channels);
    {
        static const char *const nm[6] = {"power", "current", "speed", "belt", "torque", "takeup"};
        char buf[128];
        snprintf(buf, sizeof buf, "%s", argv[2]);
        for (char *t = strtok(buf, ","); t; t = strtok(NULL, ","))
            for (int c = 0; c < 6; c++)
                if (!strcmp(t, nm[c])) s.channels[c] = 1;
    }
    /* hidden effects */
    char truth_name[8][120];
    double truth_val[8];
    int n_truth = 0;
    char names[4][40];
    int n_names = 0;
    if (!strncmp(hidden, "ripple:", 7)) s.ripple_N_m = atof(hidden + 7);
    else if (strcmp(hidden, "none")) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s", hidden);
        char *save = NULL;
        for (char *spec = strtok_r(buf, "+", &save); spec; spec = strtok_r(NULL, "+", &save)) {
            char *colon = strchr(spec, ':');
            if (colon) *colon = 0;
            if (mdl_synth_add_effect(ctx, &s, spec, colon ? colon + 1 : "")) {
                fprintf(stderr, "%s\n", mdl_ctx_errmsg(ctx));
                return 2;
            }
            snprintf(names[n_names++], sizeof names[0], "%s", spec);
            int e = s.n_eff - 1;
            for (int q = 0; q < s.eff_n_kv[e] && n_truth < 8; q++) {
                snprintf(truth_name[n_truth], sizeof truth_name[0], "%.40s.%.64s", spec, s.eff_key[e][q]);
                truth_val[n_truth++] = s.eff_val[e][q];
            }
        }
    }
    static const double forces3[] = {120, 200, 300, 250}, forces1[] = {200, 250};
    const double *forces = one_force ? forces1 : forces3;
    int nrec = one_force ? 2 : 4, nfit = nrec - 1;
    mdl_recording *rec[4] = {0};
    for (int k = 0; k < nrec; k++) {
        /* one file name per test case: the tests run in parallel in one directory */
        char path[512];
        snprintf(path, sizeof path, "id_%s_%s_%s%s_s%lu_%d.csv", hidden, argv[2], expect, one_force ? "_1f" : "",
                 seed0, (int)forces[k]);
        for (char *c = path; *c; c++)
            if (*c == ':' || *c == '+' || *c == ',' || *c == '=') *c = '-';
        s.takeup_force_N = forces[k];
        s.seed = seed0 + (unsigned long)k;
        if (mdl_synth_write(ctx, &s, path) || mdl_recording_open(ctx, path, &rec[k])) {
            fprintf(stderr, "synth/read: %s\n", mdl_ctx_errmsg(ctx));
            return 1;
        }
        /* the header declares no effect: nothing in it names the hidden ones */
        const mdl_recording_header *h = mdl_recording_get_header(rec[k]);
        for (int j = 0; j < n_names; j++)
            if (strstr(h->note, names[j]) || h->n_overrides != 1) {
                printf("FAIL header of %s gives the hidden effect away\n", path);
                return 1;
            }
    }
    mdl_cal *cal = NULL;
    int rc = mdl_cal_create(ctx, NULL, &cal);
    for (int k = 0; k < nrec && !rc; k++) rc = mdl_cal_add_recording(cal, rec[k], k < nfit);
    if (!rc) rc = mdl_cal_run(cal);
    EXPECT_CODE(rc, MDL_OK, "calibrate runs");
    if (rc) {
        printf("%s\n", mdl_ctx_errmsg(ctx));
        return check_summary();
    }
    const mdl_cal_result *R = mdl_cal_get_result(cal);
    printf("verdict: %s\n", R->message);
    for (int j = 0; j < R->n_par; j++)
        printf("  %-40s %12.6g  [%.6g, %.6g]\n", R->par[j].name, R->par[j].value, R->par[j].ci_lo, R->par[j].ci_hi);
    if (!strcmp(expect, "none")) {
        EXPECT_TRUE(R->verdict == MDL_CAL_NONE_FOUND, "no hidden effect: 'no missing effect found'");
    } else if (!strcmp(expect, "unresolved")) {
        EXPECT_TRUE(R->verdict == MDL_CAL_UNRESOLVED, "effect outside the library: 'unresolved'");
    } else if (!strcmp(expect, "ambiguous")) {
        EXPECT_TRUE(R->verdict == MDL_CAL_AMBIGUOUS, "confounded on these data: 'ambiguous'");
        int named = !strcmp(R->ambiguous[0], names[0]) || !strcmp(R->ambiguous[1], names[0]);
        EXPECT_TRUE(named, "the hidden effect is one of the two named");
        printf("  discriminator: %s\n", R->discriminator);
        EXPECT_HAS(R->discriminator, "to tell them apart", "an extra measurement is named");
    } else {
        for (int k = 0; k < n_names; k++) {
            int named = 0;
            for (int j = 0; j < R->n_found; j++) named |= !strcmp(R->found[j], names[k]);
            if (R->verdict == MDL_CAL_AMBIGUOUS)
                named |= !strcmp(R->ambiguous[0], names[k]) || !strcmp(R->ambiguous[1], names[k]);
            char what[200];
            snprintf(what, sizeof what, "hidden %s found (or named as confounded)", names[k]);
            EXPECT_TRUE(named && (R->verdict == MDL_CAL_FOUND || R->verdict == MDL_CAL_AMBIGUOUS), what);
        }
        if (order) {
            char buf[256];
            snprintf(buf, sizeof buf, "%s", order);
            int j = 0;
            for (char *t = strtok(buf, ","); t; t = strtok(NULL, ","), j++) {
                char what[200];
                snprintf(what, sizeof what, "effect %d in order of size is %s", j + 1, t);
                EXPECT_TRUE(j < R->n_found && !strcmp(R->found[j], t), what);
            }
        }
        /* 95 % intervals hold the true values (of the parameters the final model fits) */
        for (int k = 0; k < n_truth; k++)
            for (int j = 0; j < R->n_par; j++) {
                if (strcmp(R->par[j].name, truth_name[k])) continue;
                char what[400];
                snprintf(what, sizeof what, "%.120s = %g inside 95 %% CI [%g, %g]", truth_name[k], truth_val[k],
                         R->par[j].ci_lo, R->par[j].ci_hi);
                EXPECT_TRUE(truth_val[k] >= R->par[j].ci_lo && truth_val[k] <= R->par[j].ci_hi, what);
            }
    }
    if (!strcmp(expect, "found") || !strcmp(expect, "none")) {
        /* after the fix the residual is the sensor noise the generator added: RMS within 8 %
         * of sqrt(sigma^2 + q^2/12) (q the quantisation step; the RMS of ~750 samples scatters
         * by ~2.6 %), on the fitted recordings and on the cross-check recording; and the noise
         * level the analysis estimated from the data within 20 % of it (the clipped RMS of
         * second differences over ~400 steady samples scatters by ~4 %; 20 % leaves room for
         * the plateau ends the steady-segment rule keeps) */
        static const char *const col[6] = {"motor_power_W", "motor_current_A", "drum_speed_rpm",
                                           "belt_speed_m_s", "shaft_torque_Nm", "takeup_position_m"};
        for (int c = 0; c < R->n_chan; c++) {
            const mdl_cal_channel *ch = &R->chan[c];
            int k = 0;
            while (k < 6 && strcmp(col[k], ch->channel)) k++;
            if (k == 6) continue;
            double q = pow(10.0, -s.decimals[k]), want = sqrt(s.noise[k] * s.noise[k] + q * q / 12);
            char what[200];
            snprintf(what, sizeof what, "rec %d %s%s: RMSE after (fit %% %.2f, floor %.2f)", R->chan_rec[c],
                     ch->channel, ch->used_for_fit ? "" : " (cross-check)", ch->fit_pct_after, ch->fit_pct_floor);
            EXPECT_REL(ch->rmse_after, want, 0.08, what);
            snprintf(what, sizeof what, "rec %d %s: noise estimated from the data", R->chan_rec[c], ch->channel);
            EXPECT_REL(ch->noise, want, 0.20, what);
        }
    }
    /* the reports: the machine file loads as written and carries the refitted declared values;
     * the JSON report is complete (its closing brace written) and names the verdict */
    {
        char base[600], mp[700], jp[700];
        snprintf(base, sizeof base, "%s", mdl_recording_get_path(rec[0]));
        base[strlen(base) - 4] = 0;
        snprintf(mp, sizeof mp, "%s.machine.yaml", base);
        snprintf(jp, sizeof jp, "%s.report.json", base);
        EXPECT_CODE(mdl_cal_write_machine(cal, mp), MDL_OK, "machine file written");
        drive_params p;
        EXPECT_CODE(mdl_machine_load(ctx, mp, &p), MDL_OK, "written machine file loads");
        EXPECT_REL(p.gear_efficiency, R->par[0].value, 1e-5, "machine file: refitted gear_efficiency");
        EXPECT_CODE(mdl_cal_write_json(cal, jp), MDL_OK, "JSON report written");
        FILE *f = fopen(jp, "r");
        char buf[1 << 16] = "";
        size_t nb = f ? fread(buf, 1, sizeof buf - 1, f) : 0;
        if (f) fclose(f);
        buf[nb] = 0;
        EXPECT_HAS(buf, "\"verdict\": \"", "JSON has the verdict");
        EXPECT_TRUE(nb > 2 && buf[nb - 2] == '}', "JSON complete");
    }
    mdl_cal_free(&cal);
    for (int k = 0; k < nrec; k++) mdl_recording_close(&rec[k]);
    mdl_ctx_free(&ctx);
    return check_summary();
}
