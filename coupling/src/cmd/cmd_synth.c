/* elevsim synth -o <out.csv> [options]: write a synthetic test-rig recording
 * (elevsim-measurement v1) from the model with effects switched on that the header does not
 * declare, with sensor noise, quantisation and clock jitter (models/src/synth.c).
 * With --coupled CASE.yaml the recording comes from a coupled run (DEM + drive train, the
 * loop of `elevsim run`, cpl/sim.h) of that case with the effects switched on in its drive
 * train: particles in the machine, the header says the case's filling, and the head-shaft
 * torque is written so that `elevsim calibrate` can replay it as the known load. */
#include "cmd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cpl/synth.h>
#include <mdl/calibrate.h>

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

/* --channels LIST into s->channels. 0, or 2 after a message. */
static int parse_channels(const char *v, mdl_synth_spec *s)
{
    static const char *const nm[6] = {"power", "current", "speed", "belt", "torque", "takeup"};
    memset(s->channels, 0, sizeof s->channels);
    char buf[256];
    snprintf(buf, sizeof buf, "%s", v);
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        int k = -1;
        for (int c = 0; c < 6; c++)
            if (!strcmp(tok, nm[c])) k = c;
        if (k < 0) return fprintf(stderr, "elevsim synth: --channels: unknown '%s'\n", tok), 2;
        s->channels[k] = 1;
    }
    return 0;
}

/* --effect NAME[:k=v,..] into s. 0, or 1 after a message. */
static int parse_effect(mdl_ctx *ctx, const char *v, mdl_synth_spec *s)
{
    char name[64];
    const char *colon = strchr(v, ':');
    snprintf(name, sizeof name, "%.*s", colon ? (int)(colon - v) : (int)strlen(v), v);
    if (!mdl_synth_add_effect(ctx, s, name, colon ? colon + 1 : "")) return 0;
    fprintf(stderr, "elevsim synth: %s\n", mdl_ctx_errmsg(ctx));
    return 1;
}

typedef struct {
    const char *out, *coupled, *filling;
    double duration_s;
    int steps_given, channels_given, sample_given;
} opts;

/* An option with a value (a = argv[i], v its value): 0, 1 or 2 after a message, 3 when a is
 * not one of them. */
static int parse_valued(mdl_ctx *ctx, const char *a, const char *v, mdl_synth_spec *s, opts *o)
{
    if (!strcmp(a, "-o") || !strcmp(a, "--out")) o->out = v;
    else if (!strcmp(a, "--machine")) snprintf(s->machine, sizeof s->machine, "%s", v);
    else if (!strcmp(a, "--takeup-force-N")) s->takeup_force_N = atof(v);
    else if (!strcmp(a, "--steps")) {
        s->n_steps = parse_list(v, s->steps_Hz, MDL_SYNTH_MAX_STEPS);
        o->steps_given = 1;
        if (s->n_steps < 1)
            return fprintf(stderr, "elevsim synth: --steps '%s': want F1,F2,...\n", v), 2;
    } else if (!strcmp(a, "--hold-s")) s->hold_s = atof(v);
    else if (!strcmp(a, "--sample-dt-s")) s->sample_dt_s = atof(v), o->sample_given = 1;
    else if (!strcmp(a, "--coupled")) o->coupled = v;
    else if (!strcmp(a, "--duration-s")) o->duration_s = atof(v);
    else if (!strcmp(a, "--filling")) o->filling = v;
    else if (!strcmp(a, "--jitter-s")) s->jitter_s = atof(v);
    else if (!strcmp(a, "--feed-kg-s")) s->feed_kg_s = atof(v);
    else if (!strcmp(a, "--ripple-N-m")) s->ripple_N_m = atof(v);
    else if (!strcmp(a, "--seed")) s->seed = strtoul(v, NULL, 10);
    else if (!strcmp(a, "--nodes")) s->drive_n_nodes = atoi(v);
    else if (!strcmp(a, "--effect")) return parse_effect(ctx, v, s);
    else if (!strcmp(a, "--noise")) {
        if (parse_list(v, s->noise, 6) != 6)
            return fprintf(stderr, "elevsim synth: --noise: want six values\n"), 2;
    } else if (!strcmp(a, "--channels")) {
        o->channels_given = 1;
        return parse_channels(v, s);
    } else return 3;
    return 0;
}

/* The options into s and o: 0; -1 after --help; 1 or 2 after a message. */
static int parse_opts(mdl_ctx *ctx, int argc, char **argv, mdl_synth_spec *s, opts *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) return usage(stdout), -1;
        if (!strcmp(a, "--drive")) {
            s->use_drive = 1;
            continue;
        }
        const int rc = v ? parse_valued(ctx, a, v, s, o) : 3;
        if (rc == 3) return usage(stderr);
        if (rc) return rc;
        i++;
    }
    return o->out ? 0 : usage(stderr);
}

static void coupled_progress(void *user, double t, double T, double P, double Tq)
{
    const double *w0 = user;
    cmd_progress(10.0, "elevsim synth --coupled: t = %.3f of %.3f s, P = %.1f W, T_shaft = %.3f "
                 "N m (%.0f s wall)", t, T, P, Tq, cmd_wall_s() - *w0);
}

/* --coupled: the recording of a coupled run of the case. */
static int synth_coupled(mdl_synth_spec *s, const opts *o)
{
    if (!o->channels_given) s->channels[4] = 1; /* the head-shaft torque: the replay's load */
    if (!o->sample_given) s->sample_dt_s = 0.005;
    double w0 = cmd_wall_s(), T = 0;
    char err[2048];
    const cpl_synth_coupled_spec c = {o->coupled, o->duration_s, o->steps_given, o->filling,
                                      o->out, coupled_progress, &w0};
    const int rc = cpl_synth_coupled(&c, s, &T, err, sizeof err);
    /* the progress line ends once the run has sampled (a failed step breaks it at once) */
    if (rc == CPL_E_NOCONV) fprintf(stderr, "\nelevsim synth: %s\n", err);
    if (!rc || rc == CPL_E_NOCONV || rc == CPL_E_IO) fprintf(stderr, "\n");
    if (rc && rc != CPL_E_NOCONV) fprintf(stderr, "elevsim synth: %s\n", err);
    if (rc) return 1;
    printf("elevsim synth: coupled run of %s, %.3f s in %.1f s wall\n", o->coupled, T,
           cmd_wall_s() - w0);
    return 0;
}

int cmd_synth(int argc, char **argv)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 1;
    mdl_synth_spec s;
    mdl_synth_spec_default(&s);
    opts o = {.filling = "direct-flow"};
    int rc = parse_opts(ctx, argc, argv, &s, &o);
    if (!rc && o.coupled) rc = synth_coupled(&s, &o);
    else if (!rc && mdl_synth_write(ctx, &s, o.out)) {
        fprintf(stderr, "elevsim synth: %s\n", mdl_ctx_errmsg(ctx));
        rc = 1;
    } else if (!rc) printf("elevsim synth: wrote %s\n", o.out);
    mdl_ctx_free(&ctx);
    return rc < 0 ? 0 : rc;
}
