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
#include <mdl/bucket.h>
#include <mdl/cfg.h>
#include <mdl/duty.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
    double power_W, speed_m_s, margin_min, defl_max_m, tight_max_N;
} sweep_pt;

/* One run: start at the synchronous belt speed, hold f, apply the load every 10 ms, for dur,
 * and on while the figures are not steady: the mean power of the last quarter differs from the
 * quarter before by more than 1 % (up to 4 x dur). Power and speed are averaged over the second
 * half of the run, the extremes taken after its first fifth. *steady: 0 when it never settled.
 * Returns 0 or 1 (message printed). */
static int one_run(const drive_params *p, double f, const drive_analytic_load *l, double dur, sweep_pt *o,
                   int *steady)
{
    drive_ctx *c = NULL;
    double w_sync = 2 * M_PI * f / (p->motor_poles / 2.0) / p->gear_ratio;
    int rc = drive_ctx_create(p, &c);
    if (!rc) rc = drive_set_initial_speed(c, w_sync * p->drum_radius_m);
    if (!rc) rc = drive_ctx_init(c);
    double ts[1] = {0}, fs[1] = {f};
    if (!rc) rc = drive_set_schedule(c, 1, ts, fs);
    *o = (sweep_pt){0, 0, INFINITY, 0, 0};
    const int nk0 = (int)(dur / 0.01 + 0.5), nmax = 4 * nk0;
    double *P = malloc((nmax + 1) * sizeof *P), *V = malloc((nmax + 1) * sizeof *V);
    if (!P || !V) rc = 1;
    int nk = nk0, k = 1;
    *steady = 0;
    for (;;) {
        for (; !rc && k <= nk; k++) {
            if (l) drive_load_apply(c, l);
            rc = drive_advance_to(c, 0.01 * k);
            drive_outputs q;
            drive_get_outputs(c, &q);
            P[k] = q.power_W, V[k] = q.belt_speed_m_s;
            if (k > nk0 / 5) { /* after the first transient */
                if (q.slip_margin < o->margin_min) o->margin_min = q.slip_margin;
                if (fabs(q.deflection_max_m) > o->defl_max_m) o->defl_max_m = fabs(q.deflection_max_m);
                if (q.tension_tight_N > o->tight_max_N) o->tight_max_N = q.tension_tight_N;
            }
        }
        if (rc) break;
        double a3 = 0, a4 = 0;
        const int q1 = nk / 2, q2 = 3 * nk / 4;
        for (int i = q1 + 1; i <= q2; i++) a3 += P[i] / (q2 - q1);
        for (int i = q2 + 1; i <= nk; i++) a4 += P[i] / (nk - q2);
        if (fabs(a4 - a3) <= 0.01 * fabs(a4)) {
            *steady = 1;
            break;
        }
        if (nk + nk0 > nmax) break;
        nk += nk0;
    }
    if (rc) fprintf(stderr, "elevsim sweep: f = %g Hz: %s\n", f, c ? drive_ctx_errmsg(c) : "out of memory");
    int nav = 0;
    for (int i = nk / 2 + 1; !rc && i <= nk; i++) o->power_W += P[i], o->speed_m_s += V[i], nav++;
    o->power_W /= nav ? nav : 1;
    o->speed_m_s /= nav ? nav : 1;
    free(P), free(V);
    drive_ctx_free(&c);
    return rc ? 1 : 0;
}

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

enum { NF_MAX = 256 };

/* a run's length at f: dur, or one belt loop at the synchronous speed where that is longer */
static double run_s(const drive_params *p, double dur, double f)
{
    return fmax(dur, p->belt_length_m / mdl_duty_belt_speed(p, f, 0));
}

