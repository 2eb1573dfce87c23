/* elevsim sweep: stand-alone drive-train sweeps on a machine (no particles).
 *  1. power vs belt speed over the converter's frequencies (its range in 5 Hz steps: on the
 *     validation elevator the 17 of Table 8.1), empty and with the analytic load (content
 *     weight + direct-flow drag, drive/load.h);
 *  2. take-up sizing at one frequency and load: the take-up forces for which the belt does not
 *     slip on the drive drum (slip margin > 0), the up-leg deflection stays under a limit and the
 *     tight-side tension under the belt's allowance.
 * Prints tables and writes PNG plots (docs/drive.md).
 *  3. `elevsim sweep discharge ...`: the coupled single-bucket discharge test over the speeds of
 *     Table 8.1 (sweep_discharge.c, docs/analyses.md). */
#include "cmd.h"
#include "cmd_opts.h"
#include "plot.h"
#include "sweep_discharge.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <drive/drive.h>
#include <mdl/drive_sweep.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* On stdout for --help, on stderr after a usage error. */
static void usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim sweep [--machine NAME|FILE] [--case DRIVE_CASE]\n"
            "                     [--frequencies-Hz F,F,...] [--frequency-Hz F]\n"
            "                     [--filling-factor K | --mass-rate-t-h Q] [--bucket-volume-m3 V]\n"
            "                     [--bulk-density-kg-m3 RHO | --material NAME]\n"
            "                     [--deflection-limit-m D] [--max-tension-N T] [--takeup-min-N A]\n"
            "                     [--takeup-max-N B] [--takeup-step-N S] [--duration-s T]\n"
            "                     [-o|--out DIR] [--no-speeds] [--no-takeup] [--help] [--version]\n"
            "       elevsim sweep discharge [--help]   (coupled single-bucket discharge sweep)\n"
            "  Frequencies: the converter's range in 5 Hz steps unless listed (--frequencies-Hz);\n"
            "  --frequency-Hz is the take-up sizing's (default: the converter's rated frequency).\n"
            "  Each run lasts at least one belt loop. The load: a drive case's `load:` section\n"
            "  (--case, which also names the machine) or the options; the bucket volume defaults\n"
            "  to the machine's bucket, the bulk density to the material's from the bulk\n"
            "  materials library (--material). The older spelling --frequencies still works for\n"
            "  one release (with a warning). Conventions: docs/command-line.md.\n");
}

/* "20,25,30" into f (at most nmax); the count, or -1 */
static int parse_freqs(const char *t, double *f, int nmax)
{
    int n = 0;
    while (*t && n < nmax) {
        char *end;
        f[n] = strtod(t, &end);
        if (end == t || !isfinite(f[n]) || !(f[n] > 0)) return -1;
        n++;
        t = end;
        if (*t == ',') t++;
        else if (*t) return -1;
    }
    return *t ? -1 : n;
}

enum { NF_MAX = MDL_DRIVE_SWEEP_MAX_FREQ };

typedef struct {
    const char *machine, *out, *case_path, *material, *flist;
    double f0, kphi, Vk, rho, dlim, Tmax, dur, Q, A0, A1, dA;
    int speeds, takeup;
} opts;

