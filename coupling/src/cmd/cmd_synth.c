/* elevsim synth -o <out.csv> [options]: write a synthetic test-rig recording
 * (elevsim-measurement v1) from the model with effects switched on that the header does not
 * declare, with sensor noise, quantisation and clock jitter (models/src/synth.c).
 * With --coupled CASE.yaml the recording comes from a coupled run (DEM + drive train, the
 * loop of `elevsim run`, cpl/sim.h) of that case with the effects switched on in its drive
 * train: particles in the machine, the header says the case's filling, and the head-shaft
 * torque is written so that `elevsim calibrate` can replay it as the known load. */
#include "case_setup.h"
#include "cmd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cpl/case.h>
#include <cpl/sim.h>
#include <drive/drive.h>
#include <mdl/calibrate.h>
#include <mdl/cfg.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* On stdout for --help, on stderr after a usage error; returns 2. */
static int usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim synth -o|--out OUT.csv [options] [--help] [--version]\n"
            "  --machine M            machine name or file (default validation-elevator)\n"
            "  --takeup-force-N F     take-up force, written as a header override\n"
            "  --steps F1,F2,...      frequency plateaus in Hz (default 20,40,60,80,100,70,30)\n"
            "  --hold-s S             plateau length (default 4)\n"
            "  --sample-dt-s S        sampling period (default 0.02)\n"
            "  --jitter-s S           clock jitter standard deviation (default 2e-4)\n"
            "  --feed-kg-s Q          constant direct-feed rate (an input column)\n"
            "  --effect NAME[:k=v,..] switch an effect on (repeatable; not written to the header)\n"
            "  --ripple-N-m A         a once-per-revolution head torque ripple (not in the library)\n"
            "  --channels LIST        of power,current,speed,belt,torque,takeup (default "
            "power,current,speed)\n"
            "  --noise LIST           six noise levels in channel units (power W, current A, speed "
            "rpm, belt m/s, torque N m, take-up m)\n"
            "  --seed N               noise seed (default 1)\n"
            "  --drive                generate with the belt-resolving drive train (slow)\n"
            "  --nodes N              belt nodes with --drive (default 100)\n"
            "  --coupled CASE.yaml    generate with a coupled run of CASE (DEM + drive; slow); the\n"
            "                         case's machine, held frequency or --steps/--hold-s plateaus,\n"
            "                         --duration-s (default: the case's), --filling NAME (header,\n"
            "                         default direct-flow); channels default power,current,speed,\n"
            "                         torque, sampling 5 ms; the header names the case's machine\n"
            "                         and its machine_overrides\n");
    return 2;
}

static int parse_list(const char *s, double *v, int max)
{
    int n = 0;
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", s);
    for (char *tok = strtok(buf, ","); tok && n < max; tok = strtok(NULL, ",")) {
        char *end;
        v[n] = strtod(tok, &end);
        if (end == tok || *end) return -1;
        n++;
    }
    return n;
}

/* Converter frequency of plateau k at time t (40 Hz/s ramps between plateaus), as synth.c. */
static double plateau_f(const mdl_synth_spec *s, double t)
{
    int k = (int)floor(t / s->hold_s);
    if (k <= 0) return s->steps_Hz[0];
    if (k >= s->n_steps) return s->steps_Hz[s->n_steps - 1];
    double f0 = s->steps_Hz[k - 1], f1 = s->steps_Hz[k], dur = fabs(f1 - f0) / s->ramp_Hz_s;
    double tau = t - k * s->hold_s;
    return tau >= dur ? f1 : f0 + (f1 - f0) * tau / dur;
}

/* The coupled generator: open the case, switch the hidden effects on in its drive train, run
 * the loop and sample the drive's (sensor) outputs at jittered instants. */
