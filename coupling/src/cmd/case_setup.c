/* case_setup.c: the coupled sim's parts as every subcommand builds them from an elevator case
 * (case_setup.h). */
#include "case_setup.h"
#include "cmd.h"

#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/stat.h>

#include <cpl/case.h>
#include <cpl/checkpoint.h>
#include <cpl/wear_map.h>
#include <dem/dem.h>
#include <dem/io.h>

void cmd_case_prefix(const mdl_elevator_settings *S, const char *out_prefix, char *prefix,
                     size_t n)
{
    if (out_prefix) snprintf(prefix, n, "%s", out_prefix);
    else if (S->run->output_prefix) snprintf(prefix, n, "%s", S->run->output_prefix);
    else snprintf(prefix, n, "%s", S->name);
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", prefix);
    char *sl = strrchr(dir, '/');
    if (sl && sl != dir) {
        *sl = 0;
        mkdir(dir, 0777); /* exists already: fine; other failures show at the first write */
    }
    /* the outputs are named absolute (printed so, and the same whatever the working directory
     * of a later reader); left as given when the directory cannot be resolved */
    char abs[PATH_MAX], base[1024];
    snprintf(base, sizeof base, "%s", sl ? prefix + (sl - dir) + 1 : prefix);
    if (realpath(sl ? (sl == dir ? "/" : dir) : ".", abs) && strlen(abs) + strlen(base) + 2 <= n)
        snprintf(prefix, n, "%s%s%s", abs, strcmp(abs, "/") ? "/" : "", base);
}

int cmd_case_bed(const char *cmd, const char *case_path, cpl_sim *sim, const char *restart_in,
                 double settle_s, const char *restart_out, int quiet)
{
    dem_ctx *d = cpl_sim_get_dem(sim);
    if (restart_in) {
        if (dem_io_restart_read(d, restart_in) || cpl_sim_rebase(sim)) {
            fprintf(stderr, "%s: %s: restart %s: %s %s\n", cmd, case_path, restart_in,
                    dem_ctx_errmsg(d), cpl_sim_errmsg(sim));
            return 1;
        }
        if (!quiet)
            fprintf(stderr, "%s: %zu particles from %s (DEM time %.4f s)\n", cmd,
                    dem_particle_count(d), restart_in, dem_ctx_get_time(d));
    }
    if (settle_s > 0) {
        double ke = 0;
        const double c0 = cmd_wall_s();
        if (cpl_sim_settle(sim, settle_s, &ke)) {
            fprintf(stderr, "%s: %s: %s\n", cmd, case_path, cpl_sim_errmsg(sim));
            return 1;
        }
        if (!quiet)
            fprintf(stderr, "%s: settled %.3f s (machine parked) in %.0f s wall: particle kinetic "
                    "energy %.3g J\n", cmd, settle_s,
                    cmd_wall_s() - c0, ke);
        cpl_wear_reset_all(d); /* wear: the account counts the run, not the settling */
    }
    if (restart_out && dem_io_restart_write(d, restart_out)) {
        fprintf(stderr, "%s: %s: %s\n", cmd, restart_out, dem_ctx_errmsg(d));
        return 1;
    }
    return 0;
}

/* Refused before anything is written: an exchange interval longer than the run would
 * simulate a whole interval past the requested end, and an output interval below the step
 * would never advance. 0, or 1 after a message. */
static int check_intervals(const char *cmd, const cmd_coupled_opts *o, const cmd_coupled *c)
{
    const double dt = dem_ctx_get_dt(c->d), span = c->cs.exchange_every * dt;
    if (span > c->duration_s * (1 + 1e-12)) {
        if (o->exchange_every > 0)
            fprintf(stderr, "%s: --exchange-every %ld: %ld steps of dt = %.4g s are %.4g s, "
                    "longer than the run's duration %.4g s\n", cmd, o->exchange_every,
                    o->exchange_every, dt, span, c->duration_s);
        else
            fprintf(stderr, "%s: %s: coupling.exchange_every = %d: %d steps of dt = %.4g s are "
                    "%.4g s, longer than the run's duration %.4g s\n", cmd, o->case_path,
                    c->cs.exchange_every, c->cs.exchange_every, dt, span, c->duration_s);
        return 1;
    }
    if (mdl_dem_run_check_intervals(c->m, c->S->run, dt)) {
        fprintf(stderr, "%s: %s\n", cmd, mdl_ctx_errmsg(c->m));
        return 1;
    }
    return 0;
}

/* The DEM case's outputs that only `elevsim dem` writes. */
static void warn_unused(const char *cmd, const mdl_elevator_settings *S)
{
    const struct {
        const char *key;
        double every;
        int line;
    } unused[] = {{"restart_every_s", S->run->restart_every_s, S->run->restart_line},
                  {"part_loads_every_s", S->run->part_loads_every_s, S->run->part_loads_line},
                  {"log_every_s", S->run->log_every_s, S->run->log_line}};
    for (size_t i = 0; i < sizeof unused / sizeof *unused; i++)
        if (unused[i].every > 0)
            fprintf(stderr, "%s: warning: %s:%d: output.%s is written by `elevsim dem` only; "
                    "%s does not write it\n", cmd, S->run->case_file, unused[i].line,
                    unused[i].key, cmd);
}