/* The options into o: 0; -1 after --help; 2 after a usage error (printed). */
static int parse_opts(int argc, char **argv, opts *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        double *dst = !strcmp(a, "--frequency-Hz") ? &o->f0 : !strcmp(a, "--filling-factor") ? &o->kphi
                    : !strcmp(a, "--bucket-volume-m3") ? &o->Vk : !strcmp(a, "--bulk-density-kg-m3") ? &o->rho
                    : !strcmp(a, "--deflection-limit-m") ? &o->dlim : !strcmp(a, "--max-tension-N") ? &o->Tmax
                    : !strcmp(a, "--takeup-min-N") ? &o->A0 : !strcmp(a, "--takeup-max-N") ? &o->A1
                    : !strcmp(a, "--takeup-step-N") ? &o->dA : !strcmp(a, "--duration-s") ? &o->dur
                    : !strcmp(a, "--mass-rate-t-h") ? &o->Q : NULL;
        if (dst && i + 1 < argc) {
            char *end;
            *dst = strtod(argv[++i], &end);
            if (*end || !isfinite(*dst)) return fprintf(stderr, "elevsim sweep: %s %s: not a number\n", a, argv[i]), 2;
        } else if (!strcmp(a, "--machine") && i + 1 < argc) o->machine = argv[++i];
        else if (!strcmp(a, "--case") && i + 1 < argc) o->case_path = argv[++i];
        else if (!strcmp(a, "--material") && i + 1 < argc) o->material = argv[++i];
        else if (!strcmp(a, "--frequencies-Hz") && i + 1 < argc) o->flist = argv[++i];
        else if (!strcmp(a, "--frequencies") && i + 1 < argc) {
            cmd_opt_deprecated("elevsim sweep", "--frequencies", "--frequencies-Hz");
            o->flist = argv[++i];
        } else if ((!strcmp(a, "--out") || !strcmp(a, "-o")) && i + 1 < argc) o->out = argv[++i];
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) return usage(stdout), -1;
        else if (!strcmp(a, "--no-speeds")) o->speeds = 0;
        else if (!strcmp(a, "--no-takeup")) o->takeup = 0;
        else return usage(stderr), 2;
    }
    if (!(o->dur > 0.05)) return usage(stderr), 2;
    return 0;
}

/* The sweep of the options: machine, frequencies, take-up range and load. 0, or the exit
 * status after a message. */
static int setup(mdl_ctx *m, const opts *o, mdl_drive_sweep **sw)
{
    double F[NF_MAX];
    int nf = 0;
    if (mdl_drive_sweep_create(m, o->case_path, o->machine, sw))
        return fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m)), 1;
    if (o->flist && (nf = parse_freqs(o->flist, F, NF_MAX)) <= 0)
        return fprintf(stderr, "elevsim sweep: --frequencies-Hz '%s': a list of positive numbers "
                       "(20,40,60)\n", o->flist), 2;
    if (mdl_drive_sweep_set_frequencies(*sw, F, nf, o->f0))
        return fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m)), 2;
    if (mdl_drive_sweep_set_takeup(*sw, o->dlim, o->Tmax, o->A0, o->A1, o->dA))
        return usage(stderr), 2;
    if (mdl_drive_sweep_set_load(*sw, o->material, o->kphi, o->Vk, o->rho, o->Q))
        return fprintf(stderr, "elevsim sweep: --material: %s\n", mdl_ctx_errmsg(m)), 2;
    return 0;
}

static const char *steady_note(int steady) { return steady ? "" : "  (not steady within 4 loops)"; }

/* One run of the speed sweep: 0, or 1 after a message. */
static int run_speed(mdl_ctx *m, const mdl_drive_sweep *sw, int i, int loaded, double dur,
                     mdl_drive_sweep_point *pt)
{
    if (!mdl_drive_sweep_run_speed(sw, i, loaded, dur, pt)) return 0;
    fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m));
    return 1;
}

