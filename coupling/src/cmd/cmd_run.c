/* `elevsim run <case.yaml>`: a coupled run of the elevator (docs/coupled-run.md).
 *
 * Opens the coupled case with the command line's changes (case_setup.h), lets the coupled run
 * (cpl/run.h) step it to the duration with a progress line (simulated time, steps/s,
 * particles, ETA) and the particles lost as they leave, then prints the run's summary on
 * stdout and has the run write it (<prefix>_summary.txt, _summary.json), the series
 * (<prefix>_series.csv), the plots (<prefix>_power.png, _torque.png, _deflection.png) and the
 * wear outputs (cpl/wear_map.h). */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cpl/checkpoint.h>
#include <cpl/run.h>
#include <cpl/sim.h>
#include <cpl/wear_map.h>
#include <dem/diag.h>
#include <dem/dem.h>
#include <dem/part.h>
#include <drive/ctx.h>
#include <mdl/elevator.h>

#include "case_setup.h"
#include "cmd.h"
#include "cmd_opts.h"

/* On stdout for --help, on stderr after a usage error. */
static void usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim run <case.yaml> [-o|--out PREFIX] [--duration-s S] [--frequency-Hz F]\n"
            "                   [--speed M_S] [--takeup-force-N N] [--threads N]\n"
            "                   [--exchange-every M] [--record-every S] [--settle-s S]\n"
            "                   [--save-restart FILE] [--restart FILE] [--prescribed M_S]\n"
            "                   [--checkpoint-every-s S] [--checkpoint FILE] [--resume FILE]\n"
            "                   [--branch FILE] [--no-snapshots] [--no-plots] [--quiet] [--help]\n"
            "                   [--version]\n"
            "  Runs the coupled case (DEM + drive train) and writes the summary (text and\n"
            "  <prefix>_summary.json), <prefix>_series.csv and PNG plots.\n"
            "  -o, --out PREFIX: output prefix (default: the case's output.prefix, else its name).\n"
            "  --duration-s S: machine time to run (default: the DEM case's run.duration_s).\n"
            "  --frequency-Hz F and --speed M_S override the case's drive.frequency_Hz and\n"
            "  drive.initial_speed_m_s (speed sweeps); --prescribed V runs the buckets on the\n"
            "  rigid path at V m/s without the drive (the DEM-alone reference).\n"
            "  --takeup-force-N N overrides the machine's take-up force (coupled take-up sweep).\n"
            "  --threads N: the DEM's OpenMP threads (default: the DEM case's run.threads).\n"
            "  --no-snapshots: no particle or geometry snapshots (sweeps that read the series).\n"
            "  --settle-s S lets the particles settle for S s with the machine parked (buckets\n"
            "  and drums at rest, drive not advanced) before the coupled run; --save-restart\n"
            "  writes the settled DEM state (dem/io.h restart) and --restart starts from such a\n"
            "  file (same DEM case); the run's clock, energy audit and counters start there.\n"
            "  --checkpoint-every-s S writes the whole coupled state (DEM, drive train, the\n"
            "  series so far) every S s of machine time to --checkpoint FILE (default\n"
            "  <prefix>_checkpoint.h5, replaced atomically); SIGINT or SIGTERM writes one and\n"
            "  stops with status 130 / 143. --resume FILE goes on from such a file with the same\n"
            "  case and options: the outputs are the uninterrupted run's. --branch FILE goes on\n"
            "  from it with the case's material values where they differ (friction, restitution,\n"
            "  moduli, law parameters; each printed): a sensitivity study from one state.\n"
            "  Older spellings --duration, --frequency, --takeup-force, --settle still work\n"
            "  for one release (with a warning). Conventions: docs/command-line.md.\n");
}

/* `elevsim run`'s own options (cmd_opts.h gives the shared ones) */
enum {
    OPT_RECORD_EVERY = CMD_OPT_OWN,
    OPT_TAKEUP_FORCE,
    OPT_NO_SNAPSHOTS
};
static const cmd_opt_spec run_opts[] = {
    {{"record-every", required_argument, NULL, OPT_RECORD_EVERY}, 1e-9, 1e3, NULL},
    {{"takeup-force-N", required_argument, NULL, OPT_TAKEUP_FORCE}, 1e-9, 1e7, NULL},
    {{"takeup-force", required_argument, NULL, OPT_TAKEUP_FORCE}, 1e-9, 1e7, "takeup-force-N"},
    {{"no-snapshots", no_argument, NULL, OPT_NO_SNAPSHOTS}, 0, 0, NULL},
};

