/* A coupled run (cpl/run.h): stepping the sim one record interval at a time, the series row of
 * each interval, and the observations the summary reduces: the buckets' content where they
 * cross the reference height (filling factor), the filling resistance of the buckets below it,
 * the particles' entry speed into the buckets, the spill back into the boot and the boot bed
 * at the start. */
#include <cpl/run.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dem/diag.h>
#include <dem/part.h>
#include <mdl/dem_run.h>

#include "boot_bed.h"
#include "run_impl.h"

#define rfail(run, code, ...) CPL_FAIL(&(run)->err, (code), __VA_ARGS__)

double cpl_run_wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

cpl_run_settings cpl_run_settings_default(void)
{
    cpl_run_settings s = {.duration_s = 0, .record_every_s = 1e-3, .snapshot_every_s = 0,
                          .prefix = "run", .settle_s = 0, .exchange_every = 1,
                          .prescribed_m_s = 0};
    return s;
}

const char *cpl_run_errmsg(const cpl_run *run) { return run ? run->err.msg : ""; }

int cpl_run_set_err_handler(cpl_run *run, cpl_err_handler fn, void *user)
{
    cpl_err_set_handler(&run->err, fn, user);
    return CPL_OK;
}

void cpl_run_free(cpl_run **prun)
{
    if (!prun || !*prun) return;
    cpl_run *run = *prun;
    dem_io_snap_close(&run->snap);
    cpl_geom_close(&run->geo);
    free(run->flag), free(run->pass), free(run->z_prev), free(run->J_prev), free(run->ser);
    free(run->snap_t);
    cpl_bucket_content_free(&run->bc);
    free(run);
    *prun = NULL;
}

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The boot bed at the start of the run: the height of its surface (95th percentile of the
 * centres below the boot drum axis within |x| < half, the casing's flat floor between the
 * slopes) and how deep the buckets' sweep (radius r_sweep about the boot axis, its lowest point
 * at -r_sweep) reaches into it; the mass inside the swept annulus (r_belt .. r_sweep below the
 * axis), what the buckets can scoop in one turn at most. */
static void bed_stats(cpl_run *run, const dem_particle_view *v, double half)
{
    const double r_belt = run->r, r_sweep = run->r_sweep;
    double *z = malloc((v->n + 1) * sizeof *z);
    size_t n = 0;
    run->bed_swept = run->bed_kg = 0;
    for (size_t i = 0; i < v->n; i++) {
        if (!cpl_in_boot_bed(v, i)) continue;
        run->bed_kg += v->m[i];
        const double d = hypot(v->x[i], v->z[i]);
        if (d > r_belt && d < r_sweep) run->bed_swept += v->m[i];
        if (z && fabs(v->x[i]) < half) z[n++] = v->z[i];
    }
    run->bed_top = NAN;
    if (n) {
        qsort(z, n, sizeof *z, cmp_dbl);
        run->bed_top = z[(size_t)(0.95 * (n - 1))];
    }
    run->bed_depth = run->bed_top + r_sweep;
    free(z);
}

static int open_snapshots(cpl_run *run)
{
    if (!(run->s.snapshot_every_s > 0)) return CPL_OK;
    const int resume = run->s.resume != NULL;
    if ((resume ? dem_io_snap_open_existing(run->d, run->prefix, &run->snap)
                : dem_io_snap_open(run->d, run->prefix, &run->snap)) ||
        cpl_geom_open(run->sim, run->prefix, 160, &run->geo))
        return rfail(run, CPL_E_IO, "output %s: %s", run->prefix, dem_ctx_errmsg(run->d));
    /* a resumed run's geometry series: the snapshots the run wrote before its checkpoint */
    if (resume && cpl_geom_continue(run->geo, (long)run->nsnap, run->snap_t))
        return rfail(run, CPL_E_IO, "output %s: %s", run->prefix, cpl_geom_errmsg(run->geo));
    return CPL_OK;
}

/* The snapshot's time, for the geometry series of a resumed run. */
static int note_snapshot(cpl_run *run)
{
    if (run->nsnap == run->capsnap) {
        const size_t cap = run->capsnap ? 2 * run->capsnap : 64;
        double *t = realloc(run->snap_t, cap * sizeof *t);
        if (!t) return rfail(run, CPL_E_NOMEM, "out of memory");
        run->snap_t = t, run->capsnap = cap;
    }
    run->snap_t[run->nsnap++] = dem_ctx_get_time(run->d);
    return CPL_OK;
}

