/* A DEM-only run of a DEM case: chunks, outputs at their intervals, the overlap watch
 * (mdl/dem_run.h). */
#include <mdl/dem_run.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>
#include <dem/diag.h>
#include <dem/io.h>
#include <dem/part.h>

struct mdl_dem_runner {
    mdl_ctx *ctx;
    dem_ctx *d;
    mdl_dem_run R;
    const char *case_path;
    long total, done;
    dem_io_snap *snap;
    dem_io_partlog *parts;
    dem_io_statelog *state;
    char restart_path[4096];
    double t0; /* the periodic outputs are due at t0 + k every */
    double next_snap, next_restart, next_parts, next_state;
};

double mdl_next_due(double t0, double every, double t, double eps)
{
    const double k = floor((t + eps - t0) / every) + 1;
    double next = t0 + k * every;
    if (!(next > t + eps)) next = t0 + (k + 1) * every; /* k rounded down */
    if (!(next > t + eps)) next = t + eps + every;      /* every below t's resolution */
    return next;
}

/* The first output time of a periodic output: a fresh run writes at its start; a resumed one
 * continues the grid k * every of the run it resumes (which started at 0) after the restart's
 * time, where the interrupted run had written all that was due, unless nothing of that output
 * is on disk (a new prefix): then it starts a series at the restart's time. */
static double first_due(const mdl_dem_runner *o, double every, int on_disk)
{
    const double t = dem_ctx_get_time(o->d), eps = 0.5 * dem_ctx_get_dt(o->d);
    return o->R.resume && on_disk ? mdl_next_due(o->t0, every, t, eps) : t;
}

static int exists(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (f) fclose(f);
    return f != NULL;
}

/* A resumed run into the prefix of a run that finished (its series reaches run.duration_s)
 * would cut that series back to the restart's time: refused unless R->overwrite. */
static int finished_series(mdl_dem_runner *o)
{
    long dropped;
    double end;
    dem_io_snap_get_dropped(o->snap, &dropped, &end);
    const double eps = 0.5 * dem_ctx_get_dt(o->d);
    if (!dropped || o->R.overwrite || !(end >= o->R.duration_s - eps)) return MDL_OK;
    return MDL_FAIL(o->ctx, MDL_E_INPUT, "%s.xdmf holds a finished run's series (to t = %.6g s): "
                    "resuming at t = %.6g s would replace its last %ld snapshots and logs; give "
                    "another output prefix, or --overwrite to replace them",
                    o->R.output_prefix, end, dem_ctx_get_time(o->d), dropped);
}

/* 0; a dem status (message in the dem ctx); 1 when finished_series refused (message in the
 * mdl ctx) */
static int open_outputs(mdl_dem_runner *o)
{
    dem_ctx *d = o->d;
    const mdl_dem_run *R = &o->R;
    const double t = dem_ctx_get_time(d);
    o->t0 = R->resume ? 0 : t;
    o->next_snap = o->next_restart = o->next_parts = o->next_state = INFINITY;
    if (!R->output_prefix) return 0;
    const char *ext = R->log_csv ? "csv" : "h5";
    const int fmt = R->log_csv ? DEM_IO_CSV : DEM_IO_HDF5;
    char path[4096];
    int rc;
    if (R->snapshot_every_s > 0) {
        rc = R->resume ? dem_io_snap_open_existing(d, R->output_prefix, &o->snap)
                       : dem_io_snap_open(d, R->output_prefix, &o->snap);
        if (rc) return rc;
        if (R->resume && finished_series(o)) return 1; /* refused, the message in o->ctx */
        o->next_snap = first_due(o, R->snapshot_every_s, dem_io_snap_get_count(o->snap) > 0);
    }
    if (R->restart_every_s > 0) {
        snprintf(o->restart_path, sizeof o->restart_path, "%s_restart.h5", R->output_prefix);
        o->next_restart = R->resume ? mdl_next_due(o->t0, R->restart_every_s, t,
                                                   0.5 * dem_ctx_get_dt(d))
                                    : t + R->restart_every_s;
    }
    if (R->part_loads_every_s > 0 && dem_part_count(d) > 0) {
        snprintf(path, sizeof path, "%s_part_loads.%s", R->output_prefix, ext);
        const int on_disk = R->resume && exists(path);
        rc = on_disk ? dem_io_partlog_open_existing(d, path, fmt, dem_part_count(d), &o->parts)
                     : dem_io_partlog_open(d, path, fmt, dem_part_count(d), &o->parts);
        if (rc) return rc;
        o->next_parts = first_due(o, R->part_loads_every_s, on_disk);
    }
    if (R->n_log_particles > 0) {
        snprintf(path, sizeof path, "%s_particles.%s", R->output_prefix, ext);
        const int on_disk = R->resume && exists(path);
        rc = on_disk ? dem_io_statelog_open_existing(d, path, fmt, R->n_log_particles,
                                                     R->log_particles, &o->state)
                     : dem_io_statelog_open(d, path, fmt, R->n_log_particles, R->log_particles,
                                            &o->state);
        if (rc) return rc;
        o->next_state = first_due(o, R->log_every_s, on_disk);
    }
    return 0;
}

