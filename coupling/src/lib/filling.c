/* The filling analyses of a coupled run (Gelnar & Zegzulka 2019, ch. 4, eqs 4.1, 4.11-4.12,
 * 4.15-4.17), as an observer between advances of the sim.
 *
 * Force along the running direction. Over the window between two observations the particles'
 * mean force on bucket k is the impulse difference dJ / dt (cpl_sim_get_bucket_impulse: exact
 * over any exchange interval); the bucket's attachment point moved by dp. The work the bucket
 * does against that force is dA = -dJ . dp / dt (the book's A = int F_h ds, eq 4.16, with the
 * force taken along the path; the moment about the attachment point, which also does work on a
 * drum wrap, is left out as the book leaves it out), and the force along the running direction
 * is F = dA / |dp|. Within a window the direction changes by at most |dp| / r (1.6 mm over a
 * 0.125 m wrap at 1.58 m/s and 1 ms), so the chord stands for the arc to 1e-5.
 *
 * Filling factor. The content of a bucket is the mass of the particles whose centres lie in its
 * interior below the brim (mdl_bucket_volume_eval_inside, up to heap_m above it when asked);
 * k_phi = m / (rho_v V_k) with the bulk density rho_v a setting (the book's volumetric weight).
 * It is taken when the bucket leaves the zone, i.e. after filling and before the head.
 *
 * Measured throughput. Particles are flagged by id when first seen beyond the discharge plane;
 * their mass over the measuring window divided by its length is Q_h measured, against eq 4.1
 * with the mean k_phi of the passes. With observations every millisecond a particle would have
 * to cross the chute region (>= 0.1 m) within 1 ms to be missed. */
#include <cpl/filling.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>
#include <dem/part.h>
#include <drive/ctx.h>
#include <mdl/bucket.h>
#include <mdl/bucket_volume.h>

#include "boot_bed.h"
#include "filling_impl.h"

#define ffail(f, code, ...) CPL_FAIL(&(f)->err, (code), __VA_ARGS__)

cpl_filling_settings cpl_filling_settings_default(void)
{
    cpl_filling_settings s = {.bulk_density_kg_m3 = NAN, .zone_from_m = NAN,
                              .zone_to_m = NAN, .heap_m = 0, .discharge_x_m = NAN,
                              .discharge_z_m = NAN, .measure_from_s = NAN, .fall_height_m = 0};
    return s;
}

double cpl_filling_eq411_N(double m_b_kg, double v1_m_s, double v_m_s, double pitch_m)
{
    return m_b_kg * (v1_m_s + v_m_s) * v_m_s / pitch_m;
}

const char *cpl_filling_errmsg(const cpl_filling *f) { return f ? f->err.msg : ""; }

int cpl_filling_set_err_handler(cpl_filling *f, cpl_err_handler fn, void *user)
{
    cpl_err_set_handler(&f->err, fn, user);
    return CPL_OK;
}

void cpl_filling_free(cpl_filling **pf)
{
    if (!pf || !*pf) return;
    cpl_filling *f = *pf;
    cpl_bucket_content_free(&f->bc);
    for (int k = 0; f->b && k < f->nb; k++)
        free(f->b[k].F), free(f->b[k].S), free(f->b[k].W), free(f->b[k].Z);
    free(f->part), free(f->b);
    free(f->ts);
    free(f->pass), free(f->flag), free(f->dlv_t), free(f->dlv_m);
    free(f->pw), free(f->tq), free(f->bed);
    free(f);
    *pf = NULL;
}

/* Means of the power, torque and bed series over the observations after ta (the measuring
 * window), and the power's scatter: the standard deviation of its means over successive bucket
 * pitches (one bucket passage each). */
