/* The coupled loop: DEM and drive train exchanging bucket kinematics and loads.
 *
 * Staggered explicit co-simulation. At the start of an exchange interval [t, t + m dt] the
 * drive's belt state gives each bucket's pose and velocity; within the interval the bucket parts
 * move rigidly with that velocity (pose extrapolated each DEM step, so the geometry does not
 * jump when m > 1); the particles' force and moment on each bucket are averaged over the m
 * steps (the impulse over the interval divided by its length) and held constant on the belt
 * while CVODE integrates the same interval. The exchange interval is a setting whose effect is
 * measured (tests, docs), not assumed. */
#include <cpl/sim.h>

#include "belt_legs.h"
#include "err.h"
#include "sim_impl.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <time.h>

#include <dem/dem.h>
#include <dem/diag.h>
#include <dem/part.h>
#include <drive/ctx.h>

#define fail(sim, code, ...) CPL_FAIL(&(sim)->err, (code), __VA_ARGS__)

cpl_err *cpl_sim_err_(cpl_sim *sim) { return sim ? &sim->err : NULL; }


cpl_settings cpl_settings_default(void)
{
    cpl_settings s = {.exchange_every = 1, .bucket_material = 0, .buckets_in_dem = 1,
                      .drum_part = {-1, -1}};
    return s;
}

int cpl_sim_create(dem_ctx *dem, drive_ctx *drive, const cpl_settings *s, cpl_sim **out)
{
    *out = NULL;
    cpl_sim *sim = calloc(1, sizeof *sim);
    if (!sim) {
        if (!s->borrow_dem) dem_ctx_free(&dem);
        drive_ctx_free(&drive);
        return CPL_E_NOMEM;
    }
    sim->dem = dem;
    sim->drive = drive;
    sim->s = *s;
    *out = sim;
    if (s->exchange_every < 1)
        return fail(sim, CPL_E_INPUT, "exchange_every = %d: must be >= 1", s->exchange_every);
    if (s->buckets_in_dem && (!s->bucket_vert || !s->bucket_tri || !s->bucket_nv || !s->bucket_nt))
        return fail(sim, CPL_E_INPUT, "buckets in the DEM need a bucket mesh");
    if (s->buckets_in_dem) {
        sim->vert = malloc(3 * s->bucket_nv * sizeof *sim->vert);
        sim->tri = malloc(3 * s->bucket_nt * sizeof *sim->tri);
        if (!sim->vert || !sim->tri) return CPL_E_NOMEM;
        memcpy(sim->vert, s->bucket_vert, 3 * s->bucket_nv * sizeof *sim->vert);
        memcpy(sim->tri, s->bucket_tri, 3 * s->bucket_nt * sizeof *sim->tri);
        sim->s.bucket_vert = sim->vert;
        sim->s.bucket_tri = sim->tri;
    }
    return CPL_OK;
}

void cpl_sim_free(cpl_sim **psim)
{
    if (!psim || !*psim) return;
    cpl_sim *sim = *psim;
    if (!sim->s.borrow_dem) dem_ctx_free(&sim->dem);
    drive_ctx_free(&sim->drive);
    cpl_legs_free(&sim->legs);
    free(sim->vert);
    free(sim->tri);
    free(sim->part);
    free(sim->back);
    free(sim->load);
    free(sim->acc);
    free(sim->imp);
    free(sim->s0);
    free(sim->bs);
    free(sim);
    *psim = NULL;
}

const char *cpl_sim_errmsg(const cpl_sim *sim) { return sim ? sim->err.msg : ""; }

int cpl_sim_set_err_handler(cpl_sim *sim, cpl_err_handler fn, void *user)
{
    cpl_err_set_handler(&sim->err, fn, user);
    return CPL_OK;
}
double cpl_sim_get_time(const cpl_sim *sim) { return sim->t; }
dem_ctx *cpl_sim_get_dem(cpl_sim *sim) { return sim->dem; }
drive_ctx *cpl_sim_get_drive(cpl_sim *sim) { return sim->drive; }

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void cpl_bucket_backing_box(double w0, double width, double plate, double depth, double box[6])
{
    const double b[6] = {w0 - 0.5 * depth, 0, 0.5 * plate, 0.5 * depth, 0.5 * width, 0.5 * plate};
    memcpy(box, b, sizeof b);
}

void cpl_bucket_rotation(double a, double R[9])
{
    const double c = cos(a), s = sin(a);
    const double r[9] = {-s, 0, c, 0, -1, 0, c, 0, s};
    memcpy(R, r, sizeof r);
}