static int synth_coupled(mdl_ctx *m, mdl_synth_spec *s, const char *case_path, double duration_s,
                         int use_steps, const char *filling, const char *out)
{
    mdl_elevator_case *ec = NULL;
    if (mdl_elevator_case_open(m, case_path, &ec)) {
        fprintf(stderr, "elevsim synth: %s\n", mdl_ctx_errmsg(m));
        return 1;
    }
    /* the header names the case's machine and its machine_overrides, so that the replay sees
     * the machine the run had (a name as it is, a file as an absolute path) */
    {
        mdl_cfg *cfg = NULL;
        const char *mn = "validation-elevator";
        if (mdl_cfg_open(m, case_path, &cfg) == MDL_OK) {
            mdl_node *root = mdl_cfg_root(cfg);
            mdl_node_get_string(m, root, "machine", "validation-elevator", &mn);
            if (strchr(mn, '/') || strstr(mn, ".yaml")) {
                char dir[4096], rel[8192], abs_[4096];
                snprintf(dir, sizeof dir, "%s", case_path);
                char *sl = strrchr(dir, '/');
                if (mn[0] == '/' || !sl) snprintf(rel, sizeof rel, "%s", mn);
                else *sl = 0, snprintf(rel, sizeof rel, "%s/%s", dir, mn);
                const char *mp = realpath(rel, abs_) ? abs_ : rel;
                if (strlen(mp) >= sizeof s->machine) {
                    fprintf(stderr, "elevsim synth: %s: machine path %s too long for the header\n", case_path, mp);
                    mdl_cfg_close(&cfg);
                    mdl_elevator_case_close(&ec);
                    return 1;
                }
                memcpy(s->machine, mp, strlen(mp) + 1);
            } else snprintf(s->machine, sizeof s->machine, "%s", mn);
            mdl_node *ov = mdl_node_child(root, "machine_overrides");
            for (size_t i = 0; ov && i < mdl_node_len(ov) && s->n_overrides < 8; i++) {
                const char *key;
                double x;
                mdl_node *v = mdl_node_at(ov, i, &key);
                if (!strcmp(key, "takeup_force_N") && !isnan(s->takeup_force_N)) continue;
                if (mdl_node_as_double(m, v, key, &x) == MDL_OK) {
                    snprintf(s->override_key[s->n_overrides], 64, "%s", key);
                    s->override_value[s->n_overrides++] = x;
                }
            }
            mdl_cfg_close(&cfg);
        }
    }
    const mdl_elevator_settings *S = mdl_elevator_case_get_settings(ec);
    drive_params P = *mdl_elevator_case_get_machine(ec);
    if (!isnan(s->takeup_force_N)) P.takeup_force_N = s->takeup_force_N;
    double T = use_steps ? s->n_steps * s->hold_s : (duration_s > 0 ? duration_s : S->duration_s);
    size_t n = (size_t)floor(T / s->sample_dt_s + 1e-9);
    double *t = calloc(n + 1, sizeof *t), *ts = calloc(n + 1, sizeof *ts), *f = calloc(n + 1, sizeof *f);
    double *y[6] = {0};
    int rc = !t || !ts || !f;
    for (int c = 0; c < 6; c++) rc |= !(y[c] = calloc(n + 1, sizeof(double)));
    drive_ctx *drv = NULL;
    cpl_sim *sim = NULL;
    if (!rc) rc = drive_ctx_create(&P, &drv);
    /* the converter schedule: the case's held frequency, or plateaus with ramps */
    double st[3 * MDL_SYNTH_MAX_STEPS], sf[3 * MDL_SYNTH_MAX_STEPS];
    size_t ns = 0;
    if (use_steps) {
        st[ns] = 0, sf[ns++] = s->steps_Hz[0];
        for (int k = 1; k < s->n_steps; k++) {
            double t0 = k * s->hold_s, dur = fabs(s->steps_Hz[k] - s->steps_Hz[k - 1]) / s->ramp_Hz_s;
            st[ns] = t0, sf[ns++] = s->steps_Hz[k - 1];
            st[ns] = t0 + dur, sf[ns++] = s->steps_Hz[k];
        }
    } else {
        st[0] = 0, sf[0] = S->frequency_Hz, ns = 1;
        s->steps_Hz[0] = S->frequency_Hz, s->n_steps = 1, s->hold_s = T + 1;
    }
    if (!rc) rc = drive_set_schedule(drv, ns, st, sf);
    /* the machine file's own effects (declared), then the hidden ones */
    mdl_machine_effects declared;
    char mpath[4096];
    if (!rc && mdl_machine_path(m, s->machine, mpath, sizeof mpath) == MDL_OK &&
        mdl_machine_load_effects(m, mpath, &declared) == MDL_OK)
        rc = mdl_machine_effects_apply(m, &declared, drv);
    for (int e = 0; !rc && e < s->n_eff; e++) {
        rc = drive_set_effect(drv, s->eff_name[e], 1);
        for (int q = 0; !rc && q < s->eff_n_kv[e]; q++)
            rc = drive_set_effect_param(drv, s->eff_name[e], s->eff_key[e][q], s->eff_val[e][q]);
    }
    /* start in steady running at the first frequency's synchronous belt speed (as synth.c) */
    double v0 = P.drum_radius_m * 2 * M_PI * sf[0] / (0.5 * P.motor_poles) / P.gear_ratio;
    if (!rc) rc = drive_set_initial_speed(drv, v0);
    if (rc) {
        fprintf(stderr, "elevsim synth: %s: drive: %s\n", case_path, drv ? drive_ctx_errmsg(drv) : mdl_ctx_errmsg(m));
        drive_ctx_free(&drv);
        goto out;
    }
    cpl_settings cs = cpl_case_settings(S);
    cs.prescribed_speed_m_s = 0; /* a recording is of the coupled machine */
    rc = cpl_sim_create(mdl_elevator_case_get_dem(ec), drv, &cs, &sim);
    if (!rc) rc = cpl_sim_init(sim);
    if (rc) {
        fprintf(stderr, "elevsim synth: %s: %s\n", case_path, cpl_sim_errmsg(sim));
        goto out;
    }
    /* jittered sampling instants: a Gaussian clock error, as synth.c (its own stream) */
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!rng) {
        rc = 1;
        goto out;
    }
    gsl_rng_set(rng, s->seed + 17); /* not the noise stream (mdl_synth_write_series: seed) */
    for (size_t i = 0; i < n; i++) {
        t[i] = i * s->sample_dt_s;
        ts[i] = t[i] + (i ? gsl_ran_gaussian(rng, s->jitter_s) : 0);
        if (i && ts[i] <= ts[i - 1]) ts[i] = ts[i - 1] + 1e-6;
        f[i] = use_steps ? plateau_f(s, t[i]) : S->frequency_Hz;
    }
    gsl_rng_free(rng);
    double w0 = cmd_wall_s();
    drive_ctx *d = cpl_sim_get_drive(sim);
    for (size_t i = 0; !rc && i < n; i++) {
        if (ts[i] > cpl_sim_get_time(sim) && cpl_sim_advance_to(sim, ts[i])) {
            fprintf(stderr, "\nelevsim synth: t = %.4f s: %s\n", cpl_sim_get_time(sim), cpl_sim_errmsg(sim));
            rc = 1;
            break;
        }
        drive_outputs o;
        drive_get_outputs(d, &o);
        y[0][i] = o.power_meas_W, y[1][i] = o.current_meas_A, y[2][i] = o.drum_speed_meas_rpm;
        y[3][i] = o.belt_speed_m_s, y[4][i] = o.head_shaft_torque_N_m, y[5][i] = o.takeup_travel_m;
        double wall = cmd_wall_s() - w0;
        cmd_progress(10.0, "elevsim synth --coupled: t = %.3f of %.3f s, P = %.1f W, T_shaft = %.3f N m (%.0f s wall)",
                     cpl_sim_get_time(sim), T, o.power_W, o.head_shaft_torque_N_m, wall);
    }
    fprintf(stderr, "\n");
    if (!rc) {
        if (!s->note[0])
            snprintf(s->note, sizeof s->note, "synthetic coupled run of %s (elevsim synth --coupled, seed %lu)",
                     S->name, s->seed);
        rc = mdl_synth_write_series(m, s, filling, n, t, f, NULL, (const double *const *)y, out);
        if (rc) fprintf(stderr, "elevsim synth: %s\n", mdl_ctx_errmsg(m));
        else printf("elevsim synth: coupled run of %s, %.3f s in %.1f s wall\n", case_path, T, cmd_wall_s() - w0);
    }
