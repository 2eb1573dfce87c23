/* Discharge analysis of a coupled run: the observer of cpl/discharge.h.
 *
 * Physics it reports against (Gelnar & Zegzulka 2019, ch. 4.1):
 *  - pole method, eq 4.2-4.4: pole distance l_p = g / omega^2; gravity discharge when the pole
 *    lies outside the circle of the bucket's outer edge (l_p >= r_outer), centrifugal when it
 *    lies inside the circle of the inner edge (l_p <= r_inner), mixed between. The book names
 *    the radii r1/r2 inconsistently; we use the edges' radii as measured on the bucket mesh.
 *  - discharge start, eq 4.7-4.8: m r_s omega^2 sin(gamma) = m g, gamma measured from the
 *    horizontal through the drum axis in the running direction (the bucket rotation angle past
 *    the wrap entry): gamma = 90 deg at the mixed boundary, so that eq 4.9-4.10 (x = v sin(gamma)
 *    t, z = v cos(gamma) t - g t^2/2) throw a particle leaving at gamma along the drum tangent.
 * What is measured is not assumed: start and end angles, mass points, flow regime and fates
 * come from the particles' positions, not from these formulas.
 *
 * Cost: one pass over the particle view per observe (O(N)); per-id arrays grow with the largest
 * id seen (geometrically). Nothing runs unless observe is called. */
#include <cpl/discharge.h>

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>
#include <dem/part.h>
#include <dem/particle.h>
#include <drive/ctx.h>
#include <mdl/elevator.h>
#include "atomic_file.h"
#include "err.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define DEG (180.0 / M_PI)
#define MAX_RELEASES 4096

/* per-particle state */
enum { ST_NONE = 0, ST_IN, ST_LEFT, ST_CHUTE, ST_UP, ST_RETURN, ST_UNDECIDED };

typedef struct {
    cpl_discharge_result r;
    int64_t *mem;                 /* member ids */
    size_t nmem, capmem;
    double left_kg, front_kg;
    double sum_dth, sum_dt;       /* angle travelled and time on the wrap (omega) */
    int stop_crossed;
    double t_stop;
    long n_flying;
    cpl_discharge_sample *smp;
    size_t nsmp, capsmp;
    cpl_discharge_release *rel;
    size_t nrel, caprel;
    /* accumulators of the current observation */
    double fk, fx, fz, fvx, fvz, fxx, fzz, bk, bx, bz;
} pass;

typedef struct {
    int k, part;
    double th_prev, t_prev;       /* rad, s; NAN before the first look */
    double th;
    double p[3], R[9];
    int active;                   /* pass index or -1 */
    int capture;                  /* pass index capturing this observation, or -1 */
} follow;

struct cpl_discharge {
    cpl_discharge_geom g;
    int *want;                    /* buckets asked for (NULL: all) */
    int nwant;
    follow *fl;
    int nfl;                      /* 0 until the first observe */
    double ref, stop, settle;     /* rad, rad, s */
    pass *ps;
    int nps, capps;
    /* per id */
    unsigned char *st, *released;
    int *owner;
    uint32_t *seen;
    float *lx, *lz, *mk;          /* last seen position and mass (for particles that vanish) */
    size_t capid;
    uint32_t epoch;
    /* field */
    int field_on;
    cpl_discharge_field_spec fs;
    int nx, nz, fb;               /* raster size; followed index of the field bucket (-1) */
    double *fsum, *fvx, *fvz;
    long *fcnt, *frames;
    double *wsum;
    long *wcnt;
    double *fspeed, *fmvx, *fmvz, *wmean; /* means, filled by get_field */
    /* images */
    int nimg;
    cpl_discharge_image *img;
    double **imgbuf;              /* per image: 4 * n doubles */
    /* single-particle track */
    long long track_id;
    double *trk;
    size_t ntrk, captrk;
    cpl_err err;                  /* last failure and handler (err.h) */
};

#define dfail(o, code, ...) CPL_FAIL(&(o)->err, (code), __VA_ARGS__)

const char *cpl_discharge_regime_name(int regime)
{
    switch (regime) {
    case CPL_REGIME_GRAVITY: return "gravity";
    case CPL_REGIME_MIXED: return "mixed";
    case CPL_REGIME_CENTRIFUGAL: return "centrifugal";
    default: return "none";
    }
}

int cpl_discharge_geom_default(const mdl_bucket *b, const mdl_casing *casing, double r,
                               double H, double g, cpl_discharge_geom *out)
{
    if (!b || !casing || !out || !(r > 0) || !(H > 0) || !(g > 0) || !(b->height_m > 0) ||
        !(b->width_m > 0) || !(b->projection_m > 0))
        return CPL_E_INPUT;
    const double ta = tan(b->front_tilt_rad);
    const mdl_casing c = *casing;
    *out = (cpl_discharge_geom){
        .drum_radius_m = r, .head_height_m = H, .gravity_m_s2 = g,
        .rear_x_m = b->rear_offset_m, .bottom_depth_m = b->projection_m - b->height_m * ta,
        .height_m = b->height_m, .half_width_m = 0.5 * b->width_m, .tan_front = ta,
        .rim_margin_m = 0.01, .chute_x_m = c.outer_x_m, .shaft_z_m = c.discharge_opening_z_m[0]};
    return out->bottom_depth_m > 0 ? CPL_OK : CPL_E_INPUT;
}