void cpl_path_eval(double r, double H, double s, double pos[3], double *angle, double *dads)
{
    const double L = 2 * H + 2 * M_PI * r;
    s = fmod(s, L);
    if (s < 0) s += L;
    double x, z, a, k = 0;
    if (s < H) { /* up leg */
        x = -r, z = s, a = M_PI / 2;
    } else if (s < H + M_PI * r) { /* head wrap, from (-r, H) over the top */
        const double th = (s - H) / r;
        x = -r * cos(th), z = H + r * sin(th), a = M_PI / 2 - th, k = -1 / r;
    } else if (s < 2 * H + M_PI * r) { /* down leg */
        x = r, z = H - (s - H - M_PI * r), a = -M_PI / 2;
    } else { /* boot wrap, from (r, 0) under the bottom */
        const double th = (s - 2 * H - M_PI * r) / r;
        x = r * cos(th), z = -r * sin(th), a = -M_PI / 2 - th, k = -1 / r;
    }
    if (pos) pos[0] = x, pos[1] = 0, pos[2] = z;
    if (angle) *angle = a;
    if (dads) *dads = k;
}

double cpl_path_locate(double r, double H, const double p[3])
{
    const double x = p[0], z = p[2];
    if (z > H) { /* head wrap: angle from (-r, H) clockwise seen from +y */
        double th = atan2(z - H, -x); /* 0 at (-r, H), pi/2 at the top */
        if (th < 0) th = x < 0 ? 0 : M_PI;
        return H + r * th;
    }
    if (z < 0) {
        double th = atan2(-z, x); /* 0 at (r, 0), pi/2 at the bottom */
        if (th < 0) th = x > 0 ? 0 : M_PI;
        return 2 * H + M_PI * r + r * th;
    }
    return x < 0 ? z : H + M_PI * r + (H - z);
}

static int bucket_get(cpl_sim *sim, int k, bucket_state *b)
{
    if (sim->s.prescribed_speed_m_s > 0) {
        const drive_params *p = drive_get_params(sim->drive);
        const double v = sim->s.prescribed_speed_m_s, s = sim->s0[k] + v * (sim->t - sim->t0);
        double dads;
        cpl_path_eval(p->drum_radius_m, p->head_height_m, s, b->pos, &b->a, &dads);
        b->vel[0] = v * cos(b->a), b->vel[1] = 0, b->vel[2] = v * sin(b->a);
        b->om = -dads * v; /* omega about +y is minus the rate of the tangent angle */
        return 0;
    }
    return drive_get_bucket_pose(sim->drive, k, b->pos, &b->a, b->vel, &b->om);
}

/* Place bucket k at the pose extrapolated by tau from state b. The drive reports omega about
 * +y (right-hand), under which the tangent angle a (from +x towards +z) decreases: a rotation
 * about +y by phi turns +z towards +x (tests/coupling: finite-difference check). First order
 * in the interval (p + v tau, the velocity held): a second-order extrapolation with the last
 * interval's acceleration made the DEM/drive loop unstable in shaped-boot scooping at 0.39 m/s
 * (a sphere crushed at the boot drum, the audit running away to -700 J in 0.2 s); the
 * exchange's energy error is corrected instead (exchange_correct). */
static int bucket_place(cpl_sim *sim, int k, const bucket_state *b, double tau)
{
    double pos[3], R[9], w[3] = {0, b->om, 0};
    for (int q = 0; q < 3; q++) pos[q] = b->pos[q] + tau * b->vel[q];
    cpl_bucket_rotation(b->a - tau * b->om, R);
    int rc = dem_part_set_pose(sim->dem, sim->part[k], pos, R);
    if (!rc) rc = dem_part_set_velocity(sim->dem, sim->part[k], b->vel, w);
    if (!rc) rc = dem_part_set_torque_point(sim->dem, sim->part[k], pos);
    if (!rc && sim->back && sim->back[k] >= 0) { /* the belt box: rigidly with the bucket */
        const double *c = sim->s.bucket_backing;
        double o[3], pb[3], vb[3];
        for (int q = 0; q < 3; q++) o[q] = R[3 * q] * c[0] + R[3 * q + 1] * c[1] + R[3 * q + 2] * c[2];
        for (int q = 0; q < 3; q++) pb[q] = pos[q] + o[q];
        vb[0] = b->vel[0] + b->om * o[2], vb[1] = b->vel[1], vb[2] = b->vel[2] - b->om * o[0];
        rc = dem_part_set_pose(sim->dem, sim->back[k], pb, R);
        if (!rc) rc = dem_part_set_velocity(sim->dem, sim->back[k], vb, w);
        if (!rc) rc = dem_part_set_torque_point(sim->dem, sim->back[k], pos);
    }
    return rc;
}

