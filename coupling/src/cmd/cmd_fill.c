/* `elevsim fill <case.yaml>`: the filling analyses of a coupled run (docs/analyses.md, section
 * Filling): runs the coupled case as `elevsim run` does (same case file, same solvers) with the
 * filling observer (cpl/filling.h) looking every --observe-every seconds, and writes per bucket
 * pass the work of scooping / direct-flow filling A = int F ds, the mean drag F_hs, the content
 * and k_phi, the specific work A_h, the run's Q_h by eq 4.1 against the measured throughput, and
 * the force of every bucket vs time (CSV, JSON, PNG). */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cpl/checkpoint.h>
#include <cpl/filling.h>
#include <cpl/run.h>
#include <cpl/sim.h>
#include <dem/dem.h>
#include <drive/ctx.h>
#include <mdl/elevator.h>

#include "case_setup.h"
#include "cmd.h"
#include "cmd_opts.h"

/* On stdout for --help, on stderr after a usage error. */
static void usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim fill <case.yaml> [-o|--out PREFIX] [--duration-s S] [--observe-every S]\n"
            "                    [--exchange-every M] [--frequency-Hz F] [--speed M_S]\n"
            "                    [--prescribed M_S] [--bulk-density KG_M3] [--zone FROM_M TO_M]\n"
            "                    [--heap M] [--fall-height M] [--measure-from S] [--circulate]\n"
            "                    [--settle-s S] [--save-restart FILE] [--restart FILE]\n"
            "                    [--checkpoint-every-s S] [--checkpoint FILE] [--resume FILE]\n"
            "                    [--branch FILE] [--threads N] [--no-plots] [--quiet] [--help] [--version]\n"
            "  Runs the coupled case (as elevsim run) with the filling observer and writes\n"
            "  <prefix>_fill_passes.csv, _fill_force.csv, _fill_summary.json and PNG plots.\n"
            "  --zone: the filling zone as belt path coordinates [m] (0 at the up-leg tangent\n"
            "  point of the boot drum; default: z = 2 r on the down leg to z = 5.2 r on the up\n"
            "  leg, r the drum radius). --fall-height: h1 of eq 4.12 for the eq 4.11 direct-flow drag.\n"
            "  --circulate: particles leaving the domain (past the discharge chute) re-enter at\n"
            "  rest in the down shaft above the boot (x from the buckets' reach + 8 mm to the\n"
            "  outer wall - 0.01 m, |y| < bucket half width + 0.02 m, z 0.4 r .. 2.4 r; on the\n"
            "  rig 0.205 .. 0.25, 0.07, 0.05 .. 0.30 m), as the book's circulation runs.\n"
            "  --settle-s, --save-restart, --restart, --threads, -o: as elevsim run (a settled\n"
            "  bed for scooping; the observer starts after them). --checkpoint-every-s,\n"
            "  --checkpoint, --resume, --branch: as elevsim run (the observer's state is in the\n"
            "  checkpoint; SIGINT or SIGTERM writes one and stops). Older spellings --duration,\n"
            "  --frequency, --settle still work for one release (with a warning).\n");
}

/* `elevsim fill`'s own options (cmd_opts.h gives the shared ones) */
enum {
    OPT_OBSERVE_EVERY = CMD_OPT_OWN,
    OPT_BULK_DENSITY,
    OPT_ZONE,
    OPT_HEAP,
    OPT_FALL_HEIGHT,
    OPT_MEASURE_FROM,
    OPT_CIRCULATE
};
static const cmd_opt_spec fill_opts[] = {
    {{"observe-every", required_argument, NULL, OPT_OBSERVE_EVERY}, 1e-9, 1e3, NULL},
    {{"bulk-density", required_argument, NULL, OPT_BULK_DENSITY}, 1e-9, 1e5, NULL},
    {{"zone", required_argument, NULL, OPT_ZONE}, -100, 100, NULL},
    {{"heap", required_argument, NULL, OPT_HEAP}, 0, 10, NULL},
    {{"fall-height", required_argument, NULL, OPT_FALL_HEIGHT}, 0, 100, NULL},
    {{"measure-from", required_argument, NULL, OPT_MEASURE_FROM}, 0, 1e7, NULL},
    {{"circulate", no_argument, NULL, OPT_CIRCULATE}, 0, 0, NULL},
};

typedef struct {
    double obs_every;
    int circulate;
    cpl_filling_settings fs;
} fill_own;

static int fill_opt(void *user, int code, double v, const char *text, int argc, char **argv,
                    int *next)
{
    (void)text;
    fill_own *f = user;
    switch (code) {
    case OPT_OBSERVE_EVERY: f->obs_every = v; break;
    case OPT_BULK_DENSITY: f->fs.bulk_density_kg_m3 = v; break;
    case OPT_ZONE: /* two values: FROM_M (read) and TO_M, the next argument */
        f->fs.zone_from_m = v;
        if (cmd_opt_number("elevsim fill", "--zone TO_M", *next < argc ? argv[*next] : NULL, -100,
                           100, &f->fs.zone_to_m))
            return -1;
        ++*next;
        break;
    case OPT_HEAP: f->fs.heap_m = v; break;
    case OPT_FALL_HEIGHT: f->fs.fall_height_m = v; break;
    case OPT_MEASURE_FROM: f->fs.measure_from_s = v; break;
    case OPT_CIRCULATE: f->circulate = 1; break;
    }
    return 0;
}