void cpl_discharge_edge_radii(const cpl_discharge_geom *g, double *ri, double *ro)
{
    /* on the wrap the bucket's local x is radial and its local z tangential: an edge at local
     * (x, z) lies on the circle of radius sqrt((r + x)^2 + z^2) */
    const double r = g->drum_radius_m, h = g->height_m;
    const double xi = g->rear_x_m, xo = g->rear_x_m + g->bottom_depth_m + h * g->tan_front;
    if (ri) *ri = sqrt((r + xi) * (r + xi) + h * h);
    if (ro) *ro = sqrt((r + xo) * (r + xo) + h * h);
}

int cpl_discharge_pole_regime(double g, double omega, double ri, double ro, double *pole_m)
{
    if (pole_m) *pole_m = NAN;
    if (!(omega > 0) || !(g > 0) || !(ri <= ro)) return CPL_REGIME_NONE;
    const double lp = g / (omega * omega); /* eq 4.3 */
    if (pole_m) *pole_m = lp;
    return lp >= ro ? CPL_REGIME_GRAVITY : lp <= ri ? CPL_REGIME_CENTRIFUGAL : CPL_REGIME_MIXED;
}

double cpl_discharge_start_angle_eq48(double g, double r_s, double omega)
{
    const double s = g / (r_s * omega * omega); /* eq 4.8 */
    /* at the mixed speed itself s = 1 up to rounding: that is the top dead centre */
    return s > 0 && s <= 1 + 1e-12 ? asin(fmin(s, 1)) * DEG : NAN;
}

int cpl_discharge_create(const cpl_discharge_geom *g, cpl_discharge **out)
{
    if (!out) return CPL_E_INPUT;
    *out = NULL;
    if (!g || !(g->drum_radius_m > 0) || !(g->head_height_m > 0) || !(g->gravity_m_s2 > 0) ||
        !(g->bottom_depth_m > 0) || !(g->height_m > 0) || !(g->half_width_m > 0) ||
        !(g->rim_margin_m >= 0))
        return CPL_E_INPUT;
    cpl_discharge *o = calloc(1, sizeof *o);
    if (!o) return CPL_E_NOMEM;
    o->g = *g;
    o->ref = -5 / DEG, o->stop = 250 / DEG, o->settle = 0.5;
    o->fb = -1;
    *out = o;
    return CPL_OK;
}

void cpl_discharge_free(cpl_discharge **po)
{
    if (!po || !*po) return;
    cpl_discharge *o = *po;
    for (int i = 0; i < o->nps; i++) free(o->ps[i].mem), free(o->ps[i].smp), free(o->ps[i].rel);
    free(o->ps);
    free(o->want), free(o->fl);
    free(o->st), free(o->released), free(o->owner), free(o->seen), free(o->lx), free(o->lz), free(o->mk);
    free(o->fsum), free(o->fvx), free(o->fvz), free(o->fcnt), free(o->frames), free(o->wsum);
    free(o->wcnt), free(o->fspeed), free(o->fmvx), free(o->fmvz), free(o->wmean);
    for (int j = 0; j < o->nimg; j++) free(o->imgbuf[j]);
    free(o->img), free(o->imgbuf), free(o->trk);
    free(o);
    *po = NULL;
}

const char *cpl_discharge_errmsg(const cpl_discharge *o) { return o ? o->err.msg : ""; }

int cpl_discharge_set_err_handler(cpl_discharge *o, cpl_err_handler fn, void *user)
{
    cpl_err_set_handler(&o->err, fn, user);
    return CPL_OK;
}

int cpl_discharge_set_buckets(cpl_discharge *o, int n, const int *k)
{
    if (!o || n < 0 || (n > 0 && !k) || o->nfl) return CPL_E_INPUT;
    free(o->want);
    o->want = NULL, o->nwant = 0;
    if (!n) return CPL_OK;
    if (!(o->want = malloc((size_t)n * sizeof *o->want))) return CPL_E_NOMEM;
    memcpy(o->want, k, (size_t)n * sizeof *k);
    o->nwant = n;
    return CPL_OK;
}

int cpl_discharge_set_angles(cpl_discharge *o, double ref_deg, double stop_deg, double settle_s)
{
    if (!o || !isfinite(ref_deg) || !(stop_deg > ref_deg + 90) || !(settle_s >= 0))
        return o ? dfail(o, CPL_E_INPUT, "discharge: angles ref %g, stop %g deg, settle %g s: "
                         "need stop > ref + 90 deg and settle >= 0", ref_deg, stop_deg, settle_s)
                 : CPL_E_INPUT;
    o->ref = ref_deg / DEG, o->stop = stop_deg / DEG, o->settle = settle_s;
    return CPL_OK;
}