/* Write whatever is due at the current time (half a step of slack: t is a sum of dt). */
static int write_due(mdl_dem_runner *o)
{
    dem_ctx *d = o->d;
    const mdl_dem_run *R = &o->R;
    const double t = dem_ctx_get_time(d), eps = 0.5 * dem_ctx_get_dt(d);
    int rc;
    if (o->snap && t >= o->next_snap - eps) {
        /* no snapshot of an empty box: ParaView's readers fail on a grid without points */
        if (dem_particle_count(d) > 0 && (rc = dem_io_snap_write(o->snap))) return rc;
        o->next_snap = mdl_next_due(o->t0, R->snapshot_every_s, t, eps);
    }
    if (o->parts && t >= o->next_parts - eps) {
        if ((rc = dem_io_partlog_append_parts(o->parts))) return rc;
        o->next_parts = mdl_next_due(o->t0, R->part_loads_every_s, t, eps);
    }
    if (o->state && t >= o->next_state - eps) {
        if ((rc = dem_io_statelog_append(o->state))) return rc;
        o->next_state = mdl_next_due(o->t0, R->log_every_s, t, eps);
    }
    if (o->restart_path[0] && t >= o->next_restart - eps) {
        if ((rc = dem_io_restart_write(d, o->restart_path))) return rc;
        o->next_restart = mdl_next_due(o->t0, R->restart_every_s, t, eps);
    }
    return 0;
}

static int close_outputs(mdl_dem_runner *o)
{
    int rc = 0, r;
    dem_io_snap_close(&o->snap);
    if ((r = dem_io_partlog_close(&o->parts))) rc = r;
    if ((r = dem_io_statelog_close(&o->state))) rc = r;
    return rc;
}

int mdl_dem_runner_create(mdl_ctx *ctx, dem_ctx *d, const mdl_dem_run *R, long steps,
                          const char *case_path, mdl_dem_runner **out)
{
    *out = NULL;
    mdl_dem_runner *r = calloc(1, sizeof *r);
    if (!r) return MDL_FAIL(ctx, MDL_E_NOMEM, "dem run: out of memory");
    r->ctx = ctx, r->d = d, r->R = *R, r->case_path = case_path;
    const double dt = dem_ctx_get_dt(d), t0 = dem_ctx_get_time(d);
    r->total = steps >= 0 ? steps : (long)ceil((R->duration_s - t0) / dt - 1e-9);
    if (r->total < 0) r->total = 0;
    const int orc = open_outputs(r);
    if (orc == 1) { /* finished_series refused, its message in ctx */
        mdl_dem_runner_free(&r);
        return MDL_E_INPUT;
    }
    if (orc || write_due(r)) {
        MDL_FAIL(ctx, MDL_E_IO, "output: %s", dem_ctx_errmsg(d));
        mdl_dem_runner_free(&r);
        return MDL_E_IO;
    }
    *out = r;
    return MDL_OK;
}

int mdl_dem_runner_watch(mdl_dem_runner *r)
{
    /* the sphere-part overlaps for run.max_overlap_R (gathered in the step at no cost) */
    if (r->R.max_overlap_R > 0 && dem_diag_enable(r->d, 1))
        return MDL_FAIL(r->ctx, MDL_E_INPUT, "%s", dem_ctx_errmsg(r->d));
    return MDL_OK;
}

/* Chunks end at the next output time, and are short enough for a lively progress line. */
static long chunk_of(const mdl_dem_runner *r)
{
    const double t = dem_ctx_get_time(r->d), dt = dem_ctx_get_dt(r->d);
    double next = fmin(fmin(r->next_snap, r->next_restart), fmin(r->next_parts, r->next_state));
    long chunk = 200;
    if (isfinite(next)) {
        long to = (long)ceil((next - t) / dt - 0.5);
        if (to >= 1 && to < chunk) chunk = to;
    }
    return chunk > r->total - r->done ? r->total - r->done : chunk;
}