static void window_means(const cpl_filling *f, double ta, cpl_filling_results *o)
{
    double P = 0, T = 0, B = 0;
    size_t n = 0;
    for (size_t i = 0; i < f->nobs; i++)
        if (f->ts[i] > ta) P += f->pw[i], T += f->tq[i], B += f->bed[i], n++;
    o->power_mean_W = n ? P / n : 0, o->torque_mean_N_m = n ? T / n : 0;
    o->bed_mean_kg = n ? B / n : 0;
    const double v = f->v_n ? f->v_sum / f->v_n : 0, tp = v > 0 ? f->pitch / v : 0;
    double s1 = 0, s2 = 0, acc = 0, t_open = ta;
    size_t m = 0, na = 0;
    for (size_t i = 0; tp > 0 && i < f->nobs; i++) {
        if (!(f->ts[i] > ta)) continue;
        acc += f->pw[i], na++;
        if (f->ts[i] >= t_open + tp) {
            const double mean = acc / na;
            s1 += mean, s2 += mean * mean, m++;
            acc = 0, na = 0, t_open = f->ts[i];
        }
    }
    o->power_pitch_means = m;
    o->power_sd_W = m > 1 ? sqrt(fmax(0, (s2 - s1 * s1 / m) / (m - 1))) : 0;
}

int cpl_filling_reserve(cpl_filling *f, size_t cap)
{
    if (cap < 1) cap = 1;
    int bad = 0;
#define GROW(ptr, size)                                                                          \
    do {                                                                                         \
        void *q_ = realloc((ptr), cap * (size));                                                 \
        if (q_) (ptr) = q_;                                                                      \
        else bad = 1;                                                                            \
    } while (0)
    GROW(f->ts, sizeof(double));
    GROW(f->dlv_t, sizeof(double));
    GROW(f->dlv_m, sizeof(double));
    GROW(f->pw, sizeof(double));
    GROW(f->tq, sizeof(double));
    GROW(f->bed, sizeof(double));
    for (int k = 0; k < f->nb; k++) {
        GROW(f->b[k].F, sizeof(double));
        GROW(f->b[k].S, sizeof(double));
        GROW(f->b[k].W, sizeof(double));
        GROW(f->b[k].Z, 1);
    }
#undef GROW
    if (bad) return CPL_E_NOMEM;
    f->capobs = cap;
    return CPL_OK;
}

/* (s - from) mod L < (to - from) mod L: the zone may wrap through s = 0 */
static int in_zone(const cpl_filling *f, double s)
{
    double a = fmod(s - f->s.zone_from_m, f->L), w = fmod(f->s.zone_to_m - f->s.zone_from_m, f->L);
    if (a < 0) a += f->L;
    if (w < 0) w += f->L;
    return a < w;
}

/* Content of bucket k now: mass and count of particles inside its interior. */
static void content(const cpl_filling *f, dem_ctx *d, int k, const dem_particle_view *v,
                    double *mass, long *count)
{
    double p[3], R[9];
    dem_part_get_pose(d, f->part[k], p, R);
    *mass = cpl_bucket_content_of(&f->bc, p, R, v, count, NULL, NULL);
}

static int grow(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap : 256;
    while (c < need) c *= 2;
    void *q = realloc(*p, c * size);
    if (!q) return -1;
    *p = q;
    *cap = c;
    return 0;
}

static int delivered_scan(cpl_filling *f, const dem_particle_view *v)
{
    for (size_t i = 0; i < v->n; i++) {
        if (!(v->x[i] > f->s.discharge_x_m && v->z[i] > f->s.discharge_z_m)) continue;
        const size_t id = (size_t)v->id[i];
        if (id >= f->capflag) {
            size_t c = f->capflag ? f->capflag : 4096;
            while (c <= id) c *= 2;
            unsigned char *q = realloc(f->flag, c);
            if (!q) return -1;
            memset(q + f->capflag, 0, c - f->capflag);
            f->flag = q, f->capflag = c;
        }
        if (!f->flag[id]) {
            f->flag[id] = 1;
            f->delivered += v->m[i];
        }
    }
    return 0;
}