cpl_discharge_field_spec cpl_discharge_field_default(double r, double H)
{
    cpl_discharge_field_spec f = {.bucket = -1, .x0_m = -0.30, .x1_m = 0.30, .z0_m = H - 0.20,
                                  .z1_m = H + 0.30, .cell_m = 0.01, .angle0_deg = 30,
                                  .angle_step_deg = 10, .n_angles = 20, .n_windows = 3};
    const double top = H + r; /* pitch line at the top dead centre */
    snprintf(f.window_name[0], sizeof f.window_name[0], "start");
    snprintf(f.window_name[1], sizeof f.window_name[1], "middle");
    snprintf(f.window_name[2], sizeof f.window_name[2], "end");
    const double w[3][4] = {{-0.10, 0.10, top, top + 0.12},   /* over the top: release */
                            {0.10, 0.26, H, top + 0.12},      /* the throw, down side */
                            {0.10, 0.26, H - 0.20, H}};       /* in front of the chute */
    memcpy(f.window_m, w, sizeof w);
    return f;
}

int cpl_discharge_set_field(cpl_discharge *o, const cpl_discharge_field_spec *s)
{
    if (!o || !s) return CPL_E_INPUT;
    if (!(s->cell_m > 0) || !(s->x1_m > s->x0_m) || !(s->z1_m > s->z0_m) || s->n_angles < 1 ||
        !(s->angle_step_deg > 0) || s->n_windows < 0 || s->n_windows > CPL_DISCHARGE_MAX_WINDOWS)
        return dfail(o, CPL_E_INPUT, "discharge field: empty raster, angle list or bad window "
                     "count (cell %g m, %d angles, step %g deg, %d windows)", s->cell_m,
                     s->n_angles, s->angle_step_deg, s->n_windows);
    const int nx = (int)ceil((s->x1_m - s->x0_m) / s->cell_m - 1e-9);
    const int nz = (int)ceil((s->z1_m - s->z0_m) / s->cell_m - 1e-9);
    const size_t nc = (size_t)nx * nz * s->n_angles, nw = (size_t)s->n_windows * s->n_angles;
    double *a = calloc(nc, sizeof *a), *b = calloc(nc, sizeof *b), *c = calloc(nc, sizeof *c);
    double *m1 = calloc(nc, sizeof *m1), *m2 = calloc(nc, sizeof *m2), *m3 = calloc(nc, sizeof *m3);
    long *n = calloc(nc, sizeof *n), *fr = calloc((size_t)s->n_angles, sizeof *fr);
    double *ws = calloc(nw + 1, sizeof *ws), *wm = calloc(nw + 1, sizeof *wm);
    long *wc = calloc(nw + 1, sizeof *wc);
    if (!a || !b || !c || !n || !fr || !ws || !wc || !m1 || !m2 || !m3 || !wm) {
        free(a), free(b), free(c), free(n), free(fr), free(ws), free(wc);
        free(m1), free(m2), free(m3), free(wm);
        return CPL_E_NOMEM;
    }
    free(o->fsum), free(o->fvx), free(o->fvz), free(o->fcnt), free(o->frames), free(o->wsum);
    free(o->wcnt), free(o->fspeed), free(o->fmvx), free(o->fmvz), free(o->wmean);
    o->fsum = a, o->fvx = b, o->fvz = c, o->fcnt = n, o->frames = fr, o->wsum = ws, o->wcnt = wc;
    o->fspeed = m1, o->fmvx = m2, o->fmvz = m3, o->wmean = wm;
    o->fs = *s, o->nx = nx, o->nz = nz, o->field_on = 1;
    return CPL_OK;
}

int cpl_discharge_set_image_angles(cpl_discharge *o, int n, const double *deg)
{
    if (!o || n < 0 || (n && !deg)) return CPL_E_INPUT;
    cpl_discharge_image *im = calloc((size_t)n + 1, sizeof *im);
    double **buf = calloc((size_t)n + 1, sizeof *buf);
    if (!im || !buf) {
        free(im), free(buf);
        return CPL_E_NOMEM;
    }
    for (int j = 0; j < o->nimg; j++) free(o->imgbuf[j]);
    free(o->img), free(o->imgbuf);
    for (int j = 0; j < n; j++) im[j].angle_deg = deg[j];
    o->img = im, o->imgbuf = buf, o->nimg = n;
    return CPL_OK;
}

int cpl_discharge_set_track_id(cpl_discharge *o, long long id)
{
    if (!o || id < 0) return CPL_E_INPUT;
    o->track_id = id, o->ntrk = 0;
    return CPL_OK;
}

int cpl_discharge_get_track(const cpl_discharge *o, const double **txz, size_t *n)
{
    if (!o || !txz || !n) return CPL_E_INPUT;
    *txz = o->trk, *n = o->ntrk;
    return CPL_OK;
}

static int grow(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap : 64;
    while (c < need) c *= 2;
    void *q = realloc(*p, c * size);
    if (!q) return -1;
    *p = q, *cap = c;
    return 0;
}