/* Power vs belt speed, empty and loaded, as a table and a plot. 0, or 1 after a failed run. */
static int speeds(mdl_ctx *m, const mdl_drive_sweep *sw, const opts *o, const char *machine,
                  const char *out)
{
    const int nf = mdl_drive_sweep_n_frequencies(sw), loaded = mdl_drive_sweep_loaded(sw);
    const char *why;
    const drive_analytic_load *L = mdl_drive_sweep_load(sw, nf, &why);
    double v[2][NF_MAX], P[2][NF_MAX];
    int nl = 0, rc = 0;
    if (loaded)
        printf("power vs belt speed (%s; load: k_phi %.2f, %.3g kg per bucket at %g Hz, "
               "direct-flow drag)\n", machine, L->filling_factor, drive_load_bucket_mass(L),
               mdl_drive_sweep_frequency(sw, nf));
    else
        printf("power vs belt speed (%s; empty only: give --case, --material or "
               "--bulk-density-kg-m3 for the loaded runs)\n", machine);
    printf("  f [Hz]  v_empty [m/s]  P_empty [W]  v_loaded [m/s]  P_loaded [W]\n");
    for (int i = 0; i < nf && !rc; i++) {
        const double f = mdl_drive_sweep_frequency(sw, i);
        mdl_drive_sweep_point a, b = {.steady = 1};
        rc |= run_speed(m, sw, i, 0, o->dur, &a);
        v[0][i] = a.speed_m_s, P[0][i] = a.power_W;
        mdl_drive_sweep_load(sw, i, &why);
        if (loaded && !why) {
            rc |= run_speed(m, sw, i, 1, o->dur, &b);
            v[1][nl] = b.speed_m_s, P[1][nl++] = b.power_W;
            printf("  %6.0f  %13.3f  %11.2f  %14.3f  %12.2f%s\n", f, a.speed_m_s, a.power_W,
                   b.speed_m_s, b.power_W, steady_note(a.steady && b.steady));
        } else {
            printf("  %6.0f  %13.3f  %11.2f  %s%s\n", f, a.speed_m_s, a.power_W,
                   loaded ? why : "", steady_note(a.steady));
        }
        cmd_progress(5.0, "sweep: %d / %d speeds", i + 1, nf);
    }
    plot_series s[2] = {{v[0], P[0], (size_t)nf, "empty", 2},
                        {v[1], P[1], (size_t)nl, "analytic load", 2}};
    char path[PATH_MAX + 64], err[512];
    snprintf(path, sizeof path, "%s/sweep-power-vs-speed.png", out);
    if (!rc && plot_png(path, "electric input vs belt speed", "belt speed [m/s]", "power [W]", s,
                        nl > 0 ? 2 : 1, err, sizeof err) == 0)
        printf("  wrote %s\n", path);
    return rc;
}

/* The take-up sizing at f0 as a table and two plots. 0, or 1 after a failed run. */
static int takeup(mdl_ctx *m, const mdl_drive_sweep *sw, const opts *o, const char *out)
{
    const int n = mdl_drive_sweep_n_takeup(sw), loaded = mdl_drive_sweep_loaded(sw);
    const double f0 = mdl_drive_sweep_frequency(sw, mdl_drive_sweep_n_frequencies(sw));
    double dlim, Tmax, A0, A1, dA;
    mdl_drive_sweep_get_takeup(sw, &dlim, &Tmax, &A0, &A1, &dA);
    double *A = malloc(n * sizeof *A), *D = malloc(n * sizeof *D), *Mg = malloc(n * sizeof *Mg);
    int *okv = calloc(n, sizeof *okv);
    mdl_interval *iv = malloc(((n + 1) / 2 + 1) * sizeof *iv);
    int rc = !A || !D || !Mg || !okv || !iv;
    const drive_params *p = mdl_drive_sweep_machine(sw);
    printf("take-up sizing at %g Hz %s (deflection limit %g m, tension limit %g N, travel "
           "%g .. %g mm)\n", f0, loaded ? "with the analytic load" : "empty", dlim, Tmax,
           1e3 * p->takeup_travel_min_m, 1e3 * p->takeup_travel_max_m);
    printf("  F_A [N]  slip margin  max deflection [m]  max tight tension [N]  travel [mm]     "
           "ok\n");
    for (int i = 0; i < n && !rc; i++) {
        mdl_drive_sweep_point r;
        int ok;
        if (mdl_drive_sweep_run_takeup(sw, i, o->dur, &r, &A[i], &ok))
            rc = 1, fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m));
        char why[128];
        mdl_drive_sweep_fails_format(r.fails, why, sizeof why);
        okv[i] = ok;
        D[i] = r.defl_max_m, Mg[i] = r.margin_min;
        if (r.fails & MDL_SWEEP_FAIL_NOCONV)
            printf("  %7.1f  no: the drive refused or failed (%s)\n", A[i], mdl_ctx_errmsg(m));
        else
            printf("  %7.1f  %11.3f  %18.4g  %21.2f  %7.1f .. %5.1f  %s%s%s\n", A[i],
                   r.margin_min, r.defl_max_m, r.tight_max_N, 1e3 * r.travel_min_m,
                   1e3 * r.travel_max_m, ok ? "yes" : "no: ", why, steady_note(r.steady));
    }
    const int niv = rc ? 0 : mdl_feasible_intervals(A, okv, n, iv);
    char set[1024];
    mdl_intervals_format(iv, niv, "N", set, sizeof set);
    if (!rc && niv == 0)
        printf("  no take-up force in [%g, %g] N meets the limits\n", A0, A1);
    else if (!rc)
        printf("  feasible take-up force: %s (step %g N%s)\n", set, dA,
               niv > 1 ? "; the set has gaps: the forces between fail" : "");
    plot_series s1 = {A, D, (size_t)n, NULL, 2}, s2 = {A, Mg, (size_t)n, NULL, 2};
    char path[PATH_MAX + 64], err[512];
    snprintf(path, sizeof path, "%s/sweep-takeup-deflection.png", out);
    if (!rc && !plot_png(path, "max up-leg deflection vs take-up force", "take-up force [N]",
                         "deflection [m]", &s1, 1, err, sizeof err))
        printf("  wrote %s\n", path);
    snprintf(path, sizeof path, "%s/sweep-takeup-slip-margin.png", out);
    if (!rc && !plot_png(path, "slip margin on the drive drum vs take-up force",
                         "take-up force [N]", "1 - ln(T1/T2)/(mu theta)", &s2, 1, err, sizeof err))
        printf("  wrote %s\n", path);
    free(A), free(D), free(Mg), free(okv), free(iv);
    return rc;
}