/* A resumed run: its state from the checkpoint's block, then its snapshot series. */
static int run_resume(cpl_run *run)
{
    run->z_prev = calloc((size_t)run->nb, sizeof *run->z_prev);
    run->J_prev = calloc(6 * (size_t)run->nb, sizeof *run->J_prev);
    if (!run->z_prev || !run->J_prev) return rfail(run, CPL_E_NOMEM, "out of memory");
    int rc = cpl_run_unpack(run, run->s.resume, run->s.resume_n);
    if (rc) return rc;
    if (run->t != cpl_sim_get_time(run->sim))
        return rfail(run, CPL_E_INPUT, "run checkpoint at t = %.17g s, its sim at %.17g s", run->t,
                     cpl_sim_get_time(run->sim));
    if (open_snapshots(run)) return CPL_E_IO;
    run->wall0 = cpl_run_wall_s();
    run->step0 = dem_ctx_get_step(run->d);
    return CPL_OK;
}

static int run_init(cpl_run *run)
{
    if (run->s.resume) return run_resume(run);
    if (open_snapshots(run)) return CPL_E_IO;
    run->r_sweep = hypot(run->r + run->S->cavity_reach_m, run->S->cavity_height_m);
    dem_particle_view pv;
    dem_particle_get_view(run->d, &pv);
    bed_stats(run, &pv, run->S->boot_half_m);
    run->z_prev = calloc((size_t)run->nb, sizeof *run->z_prev);
    run->J_prev = calloc(6 * (size_t)run->nb, sizeof *run->J_prev);
    if (!run->z_prev || !run->J_prev) return rfail(run, CPL_E_NOMEM, "out of memory");
    for (int k = 0; k < run->nb; k++) {
        double pos[3];
        drive_get_bucket_pose(run->drv, k, pos, NULL, NULL, NULL);
        run->z_prev[k] = pos[2];
    }
    dem_energy de0;
    dem_ctx_get_energy(run->d, &de0);
    run->elastic0_J = de0.elastic_J;
    /* the diagnostics run on the DEM's clock, which a restart or settling starts late */
    run->t_off = dem_ctx_get_time(run->d) - cpl_sim_get_time(run->sim);
    run->t = cpl_sim_get_time(run->sim);
    run->wall0 = cpl_run_wall_s();
    run->step0 = dem_ctx_get_step(run->d);
    return CPL_OK;
}

int cpl_run_create(cpl_sim *sim, const mdl_elevator_settings *S, const cpl_run_settings *s,
                   cpl_run **out, char *msg, size_t msg_size)
{
    *out = NULL;
    cpl_run *run = calloc(1, sizeof *run);
    if (!run) {
        if (msg && msg_size) snprintf(msg, msg_size, "out of memory");
        return CPL_E_NOMEM;
    }
    run->s = *s;
    snprintf(run->prefix, sizeof run->prefix, "%s", s->prefix ? s->prefix : "run");
    run->s.prefix = run->prefix;
    run->sim = sim, run->S = S;
    run->d = cpl_sim_get_dem(sim), run->drv = cpl_sim_get_drive(sim);
    const drive_params *P = drive_get_params(run->drv);
    run->nb = drive_get_n_buckets(run->drv);
    run->H = P->head_height_m, run->r = P->drum_radius_m, run->dt = dem_ctx_get_dt(run->d);
    run->pitch = cpl_bucket_pitch_m(P->belt_length_m, run->nb);
    char why[256];
    if (cpl_bucket_content_init(&run->bc, S->bucket_vert, S->bucket_nv, S->bucket_tri,
                                S->bucket_nt, 0, why, sizeof why))
        cpl_bucket_content_free(&run->bc); /* an open cup: no content, k_phi not reckoned */
    const int rc = run_init(run);
    if (rc) {
        cpl_err_copy(&run->err, msg, msg_size);
        cpl_run_free(&run);
        return rc;
    }
    *out = run;
    return CPL_OK;
}

int cpl_run_advance_sim(cpl_sim *sim, double t1_s, double fallback_s)
{
    const double t = cpl_sim_get_time(sim);
    int rc = cpl_sim_advance_to(sim, t1_s);
    if (!rc && cpl_sim_get_time(sim) <= t) /* the interval does not fit: one more exchange */
        rc = cpl_sim_advance_to(sim, t + fallback_s);
    return rc;
}

/* The first time k every (k integer) after t + eps. Computed, not stepped: `next += every`
 * stops moving when every is below next's resolution. */
static double next_due(double every, double t, double eps)
{
    const double k = floor((t + eps) / every) + 1;
    double next = k * every;
    if (!(next > t + eps)) next = (k + 1) * every; /* k rounded down */
    if (!(next > t + eps)) next = t + eps + every; /* every below t's resolution */
    return next;
}