static int grow_ids(cpl_discharge *o, int64_t max_id)
{
    if ((size_t)max_id < o->capid) return 0;
    size_t c = o->capid ? o->capid : 4096;
    while (c <= (size_t)max_id) c *= 2;
    unsigned char *st = realloc(o->st, c), *rl = realloc(o->released, c);
    if (st) o->st = st;
    if (rl) o->released = rl;
    int *ow = realloc(o->owner, c * sizeof *ow);
    if (ow) o->owner = ow;
    uint32_t *se = realloc(o->seen, c * sizeof *se);
    if (se) o->seen = se;
    float *lx = realloc(o->lx, c * sizeof *lx), *lz = realloc(o->lz, c * sizeof *lz);
    if (lx) o->lx = lx;
    if (lz) o->lz = lz;
    float *mk = realloc(o->mk, c * sizeof *mk);
    if (mk) o->mk = mk;
    if (!st || !rl || !ow || !se || !lx || !lz || !mk) return -1;
    memset(o->st + o->capid, 0, c - o->capid);
    memset(o->released + o->capid, 0, c - o->capid);
    for (size_t i = o->capid; i < c; i++) o->owner[i] = -1, o->seen[i] = 0;
    o->capid = c;
    return 0;
}

/* bucket-frame coordinates of a world point (R^T (x - p)) */
static void to_local(const follow *f, double x, double y, double z, double l[3])
{
    const double dx = x - f->p[0], dy = y - f->p[1], dz = z - f->p[2];
    const double *R = f->R;
    l[0] = R[0] * dx + R[3] * dy + R[6] * dz;
    l[1] = R[1] * dx + R[4] * dy + R[7] * dz;
    l[2] = R[2] * dx + R[5] * dy + R[8] * dz;
}

static int in_cavity(const cpl_discharge_geom *g, const double l[3])
{
    const double zc = fmin(fmax(l[2], 0), g->height_m);
    return l[0] > g->rear_x_m && l[0] < g->rear_x_m + g->bottom_depth_m + zc * g->tan_front &&
           fabs(l[1]) < g->half_width_m && l[2] > 0 && l[2] < g->height_m + g->rim_margin_m;
}

static double angle_of(const cpl_discharge_geom *g, const double p[3])
{
    const double s = cpl_path_locate(g->drum_radius_m, g->head_height_m, p);
    return (s - g->head_height_m) / g->drum_radius_m;
}

static int setup_follow(cpl_discharge *o, cpl_sim *sim)
{
    const int nb = drive_get_n_buckets(cpl_sim_get_drive(sim));
    const int n = o->nwant ? o->nwant : nb;
    if (!(o->fl = calloc((size_t)n, sizeof *o->fl))) return CPL_E_NOMEM;
    for (int i = 0; i < n; i++) {
        const int k = o->nwant ? o->want[i] : i;
        if (k < 0 || k >= nb || cpl_sim_get_bucket_part(sim, k, &o->fl[i].part))
            return dfail(o, CPL_E_INPUT, "discharge: bucket %d: the sim has buckets 0..%d", k,
                         nb - 1);
        o->fl[i].k = k, o->fl[i].th_prev = NAN, o->fl[i].active = -1, o->fl[i].capture = -1;
    }
    o->nfl = n;
    if (o->field_on && o->fs.bucket >= 0) {
        for (int i = 0; i < n; i++)
            if (o->fl[i].k == o->fs.bucket) o->fb = i;
        if (o->fb < 0)
            return dfail(o, CPL_E_INPUT, "discharge field: bucket %d is not followed",
                         o->fs.bucket);
    }
    return CPL_OK;
}

static int new_pass(cpl_discharge *o, follow *f, double t)
{
    if (o->nps == o->capps) {
        const int c = o->capps ? 2 * o->capps : 8;
        pass *p = realloc(o->ps, (size_t)c * sizeof *p);
        if (!p) return -1;
        o->ps = p, o->capps = c;
    }
    pass *p = &o->ps[o->nps];
    memset(p, 0, sizeof *p);
    cpl_discharge_result *r = &p->r;
    r->bucket = f->k, r->t_ref_s = t;
    r->start_deg = r->end_deg = r->p10_deg = r->p50_deg = r->p90_deg = r->p01_deg = NAN;
    r->start_s = r->end_s = r->t10_s = r->t90_s = r->discharge_time_s = NAN;
    r->front_fraction = r->omega_rad_s = r->content_speed_m_s = r->eq48_deg = NAN;
    r->pole_m = NAN;
    cpl_discharge_edge_radii(&o->g, &r->r_inner_m, &r->r_outer_m);
    f->active = f->capture = o->nps++;
    return 0;
}