int cmd_coupled_open(const char *cmd, const cmd_coupled_opts *o, double takeup_N,
                     cmd_coupled *c)
{
    memset(c, 0, sizeof *c);
    if (mdl_ctx_create(&c->m)) return 1;
    if (mdl_elevator_case_open(c->m, o->case_path, &c->ec)) {
        fprintf(stderr, "%s: %s\n", cmd, mdl_ctx_errmsg(c->m));
        cmd_coupled_close(c);
        return 1;
    }
    const mdl_elevator_settings *S = c->S = mdl_elevator_case_get_settings(c->ec);
    c->P = *mdl_elevator_case_get_machine(c->ec);
    if (takeup_N > 0) c->P.takeup_force_N = takeup_N;
    c->duration_s = o->duration_s > 0 ? o->duration_s : S->duration_s;
    cmd_case_prefix(S, o->out_prefix, c->prefix, sizeof c->prefix);
    if (o->ck_path) snprintf(c->ck_path, sizeof c->ck_path, "%s", o->ck_path);
    else snprintf(c->ck_path, sizeof c->ck_path, "%s_checkpoint.h5", c->prefix);
    c->f_Hz = o->frequency_Hz > 0 ? o->frequency_Hz : S->frequency_Hz;
    const double v0 = o->speed_m_s >= 0 ? o->speed_m_s : S->initial_speed_m_s;
    if (mdl_elevator_drive_create(c->m, S, &c->P, c->f_Hz, v0, &c->drv)) {
        fprintf(stderr, "%s: %s: %s\n", cmd, o->case_path, mdl_ctx_errmsg(c->m));
        cmd_coupled_close(c);
        return 1;
    }
    c->cs = cpl_case_settings(S);
    if (o->exchange_every > 0) c->cs.exchange_every = (int)o->exchange_every;
    if (o->prescribed_m_s >= 0) c->cs.prescribed_speed_m_s = o->prescribed_m_s;
    c->d = mdl_elevator_case_get_dem(c->ec);
    if (o->threads > 0 && dem_ctx_set_threads(c->d, o->threads)) {
        fprintf(stderr, "%s: --threads: %s\n", cmd, dem_ctx_errmsg(c->d));
        cmd_coupled_close(c);
        return 1;
    }
    int rc = cpl_sim_create(c->d, c->drv, &c->cs, &c->sim);
    if (!c->sim) c->drv = NULL; /* freed by cpl_sim_create, as on every failure of it */
    if (!rc) rc = cpl_sim_init(c->sim);
    if (rc) {
        fprintf(stderr, "%s: %s: %s\n", cmd, o->case_path, cpl_sim_errmsg(c->sim));
        cmd_coupled_close(c);
        return 1;
    }
    if (check_intervals(cmd, o, c)) {
        cmd_coupled_close(c);
        return 1;
    }
    warn_unused(cmd, S);
    return 0;
}

void cmd_coupled_close(cmd_coupled *c)
{
    if (c->sim) cpl_sim_free(&c->sim); /* and the drive it owns */
    else drive_ctx_free(&c->drv);     /* a drive the sim never took */
    c->drv = NULL;
    mdl_elevator_case_close(&c->ec);
    mdl_ctx_free(&c->m);
}

void cmd_ckpt_start(cmd_ckpt *k, double every_s, double t_s)
{
    const char *ka = getenv("ELEVSIM_TEST_KILL_AT_S");
    k->every_s = every_s;
    k->next_s = every_s > 0 ? (floor(t_s / every_s) + 1) * every_s : 0;
    k->kill_at_s = ka ? atof(ka) : 0;
}

int cmd_ckpt_due(cmd_ckpt *k, double t_s)
{
    const int due = k->every_s > 0 && t_s >= k->next_s * (1 - 1e-12);
    if (!due && !cmd_stop_signal()) return 0;
    while (k->every_s > 0 && k->next_s <= t_s * (1 + 1e-12)) k->next_s += k->every_s;
    return 1;
}

void cmd_ckpt_written(const char *cmd, const char *path, double t_s)
{
    if (cmd_stop_signal())
        fprintf(stderr, "\n%s: stopped by signal %d at t = %.6f s; checkpoint %s (go on with the "
                "same command and --resume %s)\n", cmd, cmd_stop_signal(), t_s, path, path);
}

void cmd_ckpt_fault(const cmd_ckpt *k, double t_s)
{
    if (k->kill_at_s > 0 && t_s >= k->kill_at_s) raise(SIGKILL);
}

int cmd_checkpoint_read(const char *cmd, const cmd_coupled *c, const cmd_coupled_opts *o,
                        void **blk, size_t *n)
{
    const char *opt = o->branch ? "--branch" : "--resume";
    if (dem_io_restart_set_branch(c->d, o->branch)) {
        fprintf(stderr, "%s: %s: %s\n", cmd, opt, dem_ctx_errmsg(c->d));
        return 1;
    }
    const int rc = cpl_sim_checkpoint_read(c->sim, o->resume, blk, n);
    dem_io_restart_set_branch(c->d, 0);
    if (rc) {
        fprintf(stderr, "%s: %s: %s\n", cmd, opt, cpl_sim_errmsg(c->sim));
        return 1;
    }
    const char *ch = dem_io_restart_changes(c->d);
    if (o->branch) /* what the run is: printed under --quiet too */
        fprintf(stderr, "%s: --branch %s: %s\n", cmd, o->resume,
                *ch ? ch : "the case's material values are the checkpoint's (a plain resume)");
    return 0;
}