/* Energy stored in the particles: kinetic, rotational, potential and the elastic energy held
 * in their contacts (with each other and with parts). The DEM's dissipation is what the
 * contacts took and do not hold (dem_ctx_get_energy: W_parts_in - W_contacts - (U - U0)), so
 * the held part U belongs to the store; without it the audit has a hole of U(end) - U(start):
 * small for a loose bed, not for buckets digging a dense one (docs/coupled-run.md). */
static double stored_particles(const dem_ctx *dem, double *diss, double *removed)
{
    dem_energy e;
    dem_ctx_get_energy(dem, &e);
    if (diss) *diss = e.dissipated_J;
    if (removed) *removed = e.removed_J;
    return e.kinetic_J + e.rotational_J + e.potential_J + e.elastic_J;
}

static double stored_drive(drive_ctx *d, drive_energy *e)
{
    drive_get_energy(d, e);
    return e->kinetic_J + e->potential_J + e->elastic_J;
}

/* Energy of the particles with id > max_id (inserted since the last look), the new max id.
 * Potential about z = 0 as dem_ctx_get_energy: -m g . x. Runs only when the largest id grew. */
static void account_inserted(cpl_sim *sim)
{
    /* by id, not by count: removals can keep the count flat while insertions go on; and the
     * DEM's own account, which knows clumps (a member is not a sphere of I = 0.4 m r^2) */
    const int64_t mx = dem_particle_max_id(sim->dem);
    if (mx > sim->max_id) {
        dem_energy e;
        dem_ctx_get_energy_above_id(sim->dem, sim->max_id, &e);
        sim->inserted += e.kinetic_J + e.rotational_J + e.potential_J;
        sim->max_id = mx;
    }
    sim->n_seen = dem_particle_count(sim->dem);
}

/* Turn the drum parts at the drive's drum speeds (the belt on them moves with the drum), the
 * boot drum at the take-up travel (positive down). */
static int drums_place(cpl_sim *sim)
{
    if (sim->s.drum_part[0] < 0 && sim->s.drum_part[1] < 0) return 0;
    /* The drums turn at the drive's own drum speeds, read from its state every interval: the
     * DEM books the drums' work with these, the drive the drum loads' work with its own, and
     * with the drum loads fed back the two must agree: a drum part turning at any other speed
     * (the belt's, where the belt slips or the boot drum creeps) puts the difference into the
     * exchange error. */
    double wb = 0, wh = 0, u = 0;
    const double r = drive_get_params(sim->drive)->drum_radius_m;
    if (sim->s.prescribed_speed_m_s > 0) {
        wb = wh = sim->s.prescribed_speed_m_s / r;
    } else if (drive_get_drum_state(sim->drive, &wh, &wb, &u)) {
        return -1;
    }
    const double H = drive_get_params(sim->drive)->head_height_m;
    const double R[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0}, v0[3] = {0, 0, 0};
    for (int k = 0; k < 2; k++) {
        const int p = sim->s.drum_part[k];
        if (p < 0) continue;
        const double pos[3] = {0, 0, k ? H : -u}, w[3] = {0, k ? wh : wb, 0};
        sim->drum_w[k] = w[1];
        if (dem_part_set_pose(sim->dem, p, pos, R) || dem_part_set_velocity(sim->dem, p, v0, w) ||
            dem_part_set_torque_point(sim->dem, p, pos))
            return -1;
    }
    return 0;
}

int cpl_sim_set_drum_loads_reported_only(cpl_sim *sim, int on)
{
    if (sim->initialised) return fail(sim, CPL_E_INPUT, "drum_loads_reported_only after init");
    sim->drum_loads_reported_only = on != 0;
    return CPL_OK;
}