out:
    cpl_sim_free(&sim); /* frees the drive too (not the DEM: borrowed from the case) */
    mdl_elevator_case_close(&ec);
    free(t), free(ts), free(f);
    for (int c = 0; c < 6; c++) free(y[c]);
    return rc ? 1 : 0;
}

int cmd_synth(int argc, char **argv)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 1;
    mdl_synth_spec s;
    mdl_synth_spec_default(&s);
    const char *out = NULL, *coupled = NULL, *filling = "direct-flow";
    double duration_s = 0;
    int rc = 0, steps_given = 0, channels_given = 0, sample_given = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int need = 1;
        if ((!strcmp(a, "-o") || !strcmp(a, "--out")) && v) out = v;
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            mdl_ctx_free(&ctx);
            return 0;
        }
        else if (!strcmp(a, "--machine") && v) snprintf(s.machine, sizeof s.machine, "%s", v);
        else if (!strcmp(a, "--takeup-force-N") && v) s.takeup_force_N = atof(v);
        else if (!strcmp(a, "--steps") && v) {
            s.n_steps = parse_list(v, s.steps_Hz, MDL_SYNTH_MAX_STEPS);
            steps_given = 1;
            if (s.n_steps < 1) { fprintf(stderr, "elevsim synth: --steps '%s': want F1,F2,...\n", v); rc = 2; break; }
        } else if (!strcmp(a, "--hold-s") && v) s.hold_s = atof(v);
        else if (!strcmp(a, "--sample-dt-s") && v) s.sample_dt_s = atof(v), sample_given = 1;
        else if (!strcmp(a, "--coupled") && v) coupled = v;
        else if (!strcmp(a, "--duration-s") && v) duration_s = atof(v);
        else if (!strcmp(a, "--filling") && v) filling = v;
        else if (!strcmp(a, "--jitter-s") && v) s.jitter_s = atof(v);
        else if (!strcmp(a, "--feed-kg-s") && v) s.feed_kg_s = atof(v);
        else if (!strcmp(a, "--ripple-N-m") && v) s.ripple_N_m = atof(v);
        else if (!strcmp(a, "--seed") && v) s.seed = strtoul(v, NULL, 10);
        else if (!strcmp(a, "--nodes") && v) s.drive_n_nodes = atoi(v);
        else if (!strcmp(a, "--effect") && v) {
            char name[64];
            const char *colon = strchr(v, ':');
            snprintf(name, sizeof name, "%.*s", colon ? (int)(colon - v) : (int)strlen(v), v);
            if (mdl_synth_add_effect(ctx, &s, name, colon ? colon + 1 : "")) {
                fprintf(stderr, "elevsim synth: %s\n", mdl_ctx_errmsg(ctx));
                rc = 1;
                break;
            }
        } else if (!strcmp(a, "--noise") && v) {
            if (parse_list(v, s.noise, 6) != 6) { fprintf(stderr, "elevsim synth: --noise: want six values\n"); rc = 2; break; }
        } else if (!strcmp(a, "--channels") && v) {
            static const char *const nm[6] = {"power", "current", "speed", "belt", "torque", "takeup"};
            memset(s.channels, 0, sizeof s.channels);
            channels_given = 1;
            char buf[256];
            snprintf(buf, sizeof buf, "%s", v);
            for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
                int k = -1;
                for (int c = 0; c < 6; c++)
                    if (!strcmp(tok, nm[c])) k = c;
                if (k < 0) { fprintf(stderr, "elevsim synth: --channels: unknown '%s'\n", tok); rc = 2; break; }
                s.channels[k] = 1;
            }
            if (rc) break;
        } else if (!strcmp(a, "--drive")) {
            s.use_drive = 1;
            need = 0;
        } else {
            rc = usage(stderr);
            break;
        }
        i += need;
    }
    if (!rc && !out) rc = usage(stderr);
    if (!rc && coupled) {
        if (!channels_given) s.channels[4] = 1; /* the head-shaft torque: the replay's load */
        if (!sample_given) s.sample_dt_s = 0.005;
        rc = synth_coupled(ctx, &s, coupled, duration_s, steps_given, filling, out);
        mdl_ctx_free(&ctx);
        return rc;
    }
    if (!rc && mdl_synth_write(ctx, &s, out)) {
        fprintf(stderr, "elevsim synth: %s\n", mdl_ctx_errmsg(ctx));
        rc = 1;
    }
    if (!rc) printf("elevsim synth: wrote %s\n", out);
    mdl_ctx_free(&ctx);
    return rc;
}