/* Particles and machine together, from the first particle on: ParaView's readers fail on a
 * grid without points, and the two series keep the same times. */
static int snapshot(cpl_run *run)
{
    const int any = dem_particle_count(run->d) > 0;
    if ((any && (dem_io_snap_write(run->snap) || cpl_geom_write(run->geo))) ||
        ((run->S->wear_buckets || run->S->wear_casing) && dem_io_wear_write(run->d, run->prefix)))
        return rfail(run, CPL_E_IO, "snapshot: %s %s", dem_ctx_errmsg(run->d),
                     cpl_geom_errmsg(run->geo));
    return any ? note_snapshot(run) : CPL_OK;
}

/* The snapshot due at the run's time, if one is. */
static int snapshot_due(cpl_run *run)
{
    const double dt = run->dt, t = run->t;
    if (!run->snap || t < run->next_snap - 0.5 * dt) return CPL_OK;
    if (snapshot(run)) return CPL_E_IO;
    run->next_snap = next_due(run->s.snapshot_every_s, t, 0.5 * dt);
    return CPL_OK;
}

/* A contact deeper than the limit (the deepest of the run so far: dem/diag.h): the step does
 * not resolve the loads, and what follows would be particles inside parts. The run stops.
 * The limit is the DEM case's run.max_overlap_R when the case states it (sphere-part and
 * sphere-sphere); else 2 R (a sphere wholly through the part) for sphere-part contacts only:
 * a coupled machine pinches a few spheres legitimately deep (1.34 R between the belt's leg
 * parts and the boot drum in the shaped-boot scooping runs, docs/validation.md), a blown-up
 * step sinks them by several radii. */
static int check_overlap(cpl_run *run)
{
    const mdl_dem_run *R = run->S->run;
    const int stated = R && R->max_overlap_line > 0;
    const double lim = !R ? 0 : stated ? R->max_overlap_R : R->max_overlap_R > 0 ? 2.0 : 0;
    dem_diag_contacts dc;
    if (!(lim > 0) || dem_diag_get_contacts(run->d, &dc)) return CPL_OK;
    const char *pn = "";
    if (dc.part_overlap_R > lim) {
        dem_part_get_name(run->d, dc.part, &pn);
        return rfail(run, CPL_E_UNSTABLE, "t = %.6g s: sphere %lld is %.3g of its radius inside "
                     "part %d (%s) at (%.4g, %.4g, %.4g) m, beyond %g (run.max_overlap_R of the "
                     "DEM case%s): the step does not resolve the loads (gravity, speeds, "
                     "stiffness); the run stops", dc.part_t_s, (long long)dc.part_id,
                     dc.part_overlap_R, dc.part, pn[0] ? pn : "unnamed", dc.part_pos_m[0],
                     dc.part_pos_m[1], dc.part_pos_m[2], lim,
                     stated ? "" : " not given: a coupled run's default");
    }
    if (stated && dc.pair_overlap_R > lim)
        return rfail(run, CPL_E_UNSTABLE, "t = %.6g s: spheres %lld and %lld overlap by %.3g of "
                     "the smaller radius at (%.4g, %.4g, %.4g) m, beyond run.max_overlap_R = %g "
                     "of the DEM case: the step does not resolve the loads; the run stops",
                     dc.pair_t_s, (long long)dc.pair_id[0], (long long)dc.pair_id[1],
                     dc.pair_overlap_R, dc.pair_pos_m[0], dc.pair_pos_m[1], dc.pair_pos_m[2],
                     lim);
    return CPL_OK;
}

/* Energy the integration creates (mdl_dem_energy_gain against the DEM case's
 * run.max_energy_gain): a sphere pinched between a bucket and a drum rattles there and its
 * contacts burn ten times what the balance allows (docs/analyses.md, Wear); the run stops. */
static int check_energy(cpl_run *run)
{
    char why[512];
    if (!mdl_dem_energy_gain_check(run->d, run->S->run, run->t, why, sizeof why)) return CPL_OK;
    return rfail(run, CPL_E_UNSTABLE, "%s", why);
}

int cpl_run_step(cpl_run *run)
{
    const double dt = run->dt, t = run->t;
    if (!(t < run->s.duration_s - 0.5 * dt)) return CPL_RUN_DONE;
    if (snapshot_due(run)) return CPL_E_IO;
    const double t1 = fmin(run->s.duration_s, t + run->s.record_every_s);
    int rc = cpl_run_advance_sim(run->sim, t1, run->s.exchange_every * dt);
    if (rc) return rfail(run, rc, "t = %.6f s: %s", t, cpl_sim_errmsg(run->sim));
    run->t = cpl_sim_get_time(run->sim);
    if ((rc = check_overlap(run)) || (rc = check_energy(run))) return rc;
    return cpl_run_record(run, t);
}

