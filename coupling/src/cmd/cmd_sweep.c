/* elevsim sweep: stand-alone drive-train sweeps on a machine (no particles).
 *  1. power vs belt speed over the 17 converter frequencies of Table 8.1, empty and with the
 *     analytic load (content weight + direct-flow drag, drive/load.h);
 *  2. take-up sizing at one frequency and load: the take-up forces for which the belt does not
 *     slip on the drive drum (slip margin > 0), the up-leg deflection stays under a limit and the
 *     tight-side tension under the belt's allowance.
 * Prints tables and writes PNG plots (docs/drive.md).
 *  3. `elevsim sweep discharge ...`: the coupled single-bucket discharge test over the speeds of
 *     Table 8.1 (sweep_discharge.c, docs/analyses.md). */
#include "cmd.h"
#include "plot.h"
#include "sweep_discharge.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <drive/drive.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
    double power_W, speed_m_s, margin_min, defl_max_m, tight_max_N;
} sweep_pt;

/* One run: start at the synchronous belt speed, hold f, apply the load every 10 ms; averages over
 * the second half. Returns 0 or 1 (message printed). */
static int one_run(const drive_params *p, double f, const drive_analytic_load *l, double dur, sweep_pt *o)
{
    drive_ctx *c = NULL;
    double w_sync = 2 * M_PI * f / (p->motor_poles / 2.0) / p->gear_ratio;
    int rc = drive_ctx_create(p, &c);
    if (!rc) rc = drive_set_initial_speed(c, w_sync * p->drum_radius_m);
    if (!rc) rc = drive_ctx_init(c);
    double ts[1] = {0}, fs[1] = {f};
    if (!rc) rc = drive_set_schedule(c, 1, ts, fs);
    *o = (sweep_pt){0, 0, INFINITY, 0, 0};
    int nav = 0, nk = (int)(dur / 0.01 + 0.5);
    for (int k = 1; !rc && k <= nk; k++) {
        if (l) drive_load_apply(c, l);
        rc = drive_advance_to(c, 0.01 * k);
        drive_outputs q;
        drive_get_outputs(c, &q);
        if (k > nk / 2) {
            o->power_W += q.power_W;
            o->speed_m_s += q.belt_speed_m_s;
            nav++;
        }
        if (k > nk / 5) { /* after the first transient */
            if (q.slip_margin < o->margin_min) o->margin_min = q.slip_margin;
            if (fabs(q.deflection_max_m) > o->defl_max_m) o->defl_max_m = fabs(q.deflection_max_m);
            if (q.tension_tight_N > o->tight_max_N) o->tight_max_N = q.tension_tight_N;
        }
    }
    if (rc) fprintf(stderr, "elevsim sweep: f = %g Hz: %s\n", f, c ? drive_ctx_errmsg(c) : "out of memory");
    o->power_W /= nav ? nav : 1;
    o->speed_m_s /= nav ? nav : 1;
    drive_ctx_free(&c);
    return rc ? 1 : 0;
}

/* On stdout for --help, on stderr after a usage error. */
static void usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim sweep [--machine NAME|FILE] [--frequency-Hz F] [--filling-factor K]\n"
            "                     [--bucket-volume-m3 V] [--bulk-density-kg-m3 RHO] [--deflection-limit-m D]\n"
            "                     [--max-tension-N T] [--takeup-min-N A] [--takeup-max-N B] [--takeup-step-N S]\n"
            "                     [--duration-s T] [-o|--out DIR] [--no-speeds] [--no-takeup]\n"
            "                     [--help] [--version]\n"
            "       elevsim sweep discharge [--help]   (coupled single-bucket discharge sweep)\n");
}