static void regimes(const cpl_discharge *o, pass *p)
{
    cpl_discharge_result *r = &p->r;
    r->omega_rad_s = p->sum_dt > 0 ? p->sum_dth / p->sum_dt : NAN;
    r->content_speed_m_s = r->r_s_m * r->omega_rad_s;
    r->regime_pole = cpl_discharge_pole_regime(o->g.gravity_m_s2, r->omega_rad_s, r->r_inner_m,
                                               r->r_outer_m, &r->pole_m);
    r->eq48_deg = cpl_discharge_start_angle_eq48(o->g.gravity_m_s2, r->r_s_m, r->omega_rad_s);
    r->front_fraction = p->left_kg > 0 ? p->front_kg / p->left_kg : NAN;
    /* flow regime: where the content leaves. Centrifugal discharge throws it over the front lip
     * (pressed against the outer wall, book 4.1.3), gravity discharge lets it run off over the
     * inner edge as the bucket tips (4.1.1), mixed leaves as one cluster through the whole
     * opening (4.1.2). The thresholds 0.3 / 0.7 split the front fraction in thirds. */
    const double ff = r->front_fraction;
    r->regime_flow = isnan(ff) ? CPL_REGIME_NONE : ff < 0.3 ? CPL_REGIME_GRAVITY
                   : ff <= 0.7 ? CPL_REGIME_MIXED : CPL_REGIME_CENTRIFUGAL;
}

static void finish(cpl_discharge *o, pass *p)
{
    const int pi = (int)(p - o->ps);
    for (size_t i = 0; i < p->nmem; i++) {
        const int64_t id = p->mem[i];
        if (o->owner[id] != pi) continue;
        /* retained members become free (a later pass may take them); thrown ones undecided */
        if (o->st[id] == ST_IN) o->st[id] = ST_NONE, o->owner[id] = -1;
        else if (o->st[id] == ST_LEFT) o->st[id] = ST_UNDECIDED;
    }
    p->r.finished = 1;
    regimes(o, p);
}

/* mass thresholds crossed between two cumulative masses */
static void mass_points(pass *p, double before, double t, double th)
{
    cpl_discharge_result *r = &p->r;
    const double m0 = r->mass_kg, after = p->left_kg;
    if (!(m0 > 0)) return;
    if (before < 0.01 * m0 && after >= 0.01 * m0) r->p01_deg = th * DEG;
    if (before < 0.1 * m0 && after >= 0.1 * m0) r->p10_deg = th * DEG, r->t10_s = t;
    if (before < 0.5 * m0 && after >= 0.5 * m0) r->p50_deg = th * DEG;
    if (before < 0.9 * m0 && after >= 0.9 * m0) {
        r->p90_deg = th * DEG, r->t90_s = t;
        r->discharge_time_s = r->t90_s - r->t10_s;
    }
}