int cpl_sim_init(cpl_sim *sim)
{
    int rc = drive_ctx_init(sim->drive);
    if (rc) return fail(sim, CPL_E_INPUT, "drive: %s", drive_ctx_errmsg(sim->drive));
    sim->nb = drive_get_n_buckets(sim->drive);
    sim->part = calloc((size_t)sim->nb + 1, sizeof *sim->part);
    sim->back = malloc(((size_t)sim->nb + 1) * sizeof *sim->back);
    if (sim->back)
        for (int k = 0; k <= sim->nb; k++) sim->back[k] = -1;
    sim->load = calloc(6 * (size_t)sim->nb + 1, sizeof *sim->load);
    sim->acc = calloc(6 * (size_t)sim->nb + 1, sizeof *sim->acc);
    sim->imp = calloc(6 * (size_t)sim->nb + 1, sizeof *sim->imp);
    sim->s0 = calloc((size_t)sim->nb + 1, sizeof *sim->s0);
    sim->bs = calloc((size_t)sim->nb + 1, sizeof *sim->bs);
    if (!sim->part || !sim->back || !sim->load || !sim->acc || !sim->s0 || !sim->bs || !sim->imp)
        return fail(sim, CPL_E_NOMEM, "out of memory");
    sim->t = sim->t0 = drive_get_time(sim->drive);
    if (sim->s.prescribed_speed_m_s > 0) {
        const drive_params *p = drive_get_params(sim->drive);
        for (int k = 0; k < sim->nb; k++) {
            double pos[3];
            drive_get_bucket_pose(sim->drive, k, pos, NULL, NULL, NULL);
            sim->s0[k] = cpl_path_locate(p->drum_radius_m, p->head_height_m, pos);
        }
    }
    for (int k = 0; k < sim->nb && sim->s.buckets_in_dem; k++) {
        rc = dem_part_create_trimesh(sim->dem, sim->vert, sim->s.bucket_nv, sim->tri,
                                     sim->s.bucket_nt, sim->s.bucket_material, &sim->part[k]);
        if (!rc) {
            char nm[32];
            snprintf(nm, sizeof nm, "bucket %d", k);
            rc = dem_part_set_name(sim->dem, sim->part[k], nm);
        }
        if (!rc && sim->s.wear_buckets) /* wear: the bucket's account (dem/wear.h) */
            rc = dem_part_set_wear(sim->dem, sim->part[k], sim->s.wear_k_w,
                                   sim->s.wear_hardness_Pa);
        if (rc) return fail(sim, CPL_E_INPUT, "bucket %d: %s", k, dem_ctx_errmsg(sim->dem));
    }
    for (int k = 0; k < sim->nb && sim->s.buckets_in_dem && sim->s.bucket_backing[3] > 0; k++) {
        rc = dem_part_create_box(sim->dem, sim->s.bucket_backing + 3, sim->s.bucket_material,
                                 &sim->back[k]);
        if (!rc) {
            char nm[40];
            snprintf(nm, sizeof nm, "belt under bucket %d", k);
            rc = dem_part_set_name(sim->dem, sim->back[k], nm);
        }
        if (rc) return fail(sim, CPL_E_INPUT, "belt box under bucket %d: %s", k,
                            dem_ctx_errmsg(sim->dem));
    }
    for (int k = 0; k < sim->nb && sim->s.buckets_in_dem; k++) {
        bucket_state b = {0};
        rc = bucket_get(sim, k, &b) ? DEM_E_INPUT : DEM_OK;
        if (!rc) rc = bucket_place(sim, k, &b, 0.0);
        if (rc) return fail(sim, CPL_E_INPUT, "bucket %d: %s", k, dem_ctx_errmsg(sim->dem));
    }
    /* the belt's legs, then the drums at the drive's initial take-up travel, before the DEM
     * places its particles (inserters fill at init and must see the belt where it will be) */
    rc = cpl_legs_create(sim->dem, sim->drive, &sim->s.belt_legs, &sim->legs);
    if (!rc && sim->legs)
        rc = cpl_legs_place(sim->legs, sim->dem, sim->drive, sim->s.prescribed_speed_m_s, 0);
    if (rc) return fail(sim, CPL_E_INPUT, "belt legs: %s", dem_ctx_errmsg(sim->dem));
    if (drums_place(sim)) return fail(sim, CPL_E_INPUT, "drums: %s", dem_ctx_errmsg(sim->dem));
    rc = dem_ctx_init(sim->dem);
    if (!rc) rc = dem_diag_enable(sim->dem, 1); /* the run's record: lost particles, overlaps */
    if (rc) return fail(sim, CPL_E_INPUT, "dem: %s", dem_ctx_errmsg(sim->dem));
    drive_energy de;
    sim->e0_drive = stored_drive(sim->drive, &de);
    sim->ext0 = de.external_J;
    sim->e0_part = stored_particles(sim->dem, NULL, NULL);
    /* the particles present at init are the reference, not "inserted" */
    sim->max_id = dem_particle_max_id(sim->dem);
    sim->n_seen = dem_particle_count(sim->dem);
    sim->initialised = 1;
    return CPL_OK;
}