int cmd_sweep(int argc, char **argv)
{
    const char *machine = NULL, *out = "out", *case_path = NULL, *material = NULL, *flist = NULL;
    double f0 = NAN, kphi = 0.6, Vk = NAN, rho = NAN, dlim = NAN, Tmax = NAN, dur = 0.8, Q = NAN;
    double A0 = NAN, A1 = NAN, dA = NAN;
    int speeds = 1, takeup = 1;
    if (argc > 1 && !strcmp(argv[1], "discharge")) return sweep_discharge(argc - 1, argv + 1);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        double *dst = !strcmp(a, "--frequency-Hz") ? &f0 : !strcmp(a, "--filling-factor") ? &kphi
                    : !strcmp(a, "--bucket-volume-m3") ? &Vk : !strcmp(a, "--bulk-density-kg-m3") ? &rho
                    : !strcmp(a, "--deflection-limit-m") ? &dlim : !strcmp(a, "--max-tension-N") ? &Tmax
                    : !strcmp(a, "--takeup-min-N") ? &A0 : !strcmp(a, "--takeup-max-N") ? &A1
                    : !strcmp(a, "--takeup-step-N") ? &dA : !strcmp(a, "--duration-s") ? &dur
                    : !strcmp(a, "--mass-rate-t-h") ? &Q : NULL;
        if (dst && i + 1 < argc) {
            char *end;
            *dst = strtod(argv[++i], &end);
            if (*end || !isfinite(*dst)) return fprintf(stderr, "elevsim sweep: %s %s: not a number\n", a, argv[i]), 2;
        } else if (!strcmp(a, "--machine") && i + 1 < argc) machine = argv[++i];
        else if (!strcmp(a, "--case") && i + 1 < argc) case_path = argv[++i];
        else if (!strcmp(a, "--material") && i + 1 < argc) material = argv[++i];
        else if (!strcmp(a, "--frequencies-Hz") && i + 1 < argc) flist = argv[++i];
        else if (!strcmp(a, "--frequencies") && i + 1 < argc) {
            cmd_opt_deprecated("elevsim sweep", "--frequencies", "--frequencies-Hz");
            flist = argv[++i];
        } else if ((!strcmp(a, "--out") || !strcmp(a, "-o")) && i + 1 < argc) out = argv[++i];
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) return usage(stdout), 0;
        else if (!strcmp(a, "--no-speeds")) speeds = 0;
        else if (!strcmp(a, "--no-takeup")) takeup = 0;
        else return usage(stderr), 2;
    }
    if (!(dur > 0.05)) return usage(stderr), 2;
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char path[PATH_MAX + 64], err[512]; /* room for a plot's name after the output directory */
    drive_params p;
    mdl_cfg *cc = NULL;
    mdl_node *croot = NULL, *cload = NULL;
    if (case_path) { /* a drive case: its machine, overrides and load */
        const char *mn = NULL;
        if (mdl_cfg_open(m, case_path, &cc) ||
            mdl_node_get_string(m, (croot = mdl_cfg_root(cc)), "machine", NULL, &mn)) {
            fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m));
            mdl_cfg_close(&cc), mdl_ctx_free(&m);
            return 1;
        }
        if (!machine) machine = mn;
        cload = mdl_node_child(croot, "load");
    }
    if (!machine) machine = "validation-elevator";
    if (mdl_machine_path_from(m, case_path, machine, path, sizeof path) || mdl_machine_load(m, path, &p)) {
        fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m));
        mdl_cfg_close(&cc), mdl_ctx_free(&m);
        return 1;
    }
    char abs_path[PATH_MAX]; /* the machine file named absolute in what follows */
    if (realpath(path, abs_path) && strlen(abs_path) < sizeof path)
        snprintf(path, sizeof path, "%s", abs_path);
    mdl_node *ov = croot ? mdl_node_child(croot, "overrides") : NULL;
    for (size_t i = 0; ov && i < mdl_node_len(ov); i++) {
        const char *key;
        mdl_node *v = mdl_node_at(ov, i, &key);
        double x;
        char wb[512];
        if (mdl_node_as_double(m, v, key, &x) ||
            mdl_machine_override(m, &p, key, x, mdl_node_where(v, wb, sizeof wb))) {
            fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m));
            mdl_cfg_close(&cc), mdl_ctx_free(&m);
            return 1;
        }
    }
    /* frequencies: listed, or the converter's range in 5 Hz steps */
    double F[NF_MAX];
    int nf = 0;
    if (flist) {
        if ((nf = parse_freqs(flist, F, NF_MAX)) <= 0) {
            fprintf(stderr, "elevsim sweep: --frequencies-Hz '%s': a list of positive numbers "
                    "(20,40,60)\n", flist);
            mdl_cfg_close(&cc), mdl_ctx_free(&m);
            return 2;
        }
    } else {
        for (double f = fmax(p.vfd_f_min_Hz, 5); f <= p.vfd_f_max_Hz + 1e-9 && nf < NF_MAX; f += 5)
            F[nf++] = f;
    }
    for (int i = 0; i < nf; i++)
        if (F[i] < p.vfd_f_min_Hz || F[i] > p.vfd_f_max_Hz) {
            fprintf(stderr, "elevsim sweep: %g Hz: outside the converter's range %g .. %g Hz "
                    "(%s: vfd.f_min_Hz, vfd.f_max_Hz)\n", F[i], p.vfd_f_min_Hz, p.vfd_f_max_Hz,
                    path);
            mdl_cfg_close(&cc), mdl_ctx_free(&m);
            return 2;
        }
    if (isnan(f0)) f0 = p.vfd_f_rated_Hz;
    if (f0 < p.vfd_f_min_Hz || f0 > p.vfd_f_max_Hz) {
        fprintf(stderr, "elevsim sweep: --frequency-Hz %g: outside the converter's range %g .. %g "
                "Hz\n", f0, p.vfd_f_min_Hz, p.vfd_f_max_Hz);
        mdl_cfg_close(&cc), mdl_ctx_free(&m);
        return 2;
    }
    /* limits and take-up range from the machine: a span deflection of H / 320, a belt
     * tension of six times the take-up force, take-up forces 0.1 .. 1.5 x the machine's */
    const double Fa = drive_takeup_force(&p, 0.0);
    if (isnan(dlim)) dlim = p.head_height_m / 320;
    if (isnan(Tmax)) Tmax = 6 * Fa;
    if (isnan(A0)) A0 = 0.1 * Fa;
    if (isnan(A1)) A1 = 1.5 * Fa;
    if (isnan(dA)) dA = 0.1 * Fa;
    if (!(dA > 0) || !(A1 >= A0)) {
        mdl_cfg_close(&cc), mdl_ctx_free(&m);
        return usage(stderr), 2;
    }
    /* the load: the case's section, else the options over the machine's bucket */
    const double slip = mdl_duty_rated_slip(m, path);
    if (!cload) {
        if (material) {
            mdl_bulk_material bm;
            if (mdl_bulk_material_find(m, NULL, material, &bm)) {
                fprintf(stderr, "elevsim sweep: --material: %s\n", mdl_ctx_errmsg(m));
                mdl_cfg_close(&cc), mdl_ctx_free(&m);
                return 2;
            }
            if (isnan(rho)) rho = bm.bulk_density_kg_m3;
        }
        if (isnan(Vk)) {
            mdl_bucket b;
            if (!mdl_bucket_of_machine(m, path, &b)) mdl_bucket_volumes(m, &b, NULL, &Vk);
        }
    }
    const int loaded = cload || (rho > 0 && Vk > 0);
    mkdir(out, 0777);
    char out_abs[PATH_MAX]; /* the outputs are named absolute, as run's and fill's */
    if (realpath(out, out_abs)) out = out_abs;
    double w0 = cmd_wall_s();
    int rc = 0;
    /* the load at frequency f: a capacity sets the filling factor at that speed */
    drive_analytic_load Lf[NF_MAX + 1];
    int can[NF_MAX + 1];
    char why[NF_MAX + 1][256];
    for (int i = 0; i <= nf && loaded; i++) {
        const double f = i < nf ? F[i] : f0, v = mdl_duty_belt_speed(&p, f, slip);
        mdl_duty_info info;
        can[i] = 1, why[i][0] = 0;
        if (cload) {
            if (mdl_duty_read_load(m, cload, path, &p, v, &Lf[i], &info)) {
                can[i] = 0;
                snprintf(why[i], sizeof why[i], "%s", mdl_ctx_errmsg(m));
            }
        } else {
            Lf[i] = (drive_analytic_load){kphi, Vk, rho,
                                          isnan(p.deflection_probe_z_m) ? 0.5 * p.head_height_m
                                                                        : p.deflection_probe_z_m,
                                          0.1, 45, 1};
            const double pitch = p.belt_length_m / p.n_buckets;
            if (!isnan(Q) && mdl_duty_filling_factor(m, "--mass-rate-t-h", Q, Vk, pitch, rho, v,
                                                     &Lf[i].filling_factor)) {
                can[i] = 0;
                snprintf(why[i], sizeof why[i], "%s", mdl_ctx_errmsg(m));
            }
        }
    }
    mdl_cfg_close(&cc);
    mdl_ctx_free(&m);
    /* each run lasts at least one belt loop at its synchronous speed */
    double loop_max = 0;
    for (int i = 0; i <= nf; i++)
        loop_max = fmax(loop_max, p.belt_length_m / mdl_duty_belt_speed(&p, i < nf ? F[i] : f0, 0));
    if (dur < loop_max)
        printf("run length %.3g s: raised to one belt loop where that is longer (up to %.3g s)\n",
               dur, loop_max);
    drive_analytic_load L = loaded ? Lf[nf] : (drive_analytic_load){0};
    if (speeds) {
        double v[2][NF_MAX], P[2][NF_MAX];
        int nl = 0;
        if (loaded)
            printf("power vs belt speed (%s; load: k_phi %.2f, %.3g kg per bucket at %g Hz, "
                   "direct-flow drag)\n", machine, L.filling_factor, drive_load_bucket_mass(&L), f0);
        else
            printf("power vs belt speed (%s; empty only: give --case, --material or "
                   "--bulk-density-kg-m3 for the loaded runs)\n", machine);
        printf("  f [Hz]  v_empty [m/s]  P_empty [W]  v_loaded [m/s]  P_loaded [W]\n");
        for (int i = 0; i < nf && !rc; i++) {
            sweep_pt a, b = {0};
            int sa = 1, sb = 1;
            rc |= one_run(&p, F[i], NULL, run_s(&p, dur, F[i]), &a, &sa);
            v[0][i] = a.speed_m_s, P[0][i] = a.power_W;
            if (loaded && can[i]) {
                rc |= one_run(&p, F[i], &Lf[i], run_s(&p, dur, F[i]), &b, &sb);
                v[1][nl] = b.speed_m_s, P[1][nl++] = b.power_W;
                printf("  %6.0f  %13.3f  %11.2f  %14.3f  %12.2f%s\n", F[i], a.speed_m_s, a.power_W,
                       b.speed_m_s, b.power_W, sa && sb ? "" : "  (not steady within 4 loops)");
            } else {
                printf("  %6.0f  %13.3f  %11.2f  %s%s\n", F[i], a.speed_m_s, a.power_W,
                       loaded ? why[i] : "", sa ? "" : "  (not steady within 4 loops)");
            }
            cmd_progress(5.0, "sweep: %d / %d speeds", i + 1, nf);
        }
        plot_series s[2] = {{v[0], P[0], (size_t)nf, "empty", 2},
                            {v[1], P[1], (size_t)nl, "analytic load", 2}};
        snprintf(path, sizeof path, "%s/sweep-power-vs-speed.png", out);
        if (!rc && plot_png(path, "electric input vs belt speed", "belt speed [m/s]",
                            "power [W]", s, nl > 0 ? 2 : 1, err, sizeof err) == 0)
            printf("  wrote %s\n", path);
    }
    if (takeup && !rc && loaded && !can[nf]) {
        printf("take-up sizing at %g Hz: %s\n", f0, why[nf]);
        takeup = 0;
    }
    if (takeup && !rc) {
        int n = (int)floor((A1 - A0) / dA + 1e-9) + 1;
        double *A = malloc(n * sizeof *A), *D = malloc(n * sizeof *D), *Mg = malloc(n * sizeof *Mg);
        double lo = NAN, hi = NAN;
        printf("take-up sizing at %g Hz %s (deflection limit %g m, tension limit %g N)\n", f0,
               loaded ? "with the analytic load" : "empty", dlim, Tmax);
        printf("  F_A [N]  slip margin  max deflection [m]  max tight tension [N]  ok\n");
        for (int i = 0; i < n && !rc; i++) {
            drive_params q = p;
            q.takeup = "gravity";
            q.takeup_force_N = A0 + i * dA;
            sweep_pt r;
            int sr = 1;
            rc |= one_run(&q, f0, loaded ? &L : NULL, run_s(&p, dur, f0), &r, &sr);
            int ok = r.margin_min > 0 && r.defl_max_m < dlim && r.tight_max_N < Tmax;
            if (ok && isnan(lo)) lo = q.takeup_force_N;
            if (ok) hi = q.takeup_force_N;
            A[i] = q.takeup_force_N, D[i] = r.defl_max_m, Mg[i] = r.margin_min;
            printf("  %7.1f  %11.3f  %18.4g  %21.2f  %s%s\n", A[i], r.margin_min, r.defl_max_m, r.tight_max_N,
                   ok ? "yes" : "no", sr ? "" : "  (not steady within 4 loops)");
        }
        if (isnan(lo)) printf("  no take-up force in [%g, %g] N meets all three limits\n", A0, A1);
        else printf("  feasible take-up force: %g .. %g N (step %g N)\n", lo, hi, dA);
        plot_series s1 = {A, D, (size_t)n, NULL, 2}, s2 = {A, Mg, (size_t)n, NULL, 2};
        snprintf(path, sizeof path, "%s/sweep-takeup-deflection.png", out);
        if (!rc && !plot_png(path, "max up-leg deflection vs take-up force", "take-up force [N]", "deflection [m]",
                             &s1, 1, err, sizeof err))
            printf("  wrote %s\n", path);
        snprintf(path, sizeof path, "%s/sweep-takeup-slip-margin.png", out);
        if (!rc && !plot_png(path, "slip margin on the drive drum vs take-up force", "take-up force [N]",
                             "1 - ln(T1/T2)/(mu theta)", &s2, 1, err, sizeof err))
            printf("  wrote %s\n", path);
        free(A);
        free(D);
        free(Mg);
    }
    printf("sweep done in %.1f s wall\n", cmd_wall_s() - w0);
    return rc;
}