int cpl_discharge_observe(cpl_discharge *o, cpl_sim *sim)
{
    if (!o || !sim) return CPL_E_INPUT;
    int rc;
    if (!o->nfl && (rc = setup_follow(o, sim))) return rc;
    dem_ctx *d = cpl_sim_get_dem(sim);
    const double t = cpl_sim_get_time(sim);
    const cpl_discharge_geom *g = &o->g;
    /* buckets: pose, angle, pass start/stop */
    for (int i = 0; i < o->nfl; i++) {
        follow *f = &o->fl[i];
        dem_part_get_pose(d, f->part, f->p, f->R);
        f->th = angle_of(g, f->p);
        f->capture = -1;
        const double dth = f->th - f->th_prev;
        if (!isnan(f->th_prev) && f->th_prev < o->ref && f->th >= o->ref && dth < M_PI / 2) {
            if (f->active >= 0 && !o->ps[f->active].r.finished) finish(o, &o->ps[f->active]);
            if (new_pass(o, f, t)) return CPL_E_NOMEM;
        }
        if (f->active >= 0) {
            pass *p = &o->ps[f->active];
            if (!p->r.finished && f->th_prev >= 0 && f->th <= M_PI && dth > 0 && dth < M_PI / 2)
                p->sum_dth += dth, p->sum_dt += t - f->t_prev;
            if (!p->stop_crossed && f->th >= o->stop) p->stop_crossed = 1, p->t_stop = t;
            p->fk = p->fx = p->fz = p->fvx = p->fvz = p->fxx = p->fzz = 0;
            p->bk = p->bx = p->bz = 0;
        }
    }
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    int64_t maxid = 0;
    for (size_t i = 0; i < v.n; i++)
        if (v.id[i] > maxid) maxid = v.id[i];
    if (grow_ids(o, maxid)) return CPL_E_NOMEM;
    o->epoch++;
    /* field bucket: the first followed bucket taking content when none was named */
    const follow *ff = o->fb >= 0 ? &o->fl[o->fb] : NULL;
    int fj = -1;
    if (o->field_on && ff) {
        const double a = ff->th * DEG - o->fs.angle0_deg;
        const int j = (int)floor(a / o->fs.angle_step_deg + 0.5);
        if (j >= 0 && j < o->fs.n_angles && fabs(a - j * o->fs.angle_step_deg) <
                                                    0.5 * o->fs.angle_step_deg)
            fj = j, o->frames[j]++;
    }
    int img = -1;
    if (ff)
        for (int j = 0; j < o->nimg && img < 0; j++)
            if (!o->img[j].taken && ff->th * DEG >= o->img[j].angle_deg &&
                ff->th_prev * DEG < o->img[j].angle_deg)
                img = j;
    double *ib = NULL;
    if (img >= 0) {
        if (!(ib = malloc((4 * v.n + 1) * sizeof *ib))) return CPL_E_NOMEM;
        o->imgbuf[img] = ib;
    }
    for (size_t i = 0; i < v.n; i++) {
        const int64_t id = v.id[i];
        unsigned char *st = &o->st[id];
        o->seen[id] = o->epoch;
        o->lx[id] = (float)v.x[i], o->lz[id] = (float)v.z[i], o->mk[id] = (float)v.m[i];
        double l[3];
        if (*st == ST_NONE || *st >= ST_CHUTE) { /* free: can be taken by a capturing bucket */
            for (int b = 0; b < o->nfl; b++) {
                const follow *f = &o->fl[b];
                if (f->capture < 0) continue;
                to_local(f, v.x[i], v.y[i], v.z[i], l);
                if (!in_cavity(g, l)) continue;
                pass *p = &o->ps[f->capture];
                if (grow((void **)&p->mem, &p->capmem, p->nmem + 1, sizeof *p->mem))
                    return CPL_E_NOMEM;
                p->mem[p->nmem++] = id;
                p->r.mass_kg += v.m[i];
                p->bx += v.m[i] * v.x[i], p->bz += v.m[i] * v.z[i];
                *st = ST_IN, o->owner[id] = f->capture, o->released[id] = 0;
                break;
            }
        }
        const int pi = o->owner[id];
        if (pi >= 0 && !o->ps[pi].r.finished && (*st == ST_IN || *st == ST_LEFT)) {
            pass *p = &o->ps[pi];
            int fi = 0;
            while (fi < o->nfl && o->fl[fi].active != pi) fi++;
            const follow *f = &o->fl[fi < o->nfl ? fi : 0];
            if (*st == ST_IN && f->capture != pi) {
                to_local(f, v.x[i], v.y[i], v.z[i], l);
                if (in_cavity(g, l)) {
                    p->bk += v.m[i], p->bx += v.m[i] * v.x[i], p->bz += v.m[i] * v.z[i];
                } else {
                    const double before = p->left_kg;
                    p->left_kg += v.m[i];
                    /* over the front half of the opening at the rim (towards the front lip) */
                    const double mid = g->rear_x_m + 0.5 * (g->bottom_depth_m +
                                                            g->height_m * g->tan_front);
                    if (l[0] > mid) p->front_kg += v.m[i];
                    if (isnan(p->r.start_deg)) p->r.start_deg = f->th * DEG, p->r.start_s = t;
                    p->r.end_deg = f->th * DEG, p->r.end_s = t;
                    mass_points(p, before, t, f->th);
                    *st = ST_LEFT;
                }
            } else if (*st == ST_IN) {
                p->bk += v.m[i];
            }
            if (*st == ST_LEFT) {
                const int chute = v.x[i] > g->chute_x_m, down = v.z[i] < g->shaft_z_m;
                if (chute) *st = ST_CHUTE, p->r.chute_kg += v.m[i];
                else if (down && v.x[i] < 0) *st = ST_UP, p->r.up_shaft_kg += v.m[i];
                else if (down) *st = ST_RETURN, p->r.return_shaft_kg += v.m[i];
                else {
                    const double m = v.m[i];
                    p->fk += m, p->fx += m * v.x[i], p->fz += m * v.z[i];
                    p->fvx += m * v.vx[i], p->fvz += m * v.vz[i];
                    p->fxx += m * v.x[i] * v.x[i], p->fzz += m * v.z[i] * v.z[i];
                    if (!o->released[id] && v.fx[i] == 0 && v.fy[i] == 0 && v.fz[i] == 0) {
                        o->released[id] = 1; /* first free flight: no contact at all */
                        if (p->nrel < MAX_RELEASES) {
                            if (grow((void **)&p->rel, &p->caprel, p->nrel + 1, sizeof *p->rel))
                                return CPL_E_NOMEM;
                            p->rel[p->nrel++] = (cpl_discharge_release){
                                id, t, f->th * DEG, {v.x[i], v.z[i]}, {v.vx[i], v.vz[i]}};
                        }
                    }
                    if (id == o->track_id && o->released[id]) {
                        if (grow((void **)&o->trk, &o->captrk, 3 * (o->ntrk + 1), sizeof *o->trk))
                            return CPL_E_NOMEM;
                        o->trk[3 * o->ntrk] = t, o->trk[3 * o->ntrk + 1] = v.x[i];
                        o->trk[3 * o->ntrk + 2] = v.z[i];
                        o->ntrk++;
                    }
                }
            }
        }
        if (fj >= 0 || ib) {
            const double sp = sqrt(v.vx[i] * v.vx[i] + v.vz[i] * v.vz[i]);
            if (ib) {
                ib[i] = v.x[i], ib[v.n + i] = v.z[i], ib[2 * v.n + i] = sp;
                ib[3 * v.n + i] = v.r[i];
            }
            if (fj >= 0) {
                const cpl_discharge_field_spec *s = &o->fs;
                const int ix = (int)floor((v.x[i] - s->x0_m) / s->cell_m);
                const int iz = (int)floor((v.z[i] - s->z0_m) / s->cell_m);
                if (ix >= 0 && ix < o->nx && iz >= 0 && iz < o->nz) {
                    const size_t c = ((size_t)fj * o->nz + iz) * o->nx + ix;
                    o->fsum[c] += sp, o->fvx[c] += v.vx[i], o->fvz[c] += v.vz[i], o->fcnt[c]++;
                }
                for (int w = 0; w < s->n_windows; w++) {
                    const double *b = s->window_m[w];
                    if (v.x[i] >= b[0] && v.x[i] < b[1] && v.z[i] >= b[2] && v.z[i] < b[3])
                        o->wsum[fj * s->n_windows + w] += sp, o->wcnt[fj * s->n_windows + w]++;
                }
            }
        }
    }
    if (img >= 0) {
        cpl_discharge_image *im = &o->img[img];
        im->t_s = t, im->n = v.n, im->taken = 1;
        im->x_m = ib, im->z_m = ib + v.n, im->speed_m_s = ib + 2 * v.n, im->radius_m = ib + 3 * v.n;
        /* cavity outline: rear bottom, front bottom, front lip, rear top, closed */
        const double L[5][2] = {{g->rear_x_m, 0}, {g->rear_x_m + g->bottom_depth_m, 0},
                                {g->rear_x_m + g->bottom_depth_m + g->height_m * g->tan_front,
                                 g->height_m}, {g->rear_x_m, g->height_m}, {g->rear_x_m, 0}};
        for (int q = 0; q < 5; q++) {
            const double *R = ff->R;
            im->outline_m[2 * q] = ff->p[0] + R[0] * L[q][0] + R[2] * L[q][1];
            im->outline_m[2 * q + 1] = ff->p[2] + R[6] * L[q][0] + R[8] * L[q][1];
        }
    }
    /* per pass: capture results, vanished members, samples, end */
    for (int b = 0; b < o->nfl; b++) {
        follow *f = &o->fl[b];
        if (f->active >= 0) {
            pass *p = &o->ps[f->active];
            if (!p->r.finished) {
                if (f->capture == f->active) {
                    if (p->r.mass_kg > 0) {
                        const double cx = p->bx / p->r.mass_kg, cz = p->bz / p->r.mass_kg;
                        p->r.r_s_m = hypot(cx, cz - g->head_height_m);
                        if (o->field_on && o->fb < 0) o->fb = b;
                    }
                    p->bk = p->r.mass_kg;
                }
                long flying = 0;
                for (size_t q = 0; q < p->nmem; q++) {
                    const int64_t id = p->mem[q];
                    if (o->owner[id] != f->active) continue;
                    unsigned char *st = &o->st[id];
                    if (*st != ST_LEFT && *st != ST_IN) continue;
                    if (o->seen[id] == o->epoch) {
                        flying += *st == ST_LEFT;
                        continue;
                    }
                    /* left the domain since the last look: through the chute when last seen on
                     * the down side (the domain ends beyond the chute) */
                    const double m = o->mk[id];
                    if (*st == ST_IN) p->left_kg += m;
                    if (o->lx[id] > 0) *st = ST_CHUTE, p->r.chute_kg += m;
                    else *st = ST_UNDECIDED, p->r.undecided_kg += m;
                }
                p->n_flying = flying;
                cpl_discharge_sample s = {t, f->th * DEG, p->fk, NAN, NAN, NAN, NAN, NAN,
                                          p->bk, NAN, NAN};
                if (p->fk > 0) {
                    s.x_m = p->fx / p->fk, s.z_m = p->fz / p->fk;
                    s.vx_m_s = p->fvx / p->fk, s.vz_m_s = p->fvz / p->fk;
                    const double var = p->fxx / p->fk - s.x_m * s.x_m + p->fzz / p->fk -
                                       s.z_m * s.z_m;
                    s.spread_m = sqrt(fmax(var, 0));
                    if (s.spread_m > p->r.spread_max_m) p->r.spread_max_m = s.spread_m;
                }
                if (p->bk > 0 && f->capture != f->active)
                    s.bucket_x_m = p->bx / p->bk, s.bucket_z_m = p->bz / p->bk;
                if (grow((void **)&p->smp, &p->capsmp, p->nsmp + 1, sizeof *p->smp))
                    return CPL_E_NOMEM;
                p->smp[p->nsmp++] = s;
                if (p->stop_crossed && (flying == 0 || t - p->t_stop >= o->settle)) {
                    /* retained: still in the bucket; undecided: still thrown or on the hood */
                    p->r.retained_kg = p->bk;
                    p->r.undecided_kg += p->fk;
                    finish(o, p);
                }
            }
        }
        f->th_prev = f->th, f->t_prev = t;
    }
    return CPL_OK;
}