void cpl_run_get_progress(const cpl_run *run, cpl_run_progress *p)
{
    const double wall = cpl_run_wall_s() - run->wall0;
    p->t_s = run->t, p->duration_s = run->s.duration_s, p->wall_s = wall;
    p->steps_per_s = (double)(dem_ctx_get_step(run->d) - run->step0) / fmax(wall, 1e-9);
    p->eta_s = wall / fmax(run->t, 1e-12) * (run->s.duration_s - run->t);
    p->t_off_s = run->t_off;
    p->last = run->n ? run->ser[run->n - 1] : NULL;
}

void cpl_run_get_series(const cpl_run *run, size_t *n, const double **rows)
{
    *n = run->n;
    *rows = run->n ? run->ser[0] : NULL;
}

int cpl_run_next_loss(cpl_run *run, char *buf, size_t n)
{
    const dem_diag_loss *L;
    size_t nl;
    dem_diag_get_losses(run->d, &L, &nl);
    if (run->losses_told >= nl) return 0;
    const dem_diag_loss *l = L + run->losses_told++;
    char b[64];
    snprintf(buf, n, "particle %lld left the domain at t = %.5f s from (%.4f, %.4f, %.4f) m at "
             "(%.3f, %.3f, %.3f) m/s; last touched %s at t = %.5f s", (long long)l->id,
             l->t_s - run->t_off, l->pos_m[0], l->pos_m[1], l->pos_m[2], l->vel_m_s[0],
             l->vel_m_s[1], l->vel_m_s[2], cpl_run_part_label(run, l->last_part, b, sizeof b),
             l->last_part_t_s - run->t_off);
    return 1;
}

/* the belt's leg parts, the buckets and their backing boxes (after the casing and the drums) */
static const char *sim_part_label(const cpl_run *run, int part, char *buf, size_t n)
{
    int lf = -1, ln = 0;
    cpl_sim_get_leg_parts(run->sim, &lf, &ln);
    if (lf >= 0 && part >= lf && part < lf + 2 * ln) {
        const int j = part - lf, leg = j / ln, g = j % ln;
        snprintf(buf, n, "%s-leg belt %d of %d", leg ? "down" : "up", g + 1, ln);
        return buf;
    }
    for (int k = 0; k < run->nb; k++) {
        int p = -1;
        if (!cpl_sim_get_bucket_part(run->sim, k, &p) && p == part) {
            snprintf(buf, n, "bucket %d", k);
            return buf;
        }
        if (!cpl_sim_get_bucket_backing_part(run->sim, k, &p) && p == part) {
            snprintf(buf, n, "belt under bucket %d", k);
            return buf;
        }
    }
    snprintf(buf, n, "part %d", part);
    return buf;
}

const char *cpl_run_part_label(const cpl_run *run, int part, char *buf, size_t n)
{
    const mdl_elevator_settings *S = run->S;
    if (part < 0) return "none";
    if (S->casing_first_part >= 0 && part >= S->casing_first_part &&
        part < S->casing_first_part + MDL_CASING_N)
        return mdl_casing_part_name(part - S->casing_first_part);
    if (S->drum_first_part >= 0 && part == S->drum_first_part + MDL_DRUM_BOOT) return "boot drum";
    if (S->drum_first_part >= 0 && part == S->drum_first_part + MDL_DRUM_HEAD) return "head drum";
    return sim_part_label(run, part, buf, n);
}

int cpl_run_checkpoint_due_snapshot(cpl_run *run) { return snapshot_due(run); }

int cpl_run_finish(cpl_run *run)
{
    /* the last snapshot of a run that reached its end (a run stopped at a checkpoint has
     * written the one due there, and its resumed run writes the rest) */
    const int at_end = !(run->t < run->s.duration_s - 0.5 * run->dt);
    if (at_end && run->snap && dem_particle_count(run->d) > 0 &&
        (dem_io_snap_write(run->snap) || cpl_geom_write(run->geo) || note_snapshot(run)))
        return rfail(run, CPL_E_IO, "snapshot: %s %s", dem_ctx_errmsg(run->d),
                     cpl_geom_errmsg(run->geo));
    if (run->n == 0)
        return rfail(run, CPL_E_INPUT, "%s: nothing simulated (t = %.6g s, duration %.6g s)",
                     run->S->name, run->t, run->s.duration_s);
    run->wall = cpl_run_wall_s() - run->wall0;
    cpl_run_reduce(run);
    run->finished = 1;
    return CPL_OK;
}