/* Hand the interval's mean loads to the drive, with the exchange's energy error put back.
 *
 * The DEM books the buckets' work on the particles with the velocity each part was given over
 * the interval (v at its start: bucket_place), the drive the held loads' work along the motion
 * CVODE integrates (v + a tau, and its own map of a bucket load onto the belt, which differs
 * from the bucket pose's rates by ~1 %: measured with constant loads). Their sum, the exchange
 * error X = bucket_work + load_work, is energy the staggered scheme creates; under impulsive
 * loads it is systematic, F . a dt^2 / 2 per step with F and a correlated (the load
 * decelerates the bucket): 9.0 J of 58.6 J bucket work in 1.5 s of shaped-boot scooping at
 * 1.58 m/s (docs/coupled-run.md). As in the nearly energy-preserving coupling element of
 * Benedikt, Watzenig and Hofer (2013, Math. Comput. Model. Dyn. Syst. 19: 451-470), the error
 * so far is returned in the next interval: each loaded bucket k gets, on top of its mean load,
 * a force c_k along its velocity v_k with c_k . v_k T = -X w_k (T the interval, w_k its share
 * of sum |F_k . v_k|), at most half its load's magnitude (the rest waits for the next
 * interval). The correction is a force of order F a T / v, it acts along the belt (whose
 * inertia is the whole drive's), and it changes no pose: no new feedback through the
 * geometry. Its work is reported (cpl_energy.exchange_correction_J) so that the size of the
 * error it hides stays visible. */
static int exchange_correct(cpl_sim *sim, int nb, double T, double bw0)
{
    drive_energy de;
    drive_get_energy(sim->drive, &de);
    /* the error of the intervals completed on both sides: the DEM's bucket (and fed drum) work
     * before this interval (bw0) and the drive's load work so far (it has not run this one) */
    const double X = bw0 + de.external_J - sim->ext0;
    double wsum = 0;
    for (int k = 0; k < nb; k++) {
        const double *F = sim->load + 6 * k, *v = sim->bs[k].vel;
        wsum += fabs(F[0] * v[0] + F[1] * v[1] + F[2] * v[2]);
    }
    for (int k = 0; k < nb; k++) {
        double F[3], M[3];
        memcpy(F, sim->load + 6 * k, sizeof F);
        memcpy(M, sim->load + 6 * k + 3, sizeof M);
        const double *v = sim->bs[k].vel;
        const double v2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        const double Fm = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
        const double pw = fabs(F[0] * v[0] + F[1] * v[1] + F[2] * v[2]);
        if (wsum > 0 && pw > 0 && v2 > 1e-12 && X != 0) {
            double c = -X * (pw / wsum) / (v2 * T); /* c v: the force, c v . v T its work */
            const double cmax = 0.5 * Fm / sqrt(v2);
            if (c > cmax) c = cmax;
            if (c < -cmax) c = -cmax;
            for (int q = 0; q < 3; q++) F[q] += c * v[q];
            sim->corr_work += c * v2 * T;
        }
        int rc = drive_set_bucket_load(sim->drive, k, F, M);
        if (rc) return rc;
    }
    return 0;
}

/* Where the time goes, cheaply. The process CPU clock is a system call (measured 2-20 us on
 * the shared VM: with five reads per step it was the largest part of the "exchange" cost at
 * m = 1); the monotonic clock is read in user space (0.05-0.5 us). So every interval books
 * its segments' wall time, and only every CPU_SAMPLE-th interval also reads the CPU clock
 * around each segment and each DEM step; a segment's CPU time is then its
 * total wall time times the CPU / wall ratio of its sampled intervals (the ratio also covers
 * a multi-threaded DEM). */
enum { CPU_SAMPLE = 16 };