int cpl_discharge_done(const cpl_discharge *o)
{
    if (!o || !o->nps) return 0;
    for (int i = 0; i < o->nps; i++)
        if (!o->ps[i].r.finished && o->ps[i].r.mass_kg > 0) return 0;
    return 1;
}

int cpl_discharge_count(const cpl_discharge *o) { return o ? o->nps : 0; }

int cpl_discharge_get_result(const cpl_discharge *o, int i, cpl_discharge_result *out)
{
    if (!o || !out || i < 0 || i >= o->nps) return CPL_E_INPUT;
    pass p = o->ps[i];
    if (!p.r.finished) regimes(o, &p);
    *out = p.r;
    return CPL_OK;
}

int cpl_discharge_get_trajectory(const cpl_discharge *o, int i, const cpl_discharge_sample **s,
                                 size_t *n)
{
    if (!o || !s || !n || i < 0 || i >= o->nps) return CPL_E_INPUT;
    *s = o->ps[i].smp, *n = o->ps[i].nsmp;
    return CPL_OK;
}

int cpl_discharge_get_releases(const cpl_discharge *o, int i, const cpl_discharge_release **r,
                               size_t *n)
{
    if (!o || !r || !n || i < 0 || i >= o->nps) return CPL_E_INPUT;
    *r = o->ps[i].rel, *n = o->ps[i].nrel;
    return CPL_OK;
}