int cmd_sweep(int argc, char **argv)
{
    const char *machine = "validation-elevator", *out = "out";
    double f0 = 50, kphi = 0.6, Vk = 3.5e-4, rho = 1070, dlim = 0.005, Tmax = 1200, dur = 0.8;
    double A0 = 20, A1 = 300, dA = 20;
    int speeds = 1, takeup = 1;
    if (argc > 1 && !strcmp(argv[1], "discharge")) return sweep_discharge(argc - 1, argv + 1);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        double *dst = !strcmp(a, "--frequency-Hz") ? &f0 : !strcmp(a, "--filling-factor") ? &kphi
                    : !strcmp(a, "--bucket-volume-m3") ? &Vk : !strcmp(a, "--bulk-density-kg-m3") ? &rho
                    : !strcmp(a, "--deflection-limit-m") ? &dlim : !strcmp(a, "--max-tension-N") ? &Tmax
                    : !strcmp(a, "--takeup-min-N") ? &A0 : !strcmp(a, "--takeup-max-N") ? &A1
                    : !strcmp(a, "--takeup-step-N") ? &dA : !strcmp(a, "--duration-s") ? &dur : NULL;
        if (dst && i + 1 < argc) {
            char *end;
            *dst = strtod(argv[++i], &end);
            if (*end || !isfinite(*dst)) return fprintf(stderr, "elevsim sweep: %s %s: not a number\n", a, argv[i]), 2;
        } else if (!strcmp(a, "--machine") && i + 1 < argc) machine = argv[++i];
        else if ((!strcmp(a, "--out") || !strcmp(a, "-o")) && i + 1 < argc) out = argv[++i];
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) return usage(stdout), 0;
        else if (!strcmp(a, "--no-speeds")) speeds = 0;
        else if (!strcmp(a, "--no-takeup")) takeup = 0;
        else return usage(stderr), 2;
    }
    if (!(dA > 0) || !(A1 >= A0) || !(dur > 0.05)) return usage(stderr), 2;
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char path[4096], err[512];
    drive_params p;
    if (mdl_machine_path(m, machine, path, sizeof path) || mdl_machine_load(m, path, &p)) {
        fprintf(stderr, "elevsim sweep: %s\n", mdl_ctx_errmsg(m));
        mdl_ctx_free(&m);
        return 1;
    }
    mdl_ctx_free(&m);
    mkdir(out, 0777);
    drive_analytic_load L = {kphi, Vk, rho, 0.35, 0.1, 45, 1};
    double w0 = cmd_wall_s();
    int rc = 0;
    if (speeds) {
        static const double F[17] = {20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100};
        double v[2][17], P[2][17];
        printf("power vs belt speed (%s; load: k_phi %.2f, %.3g kg per bucket, direct-flow drag)\n", machine, kphi,
               drive_load_bucket_mass(&L));
        printf("  f [Hz]  v_empty [m/s]  P_empty [W]  v_loaded [m/s]  P_loaded [W]\n");
        for (int i = 0; i < 17 && !rc; i++) {
            sweep_pt a, b;
            rc |= one_run(&p, F[i], NULL, dur, &a);
            rc |= one_run(&p, F[i], &L, dur, &b);
            v[0][i] = a.speed_m_s, P[0][i] = a.power_W, v[1][i] = b.speed_m_s, P[1][i] = b.power_W;
            printf("  %6.0f  %13.3f  %11.2f  %14.3f  %12.2f\n", F[i], a.speed_m_s, a.power_W, b.speed_m_s, b.power_W);
            cmd_progress(5.0, "sweep: %d / 17 speeds", i + 1);
        }
        plot_series s[2] = {{v[0], P[0], 17, "empty", 2}, {v[1], P[1], 17, "analytic load", 2}};
        snprintf(path, sizeof path, "%s/sweep-power-vs-speed.png", out);
        if (!rc && plot_png(path, "electric input vs belt speed (Table 8.1 frequencies)", "belt speed [m/s]",
                            "power [W]", s, 2, err, sizeof err) == 0)
            printf("  wrote %s\n", path);
    }
    if (takeup && !rc) {
        int n = (int)floor((A1 - A0) / dA + 1e-9) + 1;
        double *A = malloc(n * sizeof *A), *D = malloc(n * sizeof *D), *Mg = malloc(n * sizeof *Mg);
        double lo = NAN, hi = NAN;
        printf("take-up sizing at %g Hz with the analytic load (deflection limit %g m, tension limit %g N)\n", f0,
               dlim, Tmax);
        printf("  F_A [N]  slip margin  max deflection [m]  max tight tension [N]  ok\n");
        for (int i = 0; i < n && !rc; i++) {
            drive_params q = p;
            q.takeup = DRIVE_TAKEUP_GRAVITY;
            q.takeup_force_N = A0 + i * dA;
            sweep_pt r;
            rc |= one_run(&q, f0, &L, dur, &r);
            int ok = r.margin_min > 0 && r.defl_max_m < dlim && r.tight_max_N < Tmax;
            if (ok && isnan(lo)) lo = q.takeup_force_N;
            if (ok) hi = q.takeup_force_N;
            A[i] = q.takeup_force_N, D[i] = r.defl_max_m, Mg[i] = r.margin_min;
            printf("  %7.1f  %11.3f  %18.4g  %21.2f  %s\n", A[i], r.margin_min, r.defl_max_m, r.tight_max_N,
                   ok ? "yes" : "no");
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