/* One exchange interval of m DEM steps. */
static int exchange(cpl_sim *sim, int m)
{
    const double dt = dem_ctx_get_dt(sim->dem);
    const int nb = sim->s.buckets_in_dem ? sim->nb : 0;
    bucket_state *bs = sim->bs;
    /* a sampled interval reads the CPU clock 2 m + 3 times: one interval in CPU_SAMPLE */
    const int sample = sim->tm.n_exchanges % CPU_SAMPLE == CPU_SAMPLE - 1; /* not the first */
    double w0 = wall_now(), c0 = sample ? cpu_now() : 0, tdem = 0, cdem = 0;
    int rc = 0;
    for (int k = 0; k < nb && !rc; k++) rc = bucket_get(sim, k, &bs[k]);
    if (!rc && drums_place(sim))
        return fail(sim, CPL_E_INPUT, "drums: %s", dem_ctx_errmsg(sim->dem));
    if (!rc && sim->legs &&
        cpl_legs_place(sim->legs, sim->dem, sim->drive, sim->s.prescribed_speed_m_s, 0))
        return fail(sim, CPL_E_INPUT, "belt legs: %s", dem_ctx_errmsg(sim->dem));
    memset(sim->acc, 0, 6 * (size_t)sim->nb * sizeof *sim->acc);
    const int coupled = !(sim->s.prescribed_speed_m_s > 0);
    const int drums_fed = coupled && !sim->drum_loads_reported_only;
    sim->drum_acc[0] = sim->drum_acc[1] = 0;
    const double bw0 = sim->bucket_work +
                       (drums_fed ? sim->drum_work + cpl_legs_work(sim->legs) : 0);
    for (int i = 0; i < m && !rc; i++) {
        for (int k = 0; k < nb && !rc; k++) rc = bucket_place(sim, k, &bs[k], (i + 1) * dt);
        if (rc) break;
        const double w1 = wall_now(), c1 = sample ? cpu_now() : 0;
        /* diagnostics (dem/diag.h): lost particles, deepest overlaps; counted as DEM time */
        rc = dem_diag_before_step(sim->dem);
        if (!rc) rc = dem_ctx_step(sim->dem, 1);
        if (!rc) rc = dem_diag_after_step(sim->dem);
        tdem += wall_now() - w1;
        if (sample) cdem += cpu_now() - c1;
        if (rc) break;
        sim->tm.n_dem_steps++;
        account_inserted(sim);
        for (int k = 0; k < 2; k++) {
            if (sim->s.drum_part[k] < 0) continue;
            double F[3], M[3];
            dem_part_get_load(sim->dem, sim->s.drum_part[k], F, M);
            sim->drum_work -= M[1] * sim->drum_w[k] * dt; /* the drum axle does not move */
            sim->drum_acc[k] += M[1];
        }
        if (sim->legs) cpl_legs_step(sim->legs, sim->dem, dt);
        for (int k = 0; k < nb; k++) {
            double F[3], M[3];
            dem_part_get_load(sim->dem, sim->part[k], F, M);
            if (sim->back[k] >= 0) { /* the belt under the bucket: same torque point */
                double Fb[3], Mb[3];
                dem_part_get_load(sim->dem, sim->back[k], Fb, Mb);
                for (int q = 0; q < 3; q++) F[q] += Fb[q], M[q] += Mb[q];
            }
            /* work of the bucket on the particles over this step: -(F . v + M . w) dt, with the
             * velocity the part had in the DEM over the step (bucket_place) */
            sim->bucket_work -= (F[0] * bs[k].vel[0] + F[1] * bs[k].vel[1] +
                                 F[2] * bs[k].vel[2] + M[1] * bs[k].om) * dt;
            for (int q = 0; q < 3; q++) {
                sim->acc[6 * k + q] += F[q];
                sim->acc[6 * k + 3 + q] += M[q];
            }
        }
    }
    if (rc) return fail(sim, CPL_E_UNSTABLE, "dem at t = %.6g s: %s", sim->t,
                        dem_ctx_errmsg(sim->dem));
    /* spheres fallen inside the belt loop leave the DEM before the nips close on them
     * (belt_legs.h); dem_ctx_get_taken counts them, the audit carries their energy out */
    long taken;
    double taken_kg;
    if (sim->legs && cpl_legs_take_inside(sim->legs, sim->dem, &taken, &taken_kg))
        return fail(sim, CPL_E_NOMEM, "belt legs: %s", dem_ctx_errmsg(sim->dem));
    /* the drums turn about world +y at the drive's speeds (drums_place): the particles' power
     * on drum k is M_y w, i.e. a resisting torque -M_y in the drive's sense; [0] is the boot
     * part, the drive's order is head, boot */
    if (drums_fed && drive_set_drum_loads(sim->drive, -sim->drum_acc[1] / m, -sim->drum_acc[0] / m))
        return fail(sim, CPL_E_INPUT, "drive: %s", drive_ctx_errmsg(sim->drive));
    if (drums_fed && sim->legs && cpl_legs_feed(sim->legs, sim->drive, m))
        return fail(sim, CPL_E_INPUT, "drive: %s", drive_ctx_errmsg(sim->drive));
    for (int k = 0; k < nb; k++)
        for (int q = 0; q < 6; q++) {
            sim->load[6 * k + q] = sim->acc[6 * k + q] / m;
            sim->imp[6 * k + q] += sim->acc[6 * k + q] * dt;
        }
    if (coupled && nb > 0) {
        rc = exchange_correct(sim, nb, m * dt, bw0);
        if (rc) return fail(sim, CPL_E_INPUT, "drive: %s", drive_ctx_errmsg(sim->drive));
    }
    const double t1 = sim->t + m * dt;
    const double w2 = wall_now(), c2 = sample ? cpu_now() : 0;
    if (coupled) {
        rc = drive_advance_to(sim->drive, t1);
        if (rc) return fail(sim, CPL_E_NOCONV, "drive: %s", drive_ctx_errmsg(sim->drive));
    }
    const double w3 = wall_now();
    sim->tm.drive_s += w3 - w2;
    sim->tm.dem_s += tdem;
    sim->tm.exchange_s += (w2 - w0) - tdem;
    if (sample) {
        const double c3 = cpu_now();
        sim->smp_wall[0] += tdem, sim->smp_cpu[0] += cdem;
        sim->smp_wall[1] += w3 - w2, sim->smp_cpu[1] += c3 - c2;
        sim->smp_wall[2] += (w2 - w0) - tdem, sim->smp_cpu[2] += (c2 - c0) - cdem;
    }
    sim->tm.n_exchanges++;
    sim->t = t1;
    return CPL_OK;
}