typedef struct {
    double record_every, takeup;
    int no_snapshots; /* --no-snapshots: the DEM case's output.snapshot_every_s taken as 0 */
} run_own;

static int run_opt(void *user, int code, double v, const char *text, int argc, char **argv,
                   int *next)
{
    (void)text, (void)argc, (void)argv, (void)next;
    run_own *r = user;
    if (code == OPT_RECORD_EVERY) r->record_every = v;
    else if (code == OPT_TAKEUP_FORCE) r->takeup = v;
    else if (code == OPT_NO_SNAPSHOTS) r->no_snapshots = 1;
    return 0;
}

/* The particles lost since the last call and the progress line, on stderr. */
static void show_progress(cpl_run *run, dem_ctx *d)
{
    char msg[512], pl[64];
    while (cpl_run_next_loss(run, msg, sizeof msg)) fprintf(stderr, "\nelevsim run: %s\n", msg);
    cpl_run_progress p;
    cpl_run_get_progress(run, &p);
    dem_diag_contacts dc;
    dem_diag_get_contacts(d, &dc);
    cmd_progress(10.0, "t = %.4f s of %.3f s | %.3g steps/s | %zu particles, %ld lost | "
                 "P = %.1f W | audit %.3g J | overlap/R max %.3f part (%s, t = %.4f s), "
                 "%.3f pair | ETA %.0f s", p.t_s, p.duration_s, p.steps_per_s,
                 dem_particle_count(d), dem_ctx_get_lost(d, NULL), p.last[CPL_RUN_SER_POWER],
                 p.last[CPL_RUN_SER_AUDIT_RESIDUAL], dc.part_overlap_R,
                 cpl_run_part_label(run, dc.part, pl, sizeof pl), dc.part_t_s - p.t_off_s,
                 dc.pair_overlap_R, p.eta_s);
}

/* The run of the opened case c: its settings (from a checkpoint's block when resuming), the
 * snapshots' ParaView state, the start line. */
static int open_run(const cmd_coupled *c, const cmd_coupled_opts *o, const run_own *own,
                    cpl_run **run)
{
    cpl_run_settings rs = cpl_run_settings_default();
    rs.duration_s = c->duration_s, rs.record_every_s = own->record_every;
    rs.snapshot_every_s = own->no_snapshots ? 0 : c->S->run->snapshot_every_s;
    rs.prefix = c->prefix;
    rs.settle_s = o->restart_in ? -1.0 : o->settle_s, rs.exchange_every = c->cs.exchange_every;
    rs.prescribed_m_s = c->cs.prescribed_speed_m_s;
    void *blk = NULL;
    if (o->resume && cmd_checkpoint_read("elevsim run", c, o, &blk, &rs.resume_n)) return 1;
    if (o->resume && !blk) {
        fprintf(stderr, "elevsim run: --resume %s: a coupled checkpoint without a run's state "
                "(not written by elevsim run)\n", o->resume);
        return 1;
    }
    rs.resume = blk;
    char msg[1024];
    const int rc = cpl_run_create(c->sim, c->S, &rs, run, msg, sizeof msg);
    free(blk);
    if (rc) {
        fprintf(stderr, "elevsim run: %s\n", msg);
        return 1;
    }
    if (rs.snapshot_every_s > 0 && cmd_write_paraview_state("elevsim run", c->d, c->prefix))
        return 1;
    if (!o->quiet)
        fprintf(stderr, "elevsim run %s: %zu particles, %d buckets, dt = %.3g s, exchange every "
                "%d steps, %.3f s at %.1f Hz%s%s\n", c->S->name, dem_particle_count(c->d),
                drive_get_n_buckets(c->drv), dem_ctx_get_dt(c->d), c->cs.exchange_every,
                c->duration_s, c->f_Hz,
                c->S->G_scale != 1 ? " (particle stiffness scaled, see summary)" : "",
                o->resume ? ", resumed" : "");
    return 0;
}