/* The observer of the opened case c with the command line's settings, and the start line. */
static int open_observer(const cmd_coupled *c, const char *case_path, const fill_own *own,
                         int quiet, cpl_filling **f)
{
    cpl_filling_settings fs = own->fs;
    cpl_filling_settings_for_case(&fs, c->sim, c->S, own->circulate);
    char msg[1024];
    if (cpl_filling_create(c->sim, &fs, f, msg, sizeof msg)) {
        fprintf(stderr, "elevsim fill: %s: %s\n", case_path, msg);
        return 1;
    }
    if (!quiet)
        fprintf(stderr, "elevsim fill %s: %zu particles, %d buckets, dt = %.3g s, %.3f s at %.1f "
                "Hz, observing every %.3g s\n", c->S->name, dem_particle_count(c->d),
                drive_get_n_buckets(c->drv), dem_ctx_get_dt(c->d), c->duration_s, c->f_Hz,
                own->obs_every);
    return 0;
}

/* --resume: the sim and the observer from the checkpoint (the observer was created on the
 * case's start; its state is replaced). */
static int resume(const cmd_coupled *c, const cmd_coupled_opts *o, cpl_filling *f)
{
    void *blk = NULL;
    size_t n = 0;
    const char *path = o->resume;
    if (cmd_checkpoint_read("elevsim fill", c, o, &blk, &n)) return 1;
    const int rc = !blk || cpl_filling_unpack(f, blk, n);
    if (rc)
        fprintf(stderr, "elevsim fill: --resume %s: %s\n", path,
                blk ? cpl_filling_errmsg(f) : "a coupled checkpoint without a filling "
                "observer's state (not written by elevsim fill)");
    free(blk);
    return rc;
}

/* A checkpoint of the sim with the observer's state, when the schedule or a signal asks for
 * one (cmd_ckpt). */
static int checkpoint_due(const cmd_coupled *c, cpl_filling *f, cmd_ckpt *k, double t)
{
    if (!cmd_ckpt_due(k, t)) return 0;
    void *blk = NULL;
    size_t n = 0;
    int rc = cpl_filling_pack(f, &blk, &n);
    if (!rc) rc = cpl_sim_checkpoint_write(c->sim, c->ck_path, blk, n);
    free(blk);
    if (rc) {
        fprintf(stderr, "\nelevsim fill: checkpoint: %s\n",
                n ? cpl_sim_errmsg(c->sim) : cpl_filling_errmsg(f));
        return 1;
    }
    cmd_ckpt_written("elevsim fill", c->ck_path, t);
    return 0;
}

/* Advance to the duration, observing every obs_every s, with a progress line and the
 * checkpoints; *wall: the loop's wall time. A failed run prints and writes no summary. */
static int fill_to_end(const cmd_coupled *c, cpl_filling *f, double obs_every,
                       const cmd_coupled_opts *o, double *wall)
{
    const double dt = dem_ctx_get_dt(c->d), wall0 = cmd_wall_s();
    const int quiet = o->quiet;
    double t = cpl_sim_get_time(c->sim);
    cmd_ckpt k;
    cmd_ckpt_start(&k, o->ck_every_s, t);
    while (t < c->duration_s - 0.5 * dt) {
        if (cpl_run_advance_sim(c->sim, fmin(c->duration_s, t + obs_every),
                                c->cs.exchange_every * dt)) {
            fprintf(stderr, "\nelevsim fill: t = %.6f s: %s\n", t, cpl_sim_errmsg(c->sim));
            return 1;
        }
        t = cpl_sim_get_time(c->sim);
        if (cpl_filling_observe(f, c->sim)) {
            fprintf(stderr, "\nelevsim fill: %s\n", cpl_filling_errmsg(f));
            return 1;
        }
        if (checkpoint_due(c, f, &k, t)) return 1;
        if (cmd_stop_signal()) return 1;
        cmd_ckpt_fault(&k, t);
        if (quiet) continue;
        cpl_filling_results r;
        cpl_filling_get_results(f, &r);
        const double wall = cmd_wall_s() - wall0;
        cmd_progress(10.0, "t = %.4f s of %.3f s | %zu particles | %zu passes, k_phi %.3f | "
                     "ETA %.0f s", t, c->duration_s, dem_particle_count(c->d), r.n_passes,
                     r.k_phi_mean, wall / fmax(t, 1e-12) * (c->duration_s - t));
    }
    if (!quiet) fprintf(stderr, "\n");
    *wall = cmd_wall_s() - wall0;
    return 0;
}