/* Both sweeps of the options. */
static int run(mdl_ctx *m, const mdl_drive_sweep *sw, const opts *o, const char *machine)
{
    const int nf = mdl_drive_sweep_n_frequencies(sw);
    mkdir(o->out, 0777);
    char out_abs[PATH_MAX]; /* the outputs are named absolute, as run's and fill's */
    const char *out = realpath(o->out, out_abs) ? out_abs : o->out;
    const double w0 = cmd_wall_s();
    double loop_max = 0; /* each run lasts at least one belt loop at its synchronous speed */
    for (int i = 0; i <= nf; i++)
        loop_max = fmax(loop_max, mdl_drive_sweep_run_s(sw, 0, mdl_drive_sweep_frequency(sw, i)));
    if (o->dur < loop_max)
        printf("run length %.3g s: raised to one belt loop where that is longer (up to %.3g s)\n",
               o->dur, loop_max);
    int rc = o->speeds ? speeds(m, sw, o, machine, out) : 0;
    const char *why;
    mdl_drive_sweep_load(sw, nf, &why);
    int tk = o->takeup && !rc;
    if (tk && why) printf("take-up sizing at %g Hz: %s\n", mdl_drive_sweep_frequency(sw, nf), why);
    if (tk && !why) rc = takeup(m, sw, o, out);
    printf("sweep done in %.1f s wall\n", cmd_wall_s() - w0);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
    if (argc > 1 && !strcmp(argv[1], "discharge")) return sweep_discharge(argc - 1, argv + 1);
    opts o = {.out = "out", .f0 = NAN, .kphi = 0.6, .Vk = NAN, .rho = NAN, .dlim = NAN,
              .Tmax = NAN, .dur = 0.8, .Q = NAN, .A0 = NAN, .A1 = NAN, .dA = NAN, .speeds = 1,
              .takeup = 1};
    int rc = parse_opts(argc, argv, &o);
    if (rc) return rc < 0 ? 0 : rc;
    mdl_ctx *m = NULL;
    if (mdl_ctx_create(&m)) return 1;
    mdl_drive_sweep *sw = NULL;
    rc = setup(m, &o, &sw);
    if (!rc) rc = run(m, sw, &o, mdl_drive_sweep_machine_name(sw));
    mdl_drive_sweep_free(&sw);
    mdl_ctx_free(&m);
    return rc;
}