/* The checkpoint, when the schedule or a signal asks for one (cmd_ckpt). */
static int checkpoint_due(cpl_run *run, const cmd_coupled *c, cmd_ckpt *k, double t_s)
{
    if (!cmd_ckpt_due(k, t_s)) return 0;
    if (cpl_run_checkpoint(run, c->ck_path)) {
        fprintf(stderr, "\nelevsim run: checkpoint: %s\n", cpl_run_errmsg(run));
        return -1;
    }
    cmd_ckpt_written("elevsim run", c->ck_path, t_s);
    return 0;
}

/* Step to the end (or to a signal), then the summary. A failed run prints and writes no
 * summary (text or JSON): its numbers would describe a run that did not happen. */
static int run_to_end(cpl_run *run, const cmd_coupled *c, const cmd_coupled_opts *o)
{
    int st;
    cpl_run_progress p;
    cpl_run_get_progress(run, &p);
    cmd_ckpt k;
    cmd_ckpt_start(&k, o->ck_every_s, p.t_s);
    const int quiet = o->quiet;
    while ((st = cpl_run_step(run)) == CPL_OK) {
        if (!quiet) show_progress(run, c->d);
        cpl_run_get_progress(run, &p);
        if (checkpoint_due(run, c, &k, p.t_s)) return 1;
        if (cmd_stop_signal()) break;
        cmd_ckpt_fault(&k, p.t_s);
    }
    if (!quiet) fprintf(stderr, "\n");
    if ((st != CPL_RUN_DONE && !cmd_stop_signal()) || cpl_run_finish(run)) {
        fprintf(stderr, "%selevsim run: %s\n", st == CPL_RUN_DONE ? "" : "\n",
                cpl_run_errmsg(run));
        return 1;
    }
    return 0;
}

/* The summary on stdout, the run's files and the wear outputs, and the list of them. */
static int write_outputs(cpl_run *run, const cmd_coupled *c, int plots, int snapshots)
{
    const mdl_elevator_settings *S = c->S;
    const char *prefix = c->prefix;
    int rc = 0;
    cpl_run_summary_text(run, stdout);
    if (cpl_run_write(run, plots)) {
        fprintf(stderr, "elevsim run: %s\n", cpl_run_errmsg(run));
        rc = 1;
    }
    char we[512];
    if (cpl_wear_run_output(c->sim, S->wear_buckets, S->bucket_vert, S->bucket_nv,
                            S->bucket_tri, S->bucket_nt, prefix, plots, NULL, we, sizeof we)) {
        fprintf(stderr, "elevsim run: %s\n", we);
        rc = 1;
    } else if (S->wear_buckets || S->wear_casing)
        printf("   wear: %s_wear.h5/.xdmf%s%s\n", prefix,
               S->wear_buckets ? ", _wear_regions.csv/.json, _wear_triangles.csv" : "",
               S->wear_buckets && plots ? ", _wear_map.png" : "");
    printf("   outputs: %s_summary.txt, %s_summary.json, %s_series.csv%s%s\n", prefix, prefix,
           prefix, plots ? ", _power/_torque/_deflection.png" : "",
           snapshots && S->run->snapshot_every_s > 0
               ? ", particle and geometry snapshots (.xdmf), ParaView state _paraview.py"
               : "");
    return rc;
}

int cmd_run(int argc, char **argv)
{
    cmd_coupled_opts o;
    run_own own = {.record_every = 1e-3};
    const int prc = cmd_coupled_parse("elevsim run", argc, argv, run_opts,
                                      (int)(sizeof run_opts / sizeof *run_opts), run_opt, &own, &o);
    if (prc) {
        usage(prc == 1 ? stdout : stderr);
        return prc == 1 ? 0 : 2;
    }
    cmd_coupled c;
    if (cmd_coupled_open("elevsim run", &o, own.takeup, &c)) return 1;
    cmd_catch_stop_signals();
    cpl_run *run = NULL;
    /* a resumed run's bed is the checkpoint's: no restart read, no settling */
    int rc = (!o.resume && cmd_case_bed("elevsim run", o.case_path, c.sim, o.restart_in,
                                          o.settle_s, o.restart_out, o.quiet)) ||
             open_run(&c, &o, &own, &run) || run_to_end(run, &c, &o) ||
             write_outputs(run, &c, o.plots, !own.no_snapshots);
    cpl_run_free(&run);
    cmd_coupled_close(&c);
    if (cmd_stop_signal()) return 128 + cmd_stop_signal();
    return rc ? 1 : 0;
}