static void close_pass(cpl_filling *f, int k, cpl_sim *sim, const dem_particle_view *v)
{
    bucket_obs *b = &f->b[k];
    cpl_filling_pass *c = &b->cur;
    c->t_out_s = f->t;
    content(f, cpl_sim_get_dem(sim), k, v, &c->content_kg, &c->content_count);
    const double mv = f->bc.Vk * f->s.bulk_density_kg_m3;
    c->k_phi = mv > 0 ? c->content_kg / mv : 0;
    c->force_mean_N = c->path_m > 0 ? c->work_J / c->path_m : 0;
    c->A_h_J_kg = c->content_kg > 0 ? c->work_J / c->content_kg : 0; /* eq 4.15, z_k = 1 */
    if (!grow((void **)&f->pass, &f->cappass, f->npass + 1, sizeof *f->pass))
        f->pass[f->npass++] = *c;
    b->open = 0;
}

/* uniform in [0, 1): xorshift64* (Vigna 2016), the observer's own stream */
static double rng_uniform(unsigned long long *x)
{
    *x ^= *x >> 12;
    *x ^= *x << 25;
    *x ^= *x >> 27;
    return (double)((*x * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

/* Circulation: the particles removed since the last look re-enter in the return box, each at
 * the first of up to 64 random points where it overlaps no particle (parts: the DEM checks). */
static void recirculate(cpl_filling *f)
{
    double kg;
    const long lost = dem_ctx_get_lost(f->dem, &kg);
    f->owed += lost - f->lost_seen;
    f->lost_seen = lost;
    const double r = f->s.return_radius_m;
    while (f->owed > 0) {
        dem_particle_view v;
        dem_particle_get_view(f->dem, &v);
        int placed = 0;
        for (int k = 0; k < 64 && !placed; k++) {
            double x[3];
            for (int q = 0; q < 3; q++)
                x[q] = f->s.return_lo_m[q] +
                       rng_uniform(&f->rng) * (f->s.return_hi_m[q] - f->s.return_lo_m[q]);
            int free_ = 1;
            for (size_t i = 0; i < v.n && free_; i++) {
                const double dx = v.x[i] - x[0], dy = v.y[i] - x[1], dz = v.z[i] - x[2],
                             rr = v.r[i] + r;
                free_ = dx * dx + dy * dy + dz * dz >= rr * rr;
            }
            if (!free_) continue;
            const dem_particle p = {.x_m = {x[0], x[1], x[2]}, .radius_m = r,
                                    .material = f->s.return_material};
            if (dem_particle_add(f->dem, &p, 1, NULL)) continue; /* a part there: next point */
            placed = 1;
        }
        if (!placed) break; /* the box is full now: owed to the next observation */
        f->owed--;
        f->returned++;
        f->returned_kg += f->return_mass;
    }
}

int cpl_filling_observe(cpl_filling *f, cpl_sim *sim)
{
    const double t = cpl_sim_get_time(sim);
    if (t < f->t) return ffail(f, CPL_E_INPUT, "observe at t = %.9g s after t = %.9g s", t, f->t);
    if (t == f->t) return CPL_OK;
    dem_ctx *d = cpl_sim_get_dem(sim);
    const double dt = t - f->t;
    const size_t w = f->nobs;
    if (w + 1 > f->capobs && cpl_filling_reserve(f, f->capobs ? 2 * f->capobs : 1024))
        return ffail(f, CPL_E_NOMEM, "filling series: out of memory");
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    f->t = t;
    for (int k = 0; k < f->nb; k++) {
        bucket_obs *b = &f->b[k];
        double J[3], H[3], p[3], R[9];
        cpl_sim_get_bucket_impulse(sim, k, J, H);
        dem_part_get_pose(d, f->part[k], p, R);
        double dA = 0, ds = 0;
        for (int q = 0; q < 3; q++) {
            const double dp = p[q] - b->p[q];
            dA -= (J[q] - b->J[q]) * dp;
            ds += dp * dp;
        }
        dA /= dt;
        ds = sqrt(ds);
        const double Fk = ds > 0 ? dA / ds : 0;
        const double s = cpl_path_locate(f->r, f->H, p);
        const int z = in_zone(f, s);
        f->v_sum += ds / dt, f->v_n++;
        b->A += dA;
        if (z && !b->in_zone) { /* entering: the pass starts with this window (a bucket
                                    already in the zone at create opens none) */
            memset(&b->cur, 0, sizeof b->cur);
            b->cur.bucket = k;
            b->cur.t_in_s = t - dt;
            b->open = 1;
        }
        if (b->open && (z || b->in_zone)) { /* the window in which it leaves still counts */
            b->cur.work_J += dA;
            b->cur.path_m += ds;
            if (Fk > b->cur.force_peak_N) b->cur.force_peak_N = Fk;
        }
        if (b->open && !z) close_pass(f, k, sim, &v);
        memcpy(b->J, J, sizeof J);
        memcpy(b->p, p, sizeof p);
        b->s = s;
        b->in_zone = z;
        b->F[w] = Fk;
        b->S[w] = s;
        b->W[w] = b->A;
        b->Z[w] = (unsigned char)z;
    }
    if (delivered_scan(f, &v)) return ffail(f, CPL_E_NOMEM, "out of memory (particle flags)");
    if (f->s.return_radius_m > 0) recirculate(f); /* v is stale from here on */
    f->ts[w] = t;
    f->dlv_t[w] = t, f->dlv_m[w] = f->delivered;
    drive_outputs o;
    drive_get_outputs(cpl_sim_get_drive(sim), &o);
    f->pw[w] = o.power_W, f->tq[w] = o.head_shaft_torque_N_m;
    dem_particle_get_view(d, &v); /* after the recirculation */
    f->bed[w] = cpl_boot_bed_kg(&v);
    f->nobs++;
    return CPL_OK;
}

int cpl_filling_create(cpl_sim *sim, const cpl_filling_settings *s, cpl_filling **out,
                       char *msg, size_t msg_size)
{
    *out = NULL;
    cpl_filling *f = calloc(1, sizeof *f);
    if (!f) {
        if (msg && msg_size) snprintf(msg, msg_size, "out of memory");
        return CPL_E_NOMEM;
    }
    f->s = *s;
    cpl_err_inherit(&f->err, cpl_sim_err_(sim));
    f->dem = cpl_sim_get_dem(sim);
    int rc = CPL_OK;
    drive_ctx *drv = cpl_sim_get_drive(sim);
    dem_ctx *d = cpl_sim_get_dem(sim);
    const drive_params *P = drive_get_params(drv);
    f->r = P->drum_radius_m, f->H = P->head_height_m;
    f->L = 2 * f->H + 2 * M_PI * f->r;
    f->nb = drive_get_n_buckets(drv);
    f->pitch = cpl_bucket_pitch_m(P->belt_length_m, f->nb);
    /* The zone in drum radii, so that it scales with the machine (the rig's r = 0.125 m gives
     * 0.25, 0.65 and 0.08 m): from 2 r above the boot drum axis on the down leg, where a
     * descending bucket (open side first) ploughs into the bed on the down side of the trough
     * before the wrap begins (measured on the rig's 1.58 m/s scooping case: 350 N at 0.04 m
     * above the axis), to 5.2 r up the up leg (above the feed inlet, 2.8 r on the rig); the
     * discharge plane 0.64 r outside the drum. */
    if (isnan(f->s.zone_from_m)) f->s.zone_from_m = 2 * f->H + M_PI * f->r - 2.0 * f->r;
    if (isnan(f->s.zone_to_m)) f->s.zone_to_m = 5.2 * f->r;
    if (isnan(f->s.discharge_x_m)) f->s.discharge_x_m = 1.64 * f->r;
    if (isnan(f->s.discharge_z_m)) f->s.discharge_z_m = 0.5 * f->H;
    if (!(f->s.bulk_density_kg_m3 > 0) || !isfinite(f->s.bulk_density_kg_m3))
        rc = ffail(f, CPL_E_INPUT, "filling: bulk_density_kg_m3 = %g: must be > 0",
                   f->s.bulk_density_kg_m3);
    else if (!isfinite(f->s.zone_from_m) || !isfinite(f->s.zone_to_m) ||
             fmod(fmod(f->s.zone_to_m - f->s.zone_from_m, f->L) + f->L, f->L) == 0)
        rc = ffail(f, CPL_E_INPUT, "filling: zone %g .. %g m: must be finite and of non-zero "
                   "length on the %g m loop", f->s.zone_from_m, f->s.zone_to_m, f->L);
    else if (!(f->s.heap_m >= 0))
        rc = ffail(f, CPL_E_INPUT, "filling: heap_m = %g: must be >= 0", f->s.heap_m);
    else if (!(f->s.fall_height_m >= 0))
        rc = ffail(f, CPL_E_INPUT, "filling: fall_height_m = %g: must be >= 0",
                   f->s.fall_height_m);
    else if (f->nb < 1)
        rc = ffail(f, CPL_E_INPUT, "filling: the sim has no buckets");
    else if (f->s.return_radius_m > 0) {
        dem_material mat;
        for (int q = 0; q < 3 && !rc; q++)
            if (!(f->s.return_hi_m[q] - f->s.return_lo_m[q] > 2 * f->s.return_radius_m))
                rc = ffail(f, CPL_E_INPUT, "filling: return box %c %g .. %g m: must be wider than "
                           "a particle (%g m)", "xyz"[q], f->s.return_lo_m[q],
                           f->s.return_hi_m[q], 2 * f->s.return_radius_m);
        if (!rc && dem_material_get(d, f->s.return_material, &mat))
            rc = ffail(f, CPL_E_INPUT, "filling: return_material = %d: no such DEM material",
                       f->s.return_material);
        if (!rc) {
            const double r = f->s.return_radius_m;
            f->return_mass = mat.density_kg_m3 * 4.0 / 3.0 * M_PI * r * r * r;
            f->rng = 0x9E3779B97F4A7C15ULL ^ (unsigned long long)f->s.return_seed;
            if (!f->rng) f->rng = 1;
            f->lost_seen = dem_ctx_get_lost(d, NULL);
        }
    }
    if (!rc) {
        char why[256];
        if (cpl_bucket_content_init(&f->bc, s->bucket_vert, s->bucket_nv, s->bucket_tri,
                                    s->bucket_nt, f->s.heap_m, why, sizeof why))
            rc = ffail(f, CPL_E_INPUT, "filling: %s", why);
    }
    if (!rc) {
        f->part = calloc((size_t)f->nb, sizeof *f->part);
        f->b = calloc((size_t)f->nb, sizeof *f->b);
        if (!f->part || !f->b) rc = ffail(f, CPL_E_NOMEM, "out of memory");
    }
    for (int k = 0; !rc && k < f->nb; k++) {
        if (cpl_sim_get_bucket_part(sim, k, &f->part[k])) {
            rc = ffail(f, CPL_E_INPUT, "filling: bucket %d is not a DEM part (buckets_in_dem = 0?)",
                       k);
            break;
        }
        double H[3], R[9];
        bucket_obs *b = &f->b[k];
        cpl_sim_get_bucket_impulse(sim, k, b->J, H);
        dem_part_get_pose(d, f->part[k], b->p, R);
        b->s = cpl_path_locate(f->r, f->H, b->p);
        b->in_zone = in_zone(f, b->s);
    }
    if (rc) {
        cpl_err_copy(&f->err, msg, msg_size);
        cpl_filling_free(&f);
        return rc;
    }
    f->t = f->t_first = cpl_sim_get_time(sim);
    /* particles already beyond the discharge plane at create do not count as delivered */
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    if (delivered_scan(f, &v)) {
        if (msg && msg_size) snprintf(msg, msg_size, "out of memory");
        cpl_filling_free(&f);
        return CPL_E_NOMEM;
    }
    f->delivered = 0;
    *out = f;
    return CPL_OK;
}

int cpl_filling_get_results(const cpl_filling *f, cpl_filling_results *o)
{
    memset(o, 0, sizeof *o);
    o->V_k_m3 = f->bc.Vk;
    o->brim_m = f->bc.brim;
    o->bulk_density_kg_m3 = f->s.bulk_density_kg_m3;
    o->pitch_m = f->pitch;
    o->belt_speed_m_s = f->v_n ? f->v_sum / f->v_n : 0;
    o->n_passes = f->npass;
    o->pass = f->pass;
    for (size_t i = 0; i < f->npass; i++) {
        o->k_phi_mean += f->pass[i].k_phi / f->npass;
        o->work_total_J += f->pass[i].work_J;
        o->content_total_kg += f->pass[i].content_kg;
    }
    o->A_h_J_kg = o->content_total_kg > 0 ? o->work_total_J / o->content_total_kg : 0;
    /* eq 4.1: Q_h = V_k k_phi (v / t_k) 3.6 rho_s [t/h] */
    o->Q_h_eq41_t_h = o->pitch_m > 0 ? f->bc.Vk * o->k_phi_mean * o->belt_speed_m_s / o->pitch_m *
                                           3.6 * f->s.bulk_density_kg_m3
                                     : 0;
    o->delivered_kg = f->delivered;
    const double t1 = f->t;
    double t0 = isnan(f->s.measure_from_s) ? 0.5 * (f->t_first + t1) : f->s.measure_from_s;
    if (t0 < f->t_first) t0 = f->t_first;
    /* delivered mass at t0: the last observation at or before it (0 before the first) */
    double m0 = 0, ta = f->t_first;
    for (size_t i = 0; i < f->nobs && f->dlv_t[i] <= t0; i++) m0 = f->dlv_m[i], ta = f->dlv_t[i];
    o->measure_from_s = ta;
    o->measure_to_s = t1;
    o->Q_h_measured_t_h = t1 > ta ? (f->delivered - m0) / (t1 - ta) * 3.6 : 0;
    window_means(f, ta, o);
    dem_ctx_get_lost(f->dem, &o->left_domain_kg);
    o->returned = f->returned;
    o->returned_kg = f->returned_kg;
    o->return_owed = f->owed;
    /* eq 4.11-4.12: F_s = V_k k_phi rho_v (v_1 + v) v / t_k, v_1 = sqrt(2 g h_1) */
    if (f->s.fall_height_m > 0 && o->pitch_m > 0) {
        double g[3];
        dem_ctx_get_gravity(f->dem, g);
        const double gm = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        const double v1 = sqrt(2 * gm * f->s.fall_height_m), v = o->belt_speed_m_s;
        o->F_s_eq411_N = cpl_filling_eq411_N(f->bc.Vk * o->k_phi_mean * f->s.bulk_density_kg_m3,
                                              v1, v, o->pitch_m);
    }
    return CPL_OK;
}

int cpl_filling_get_series(const cpl_filling *f, int k, size_t *n, const double **time_s,
                           const double **force_N, const double **path_m, const double **work_J)
{
    if (k < 0 || k >= f->nb) return CPL_E_INPUT;
    *n = f->nobs;
    if (time_s) *time_s = f->ts;
    if (force_N) *force_N = f->b[k].F;
    if (path_m) *path_m = f->b[k].S;
    if (work_J) *work_J = f->b[k].W;
    return CPL_OK;
}