/* The observer's results on stdout. */
static void print_results(const cmd_coupled *c, const cpl_filling *f, const fill_own *own,
                          double wall)
{
    cpl_filling_results r;
    cpl_filling_get_results(f, &r);
    printf("== elevsim fill %s: %.4f s simulated in %.1f s wall\n", c->S->name,
           cpl_sim_get_time(c->sim), wall);
    printf("   bucket V_k %.4g m^3 (%.4f L, brim %.4f m); bulk density %.0f kg/m3; pitch t_k "
           "%.4f m; bucket speed %.4f m/s\n", r.V_k_m3, 1e3 * r.V_k_m3, r.brim_m,
           r.bulk_density_kg_m3, r.pitch_m, r.belt_speed_m_s);
    printf("   %zu bucket passes through the zone:\n", r.n_passes);
    printf("   bucket  t_out[s]  path[m]  A[J]      F_hs[N]   F_peak[N] content[kg] k_phi  "
           "A_h[J/kg]\n");
    for (size_t i = 0; i < r.n_passes; i++) {
        const cpl_filling_pass *p = &r.pass[i];
        printf("   %6d  %8.4f  %7.4f  %8.4g  %8.4g  %8.4g  %10.4g  %5.3f  %8.4g\n", p->bucket,
               p->t_out_s, p->path_m, p->work_J, p->force_mean_N, p->force_peak_N, p->content_kg,
               p->k_phi, p->A_h_J_kg);
    }
    printf("   mean k_phi %.3f; Q_h eq 4.1 %.4g t/h; measured %.4g t/h (%.4g kg crossed the "
           "discharge plane, window %.3f .. %.3f s; %.4g kg left the domain)\n", r.k_phi_mean,
           r.Q_h_eq41_t_h, r.Q_h_measured_t_h, r.delivered_kg, r.measure_from_s, r.measure_to_s,
           r.left_domain_kg);
    printf("   work of filling %.4g J for %.4g kg: A_h (eq 4.15, z_k = passes) %.4g J/kg\n",
           r.work_total_J, r.content_total_kg, r.A_h_J_kg);
    printf("   over the window: electric power %.2f W (scatter of its means over %zu bucket "
           "pitches %.2f W), head-shaft torque %.3f N m, boot bed %.3f kg\n", r.power_mean_W,
           r.power_pitch_means, r.power_sd_W, r.torque_mean_N_m, r.bed_mean_kg);
    if (own->circulate)
        printf("   circulation: %ld particles (%.4g kg) re-entered in the down shaft, %ld owed\n",
               r.returned, r.returned_kg, r.return_owed);
    if (own->fs.fall_height_m > 0)
        printf("   eq 4.11 direct-flow drag (h1 = %.3f m): %.4g N\n", own->fs.fall_height_m,
               r.F_s_eq411_N);
    cpl_timing tm;
    cpl_sim_get_timing(c->sim, &tm);
    printf("   CPU time: DEM %.1f s, drive %.1f s, exchange %.2f s (%ld DEM steps); wall %.1f s\n",
           tm.dem_cpu_s, tm.drive_cpu_s, tm.exchange_cpu_s, tm.n_dem_steps, wall);
}

/* The observer's files and plots, and the list of them. */
static int write_outputs(const cmd_coupled *c, cpl_filling *f, int plots)
{
    if (cpl_filling_write(f, c->prefix) || (plots && cpl_filling_plot(f, c->prefix))) {
        fprintf(stderr, "elevsim fill: %s\n", cpl_filling_errmsg(f));
        return 1;
    }
    printf("   outputs: %s_fill_passes.csv, _fill_force.csv, _fill_series.csv, "
           "_fill_summary.json%s\n", c->prefix,
           plots ? ", _fill_force_bNN.png, _fill_kphi.png" : "");
    return 0;
}

int cmd_fill(int argc, char **argv)
{
    cmd_coupled_opts o;
    fill_own own = {.obs_every = 1e-3, .fs = cpl_filling_settings_default()};
    const int prc = cmd_coupled_parse("elevsim fill", argc, argv, fill_opts,
                                      (int)(sizeof fill_opts / sizeof *fill_opts), fill_opt, &own,
                                      &o);
    if (prc) {
        usage(prc == 1 ? stdout : stderr);
        return prc == 1 ? 0 : 2;
    }
    cmd_coupled c;
    if (cmd_coupled_open("elevsim fill", &o, 0, &c)) return 1;
    cmd_catch_stop_signals();
    cpl_filling *f = NULL;
    double wall = 0;
    /* a resumed run's bed and observer are the checkpoint's: no restart read, no settling */
    int rc = (!o.resume && cmd_case_bed("elevsim fill", o.case_path, c.sim, o.restart_in,
                                          o.settle_s, o.restart_out, o.quiet)) ||
             open_observer(&c, o.case_path, &own, o.quiet, &f) ||
             (o.resume && resume(&c, &o, f)) ||
             fill_to_end(&c, f, own.obs_every, &o, &wall);
    if (!rc) {
        print_results(&c, f, &own, wall);
        rc = write_outputs(&c, f, o.plots);
    }
    cpl_filling_free(&f);
    cmd_coupled_close(&c);
    if (cmd_stop_signal()) return 128 + cmd_stop_signal();
    return rc ? 1 : 0;
}