int cpl_discharge_get_field(cpl_discharge *o, cpl_discharge_field *out)
{
    if (!o || !out || !o->field_on) return CPL_E_INPUT;
    const size_t nc = (size_t)o->nx * o->nz * o->fs.n_angles;
    for (size_t c = 0; c < nc; c++) {
        const long n = o->fcnt[c];
        o->fspeed[c] = n ? o->fsum[c] / n : NAN;
        o->fmvx[c] = n ? o->fvx[c] / n : NAN;
        o->fmvz[c] = n ? o->fvz[c] / n : NAN;
    }
    const size_t nw = (size_t)o->fs.n_windows * o->fs.n_angles;
    for (size_t c = 0; c < nw; c++) o->wmean[c] = o->wcnt[c] ? o->wsum[c] / o->wcnt[c] : NAN;
    *out = (cpl_discharge_field){&o->fs, o->nx, o->nz, o->fspeed, o->fmvx, o->fmvz, o->fcnt,
                                 o->frames, o->wmean, o->wcnt};
    return CPL_OK;
}

int cpl_discharge_image_count(const cpl_discharge *o) { return o ? o->nimg : 0; }

int cpl_discharge_get_image(const cpl_discharge *o, int j, cpl_discharge_image *out)
{
    if (!o || !out || j < 0 || j >= o->nimg) return CPL_E_INPUT;
    *out = o->img[j];
    return CPL_OK;
}

/* atomic text file: write to path.tmp, rename */
static int write_csv_atomic(cpl_discharge *o, const char *path, int windows)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return dfail(o, CPL_E_IO, "%s: cannot write", tmp);
    cpl_discharge_field F;
    cpl_discharge_get_field(o, &F);
    const cpl_discharge_field_spec *s = &o->fs;
    if (!windows) {
        fprintf(f, "angle_deg,x_m,z_m,speed_m_s,vx_m_s,vz_m_s,samples\n");
        for (int j = 0; j < s->n_angles; j++)
            for (int iz = 0; iz < o->nz; iz++)
                for (int ix = 0; ix < o->nx; ix++) {
                    const size_t c = ((size_t)j * o->nz + iz) * o->nx + ix;
                    if (!F.samples[c]) continue;
                    fprintf(f, "%g,%.4f,%.4f,%.6g,%.6g,%.6g,%ld\n",
                            s->angle0_deg + j * s->angle_step_deg,
                            s->x0_m + (ix + 0.5) * s->cell_m, s->z0_m + (iz + 0.5) * s->cell_m,
                            F.speed_m_s[c], F.vx_m_s[c], F.vz_m_s[c], F.samples[c]);
                }
    } else {
        fprintf(f, "angle_deg,window,speed_m_s,samples,frames\n");
        for (int j = 0; j < s->n_angles; j++)
            for (int w = 0; w < s->n_windows; w++)
                fprintf(f, "%g,%s,%.6g,%ld,%ld\n", s->angle0_deg + j * s->angle_step_deg,
                        s->window_name[w], F.window_speed_m_s[j * s->n_windows + w],
                        F.window_samples[j * s->n_windows + w], F.frames[j]);
    }
    const int bad = ferror(f);
    if (fclose(f) || bad || atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        return dfail(o, CPL_E_IO, "%s: write failed", path);
    }
    return CPL_OK;
}

int cpl_discharge_write_field_csv(cpl_discharge *o, const char *path, const char *path_windows)
{
    if (!o || !path || !o->field_on) return CPL_E_INPUT;
    int rc = write_csv_atomic(o, path, 0);
    if (!rc && path_windows) rc = write_csv_atomic(o, path_windows, 1);
    return rc;
}
