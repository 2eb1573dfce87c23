/* drive_bench: the drive train's two costs (performance, and cost per coupled call).
 *
 *   drive_bench run     [--nodes N] [--solver NAME] [--motor NAME] [--duration-s T]
 *       the empty validation elevator, start-up 0 -> 50 Hz in 1 s, then 50 Hz to T (default 10 s),
 *       outputs read every 0.1 s (as `elevsim drive` does); prints CPU time and x real time.
 *   drive_bench percall [--nodes N] [--solver NAME] [--motor NAME] [--dt-s DT] [--calls K]
 *                       [--warmup-s W] [--frequency-Hz F] [--initial-speed-m-s V] [--noise-N A]
 *                       [--rtol R] [--atol-m A]
 *       the coupled run's calling pattern (coupling/src/lib/sim.c): running at 50 Hz, every call
 *       sets the loads of all 18 buckets (new values each call, as a DEM step gives) and advances
 *       by DT (default 5e-5 s) after a warm-up of W (default 0.3 s; F = 50 Hz, V = 0.98 m/s);
 *       prints the CPU time per call. --noise-N adds a uniform random part in [-A/2, A/2] N per
 *       call to each bucket's x and z force (DEM contact forces jump from step to step).
 *
 * CPU time is process CPU (CLOCK_PROCESS_CPUTIME_ID): on a shared machine wall time includes
 * other people's work. One thread. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <drive/drive.h>
#include <mdl/machine.h>

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void die(const char *what, const char *msg)
{
    fprintf(stderr, "drive_bench: %s: %s\n", what, msg);
    exit(1);
}

static void print_stats(drive_ctx *c)
{
    drive_solver_stats s;
    drive_get_solver_stats(c, &s);
    printf("  steps %ld, rhs %ld, newton %ld (fails %ld), error-test fails %ld, linear iters %ld, "
           "jacobians %ld, setups %ld, last order %d, last step %.3g s\n",
           s.steps, s.rhs_evals, s.newton_iters, s.newton_fails, s.error_test_fails, s.linear_iters,
           s.jac_evals, s.lin_setups, s.last_order, s.last_step_s);
}

int main(int argc, char **argv)
{
    if (argc < 2 || (strcmp(argv[1], "run") && strcmp(argv[1], "percall"))) {
        fprintf(stderr, "usage: drive_bench run|percall [--nodes N] [--solver NAME] [--motor NAME] "
                        "[--duration-s T] [--dt-s DT] [--calls K]\n");
        return 2;
    }
    int percall = !strcmp(argv[1], "percall");
    int nodes = 200;
    long calls = 4000;
    double T = 10, dt = 5e-5, warm = 0.3, v0 = 0.98, f0 = 50, noise = 0, rtol = 0, atol_m = 0;
    const char *solver = NULL, *motor = NULL;
    for (int i = 2; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--nodes")) nodes = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--solver")) solver = argv[i + 1];
        else if (!strcmp(argv[i], "--motor")) motor = argv[i + 1];
        else if (!strcmp(argv[i], "--duration-s")) T = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--dt-s")) dt = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--calls")) calls = atol(argv[i + 1]);
        else if (!strcmp(argv[i], "--warmup-s")) warm = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--noise-N")) noise = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--rtol")) rtol = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--atol-m")) atol_m = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--frequency-Hz")) f0 = atof(argv[i + 1]);
        else if (!strcmp(argv[i], "--initial-speed-m-s")) v0 = atof(argv[i + 1]);
        else die("unknown option", argv[i]);
    }
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char path[4096];
    drive_params p;
    if (mdl_machine_path(m, "validation-elevator", path, sizeof path) ||
        mdl_machine_load(m, path, &p))
        die("machine", mdl_ctx_errmsg(m));
    mdl_ctx_free(&m);
    p.n_nodes = nodes;
    if (rtol > 0) p.rtol = rtol;
    if (atol_m > 0) p.atol_m = atol_m;
    if (solver && drive_linsol_find(solver, &p.linsol)) die("unknown --solver", solver);
    if (motor && drive_motor_model_find(motor, &p.motor_model)) die("unknown --motor", motor);
    drive_ctx *c = NULL;
    if (drive_ctx_create(&p, &c)) die("create", c ? drive_ctx_errmsg(c) : "no memory");
    /* running start for the per-call case, as the coupled run does (0.98 m/s: the empty
     * elevator at 50 Hz) */
    if (percall) drive_set_initial_speed(c, v0);
    if (drive_ctx_init(c)) die("init", drive_ctx_errmsg(c));
    printf("drive_bench %s: %d nodes, solver %s, motor %s\n", argv[1], nodes,
           drive_linsol_name(p.linsol), drive_motor_model_name(p.motor_model));
    if (!percall) {
        double ts[] = {0, 1}, fs[] = {0, 50};
        drive_set_schedule(c, 2, ts, fs);
        double c0 = cpu_now();
        drive_outputs o;
        for (int k = 1; k <= (int)lround(T / 0.1); k++) {
            if (drive_advance_to(c, 0.1 * k)) die("advance", drive_ctx_errmsg(c));
            drive_get_outputs(c, &o);
        }
        double cpu = cpu_now() - c0;
        printf("  %.3f s simulated in %.3f s CPU: %.1fx real time; belt %.4f m/s, power %.2f W\n",
               T, cpu, T / cpu, o.belt_speed_m_s, o.power_W);
        print_stats(c);
    } else {
        double ts[] = {0}, fs[] = {f0};
        drive_set_schedule(c, 1, ts, fs);
        if (warm > 0 && drive_advance_to(c, warm)) die("warm-up", drive_ctx_errmsg(c));
        int nb = drive_get_n_buckets(c);
        drive_solver_stats s0, s1;
        drive_get_solver_stats(c, &s0);
        double t = drive_get_time(c), c0 = cpu_now();
        unsigned long long rng = 42;
        for (long k = 0; k < calls; k++) {
            /* each bucket carries ~0.1 kg (weight), drag of the feed and a tilting moment, with a
             * per-call fluctuation as DEM contact forces have */
            for (int b = 0; b < nb; b++) {
                double ph = 0.37 * b + 0.011 * k;
                /* --noise-N: a uniform random part per call, as DEM contact forces jump from one
                 * step to the next (deterministic generator) */
                rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
                double u1 = (double)(rng >> 11) / 9007199254740992.0 - 0.5;
                rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
                double u2 = (double)(rng >> 11) / 9007199254740992.0 - 0.5;
                double F[3] = {0.4 * sin(ph) + noise * u1, 0.0,
                               -0.981 * (1 + 0.2 * cos(3 * ph)) + noise * u2};
                double M[3] = {0.0, 0.02 * sin(2 * ph), 0.0};
                if (drive_set_bucket_load(c, b, F, M)) die("load", drive_ctx_errmsg(c));
            }
            t += dt;
            if (drive_advance_to(c, t)) die("advance", drive_ctx_errmsg(c));
        }
        double cpu = cpu_now() - c0;
        drive_get_solver_stats(c, &s1);
        drive_outputs o;
        drive_get_outputs(c, &o);
        printf("  %ld calls of dt = %g s (%.3f s simulated): %.2f us CPU per call, %.1fx real "
               "time; per call: %.2f steps, %.2f rhs, %.2f newton, %.3f jacobians, %.3f setups; belt "
               "%.4f m/s, max deflection %.3g m\n",
               calls, dt, calls * dt, 1e6 * cpu / calls, calls * dt / cpu,
               (double)(s1.steps - s0.steps) / calls, (double)(s1.rhs_evals - s0.rhs_evals) / calls,
               (double)(s1.newton_iters - s0.newton_iters) / calls,
               (double)(s1.jac_evals - s0.jac_evals) / calls,
               (double)(s1.lin_setups - s0.lin_setups) / calls, o.belt_speed_m_s, o.deflection_max_m);
        print_stats(c);
    }
    drive_ctx_free(&c);
    return 0;
}