int cpl_sim_advance_to(cpl_sim *sim, double t_s)
{
    if (!sim->initialised) return fail(sim, CPL_E_INPUT, "cpl_sim_advance_to before init");
    const double dt = dem_ctx_get_dt(sim->dem);
    const int m = sim->s.exchange_every;
    const double c0 = cpu_now(), w0 = wall_now();
    int rc = CPL_OK;
    while (!rc && sim->t + m * dt <= t_s * (1 + 1e-12)) rc = exchange(sim, m);
    sim->tm.total_cpu_s += cpu_now() - c0;
    sim->tm.total_s += wall_now() - w0;
    return rc;
}

int cpl_sim_rebase(cpl_sim *sim)
{
    if (!sim->initialised) return fail(sim, CPL_E_INPUT, "cpl_sim_rebase before init");
    if (sim->tm.n_exchanges)
        return fail(sim, CPL_E_INPUT, "cpl_sim_rebase after %ld exchanges: only before the run",
                    sim->tm.n_exchanges);
    drive_energy de;
    sim->e0_drive = stored_drive(sim->drive, &de);
    sim->e0_part = stored_particles(sim->dem, &sim->e0_diss, &sim->e0_removed);
    sim->bucket_work = sim->drum_work = sim->inserted = sim->corr_work = 0;
    cpl_legs_reset_work(sim->legs);
    sim->ext0 = de.external_J;
    dem_diag_reset(sim->dem); /* the record starts with the run, as the audit */
    memset(sim->imp, 0, 6 * (size_t)sim->nb * sizeof *sim->imp);
    memset(sim->load, 0, 6 * (size_t)sim->nb * sizeof *sim->load);
    sim->max_id = dem_particle_max_id(sim->dem);
    sim->n_seen = dem_particle_count(sim->dem);
    return CPL_OK;
}

int cpl_sim_settle(cpl_sim *sim, double duration_s, double *kinetic_J)
{
    if (!sim->initialised) return fail(sim, CPL_E_INPUT, "cpl_sim_settle before init");
    if (sim->tm.n_exchanges)
        return fail(sim, CPL_E_INPUT, "cpl_sim_settle after %ld exchanges: only before the run",
                    sim->tm.n_exchanges);
    if (!(duration_s >= 0)) return fail(sim, CPL_E_INPUT, "settle duration %g s", duration_s);
    /* the machine parked at its initial pose: the buckets where the drive puts them at t0, at
     * rest; the drums at rest (their poses are already set by init) */
    const int nb = sim->s.buckets_in_dem ? sim->nb : 0;
    const double v0[3] = {0, 0, 0};
    for (int k = 0; k < nb; k++) {
        bucket_state b = {0};
        if (bucket_get(sim, k, &b)) return fail(sim, CPL_E_INPUT, "bucket %d pose", k);
        b.vel[0] = b.vel[1] = b.vel[2] = b.om = 0;
        if (bucket_place(sim, k, &b, 0.0))
            return fail(sim, CPL_E_INPUT, "bucket %d: %s", k, dem_ctx_errmsg(sim->dem));
    }
    for (int k = 0; k < 2; k++)
        if (sim->s.drum_part[k] >= 0 && dem_part_set_velocity(sim->dem, sim->s.drum_part[k], v0, v0))
            return fail(sim, CPL_E_INPUT, "drum %d: %s", k, dem_ctx_errmsg(sim->dem));
    if (sim->legs && cpl_legs_place(sim->legs, sim->dem, sim->drive, sim->s.prescribed_speed_m_s, 1))
        return fail(sim, CPL_E_INPUT, "belt legs: %s", dem_ctx_errmsg(sim->dem));
    const double dt = dem_ctx_get_dt(sim->dem);
    const long n = (long)floor(duration_s / dt + 1e-9);
    double c0 = cpu_now(), w0 = wall_now();
    for (long i = 0; i < n; i += 1000) {
        const long k = n - i < 1000 ? n - i : 1000;
        if (dem_ctx_step(sim->dem, k))
            return fail(sim, CPL_E_UNSTABLE, "dem settling at step %ld: %s", i,
                        dem_ctx_errmsg(sim->dem));
    }
    sim->tm.dem_settle_cpu_s += cpu_now() - c0;
    sim->tm.dem_settle_s += wall_now() - w0;
    if (kinetic_J) {
        dem_energy e;
        dem_ctx_get_energy(sim->dem, &e);
        *kinetic_J = e.kinetic_J + e.rotational_J;
    }
    return cpl_sim_rebase(sim);
}