/* A sphere deeper in a part than run.max_overlap_R: the step does not resolve the loads. */
static int check_overlap(mdl_dem_runner *r)
{
    const mdl_dem_run *R = &r->R;
    dem_diag_contacts dc;
    if (!(R->max_overlap_R > 0) || dem_diag_get_contacts(r->d, &dc) ||
        !(dc.part_overlap_R > R->max_overlap_R))
        return MDL_OK;
    return MDL_FAIL(r->ctx, MDL_E_UNSTABLE, "%s: t = %.6g s: sphere %lld is %.3g of its radius "
                    "inside part %d at (%.4g, %.4g, %.4g) m, beyond run.max_overlap_R = %g%s: the "
                    "step does not resolve the loads (gravity, speeds, stiffness); the run stops",
                    r->case_path, dc.part_t_s, (long long)dc.part_id, dc.part_overlap_R, dc.part,
                    dc.part_pos_m[0], dc.part_pos_m[1], dc.part_pos_m[2], R->max_overlap_R,
                    R->max_overlap_line ? "" : " (the default)");
}

int mdl_dem_energy_gain(const dem_ctx *d, double limit, double *gain_J, double *dissipated_J)
{
    dem_energy e;
    if (dem_ctx_get_energy(d, &e)) return 0;
    const double G = e.contact_loss_J - e.dissipated_J;
    if (gain_J) *gain_J = G;
    if (dissipated_J) *dissipated_J = e.dissipated_J;
    return limit > 0 && G > limit * fmax(e.dissipated_J, 0.0) + 1e-3;
}

int mdl_dem_energy_gain_check(const dem_ctx *d, const mdl_dem_run *R, double t_s, char *msg,
                              size_t len)
{
    double G, D;
    if (!R || !mdl_dem_energy_gain(d, R->max_energy_gain, &G, &D)) return 0;
    snprintf(msg, len, "t = %.6g s: the DEM's contacts burnt %.4g J more than the energy balance "
             "lets them dissipate (%.4g J), beyond run.max_energy_gain = %g (of the DEM case%s): "
             "the integration creates energy (a sphere pinched between parts, a step too long "
             "for the stiffness); the run stops", t_s, G, D, R->max_energy_gain,
             R->max_energy_gain_line ? "" : "; the default");
    return 1;
}

/* Energy created by the integration beyond run.max_energy_gain. */
static int check_energy(mdl_dem_runner *r)
{
    char why[512];
    if (!mdl_dem_energy_gain_check(r->d, &r->R, dem_ctx_get_time(r->d), why, sizeof why)) return MDL_OK;
    return MDL_FAIL(r->ctx, MDL_E_UNSTABLE, "%s: %s", r->case_path, why);
}

int mdl_dem_runner_advance(mdl_dem_runner *r)
{
    dem_ctx *d = r->d;
    const long chunk = chunk_of(r);
    if (dem_ctx_step(d, chunk))
        return MDL_FAIL(r->ctx, MDL_E_UNSTABLE, "%s: step %lld, t = %g s: %s", r->case_path,
                        (long long)dem_ctx_get_step(d), dem_ctx_get_time(d), dem_ctx_errmsg(d));
    r->done += chunk;
    int rc = check_overlap(r);
    if (!rc) rc = check_energy(r);
    if (rc) return rc;
    if (write_due(r)) return MDL_FAIL(r->ctx, MDL_E_IO, "output: %s", dem_ctx_errmsg(d));
    return MDL_OK;
}

int mdl_dem_runner_finish(mdl_dem_runner *r)
{
    if (r->restart_path[0] && dem_io_restart_write(r->d, r->restart_path))
        return MDL_FAIL(r->ctx, MDL_E_IO, "restart: %s", dem_ctx_errmsg(r->d));
    if (close_outputs(r)) return MDL_FAIL(r->ctx, MDL_E_IO, "output: %s", dem_ctx_errmsg(r->d));
    return MDL_OK;
}

void mdl_dem_runner_free(mdl_dem_runner **r)
{
    if (!r || !*r) return;
    close_outputs(*r);
    free(*r);
    *r = NULL;
}

long mdl_dem_runner_total(const mdl_dem_runner *r) { return r->total; }
long mdl_dem_runner_done(const mdl_dem_runner *r) { return r->done; }