int cpl_sim_get_bucket_part(const cpl_sim *sim, int k, int *part)
{
    if (k < 0 || k >= sim->nb || !sim->s.buckets_in_dem) return CPL_E_INPUT;
    *part = sim->part[k];
    return CPL_OK;
}

void cpl_sim_get_leg_parts(const cpl_sim *sim, int *first, int *per_leg)
{
    cpl_legs_parts(sim->legs, first, per_leg);
}

int cpl_sim_get_bucket_backing_part(const cpl_sim *sim, int k, int *part)
{
    if (k < 0 || k >= sim->nb || !sim->back) return CPL_E_INPUT;
    *part = sim->back[k];
    return CPL_OK;
}

int cpl_sim_get_bucket_load(const cpl_sim *sim, int k, double F[3], double M[3])
{
    if (k < 0 || k >= sim->nb) return CPL_E_INPUT;
    memcpy(F, sim->load + 6 * k, 3 * sizeof *F);
    memcpy(M, sim->load + 6 * k + 3, 3 * sizeof *M);
    return CPL_OK;
}

int cpl_sim_get_bucket_impulse(const cpl_sim *sim, int k, double J[3], double H[3])
{
    if (k < 0 || k >= sim->nb || !sim->imp) return CPL_E_INPUT;
    memcpy(J, sim->imp + 6 * k, 3 * sizeof *J);
    memcpy(H, sim->imp + 6 * k + 3, 3 * sizeof *H);
    return CPL_OK;
}

int cpl_sim_get_energy(cpl_sim *sim, cpl_energy *e)
{
    memset(e, 0, sizeof *e);
    if (!sim->initialised) return fail(sim, CPL_E_INPUT, "energy before init");
    drive_energy de;
    double sd = stored_drive(sim->drive, &de), diss, removed;
    double sp = stored_particles(sim->dem, &diss, &removed);
    e->electric_in_J = de.electric_J;
    e->d_stored_drive_J = sd - sim->e0_drive;
    e->d_stored_particles_J = sp - sim->e0_part;
    e->drive_loss.motor_J = de.motor_loss_J, e->drive_loss.gear_J = de.gear_loss_J;
    e->drive_loss.belt_damping_J = de.belt_damping_J, e->drive_loss.slip_J = de.slip_J;
    e->drive_loss.effects_J = de.effects_J, e->drive_loss.stop_J = de.stop_J;
    e->dissipated_drive_J = de.motor_loss_J + de.gear_loss_J + de.belt_damping_J + de.slip_J +
                            de.effects_J + de.stop_J;
    e->dissipated_dem_J = diss - sim->e0_diss;
    e->carried_out_J = removed - sim->e0_removed;
    e->inserted_J = sim->inserted;
    e->bucket_work_J = sim->bucket_work;
    e->drum_work_J = sim->drum_work;
    e->leg_work_J = cpl_legs_work(sim->legs);
    e->load_work_J = de.external_J - sim->ext0;
    e->exchange_correction_J = sim->corr_work;
    e->drum_work_is_input = sim->s.prescribed_speed_m_s > 0 || sim->drum_loads_reported_only;
    const double belt_J = e->drum_work_J + e->leg_work_J;
    const double drum_in = e->drum_work_is_input ? belt_J : 0;
    e->exchange_J = e->bucket_work_J + e->load_work_J + (belt_J - drum_in);
    e->residual_J = e->electric_in_J + e->inserted_J + drum_in -
                    (e->d_stored_drive_J + e->d_stored_particles_J + e->dissipated_drive_J +
                     e->dissipated_dem_J + e->carried_out_J);
    e->relative = e->electric_in_J != 0 ? e->residual_J / e->electric_in_J : 0.0;
    return CPL_OK;
}

int cpl_sim_get_timing(const cpl_sim *sim, cpl_timing *out)
{
    *out = sim->tm;
    const double w[3] = {sim->tm.dem_s, sim->tm.drive_s, sim->tm.exchange_s};
    double c[3];
    for (int i = 0; i < 3; i++)
        c[i] = sim->smp_wall[i] > 0 ? w[i] * sim->smp_cpu[i] / sim->smp_wall[i] : 0;
    out->dem_cpu_s = c[0], out->drive_cpu_s = c[1], out->exchange_cpu_s = c[2];
    return CPL_OK;
}
