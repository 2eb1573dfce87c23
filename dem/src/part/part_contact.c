/* Sphere-part contacts: candidate lists, contact geometry, forces and part loads.
 *
 * Contact geometry per shape:
 *   plane    signed distance n.c - d, inline (the ODE plane geom is kept in sync for queries,
 *            but a dot product per step is all a plane needs, so ODE is not called per step);
 *   box      closest point of the box in its frame, inline (exact, as ODE's sphere-box);
 *   cylinder ODE dCollide of the query sphere with the cylinder geom each step;
 *   trimesh  ODE (OPCODE tree, per-triangle callback) lists the triangles within r + skin at a
 *            rebuild; each step the closest point is computed here over those triangles.
 * A wall contact uses the pair's contact law (contact/law.h) with the wall's side rigid and
 * infinitely massive: m* = m_i, R* = R_i, lever l_i = centre-to-contact-point distance,
 * l_j = R_j = 0. It is evaluated while the sphere is within the law's reach of the part (its
 * reach beyond touching for R* = R_i, 0 for a law acting only in overlap: an adhesive neck holds
 * on to a wall as to a sphere). R* = R_i ignores the curvature of convex parts (cylinder sides,
 * mesh edges); for part radii much larger than particle radii that is the usual approximation.
 *
 * Merging (mesh): a sphere near an edge or vertex touches several triangles; summing one
 * contact per triangle would double the stiffness there. The in-contact triangles are grouped
 * into patches (connected through edges that are smooth or convex, part_mesh.c) and each patch
 * gives ONE contact at its closest point q, normal (c - q)/|c - q|, overlap r - |c - q|. On a
 * flat tessellation that is exactly the analytic plane's contact whether the sphere sits over a
 * face, an edge or a vertex; at a concave corner each face keeps its own contact.
 *
 * Threads (dem_parts_forces): each thread evaluates a static block of candidates -- geometry,
 * history slots, the law -- into that candidate's own output slots (dem_pout), with its own
 * scratch and its own ODE query sphere (ODE's sphere-cylinder test reads the shared cylinder
 * geom and writes nothing in it; the mesh queries of a rebuild stay serial, since OPCODE's
 * collider cache is per ODE thread data). A particle's own force and torque are added on the
 * thread at once: the blocks are cut between particles, so its candidates are added in the same
 * order as on one thread. Then one serial pass adds the outputs to the part loads and the
 * per-triangle sums in candidate order (particle index, then part), fixed between rebuilds.
 * So the result does not depend on the thread count at all, and the part loads
 * need no per-thread copies of the triangle arrays. The serial pass is a few additions per
 * contact; the contact evaluation (about 50 ns each) is what runs in parallel.
 * When the pair loop runs threaded (force.c), the candidates are evaluated in its parallel
 * region instead (dem_parts_begin_on_threads, dem_parts_eval_range): each thread takes the
 * candidates of the particles of its force block, so that one cut balances pairs and walls,
 * every particle's force is summed on one thread, and the step has one parallel region less.
 * The per-particle order (candidates in order) is the same. There the part loads are summed on
 * the threads too: each thread sums its block's contacts in candidate order into accumulators
 * of its own (per part F and T, per touched triangle one record: dem_pscr), and after the pair
 * loop's barrier one thread adds them in thread order (dem_parts_sum_on_thread; a few records
 * per thread and part for planes). Deterministic for a given thread count; the loads differ
 * from the serial pass's in the last bits (sums of partial sums), and this path needs as many
 * particles as the threaded pair loop (force.c), so small runs keep the serial pass. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>
#include <ode/ode.h>

#include "contact/hertz_mindlin.h"
#include "part/part_impl.h"

typedef struct {
    double n[3];   /* unit normal from the part to the sphere centre (world) */
    double dist;   /* centre to contact point [m] (negative: centre behind a plane or in a box) */
    double q[3];   /* contact point on the part surface (world) */
    uint32_t tri;  /* triangle the load is attributed to */
} pcontact;

static inline double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* local = R^T (c - pos) */
static inline void to_local(const dem_part_rec *r, const double c[3], double l[3])
{
    const double d[3] = {c[0] - r->pos[0], c[1] - r->pos[1], c[2] - r->pos[2]};
    for (int j = 0; j < 3; j++) l[j] = r->R[j] * d[0] + r->R[3 + j] * d[1] + r->R[6 + j] * d[2];
}

static inline void rot(const double R[9], const double a[3], double b[3])
{
    for (int i = 0; i < 3; i++) b[i] = R[3 * i] * a[0] + R[3 * i + 1] * a[1] + R[3 * i + 2] * a[2];
}

static inline void to_world(const dem_part_rec *r, const double l[3], double w[3])
{
    rot(r->R, l, w);
    for (int i = 0; i < 3; i++) w[i] += r->pos[i];
}

/* World normal and offset of a plane part (n.x = d on the plane). */
static void plane_world(const dem_part_rec *r, const double R[9], const double pos[3],
                        double n[3], double p[3], double *d)
{
    rot(R, r->plane_n, n);
    rot(R, r->plane_p, p);
    for (int i = 0; i < 3; i++) p[i] += pos[i];
    *d = dot3(n, p);
}

/* World AABB of a box part (centre pos, local axes the columns of R): half-extent along world
 * axis i is sum_j |R_ij| h_j. Padded by 1e-9 m so that round-off never makes the broad phase
 * reject a point the exact test (box_closest) would keep: the candidate set is the exact one. */
static void box_world_aabb(const dem_part_rec *r, double bb[6])
{
    for (int i = 0; i < 3; i++) {
        const double e = fabs(r->R[3 * i]) * r->half[0] + fabs(r->R[3 * i + 1]) * r->half[1] +
                         fabs(r->R[3 * i + 2]) * r->half[2] + 1e-9;
        bb[2 * i] = r->pos[i] - e, bb[2 * i + 1] = r->pos[i] + e;
    }
}

/* Signed distance from a local point to the box surface, and its closest surface point. */
static double box_closest(const double h[3], const double l[3], double q[3], double nrm[3])
{
    int inside = 1;
    for (int k = 0; k < 3; k++) {
        q[k] = l[k] < -h[k] ? -h[k] : (l[k] > h[k] ? h[k] : l[k]);
        if (q[k] != l[k]) inside = 0;
    }
    if (!inside) {
        double d[3] = {l[0] - q[0], l[1] - q[1], l[2] - q[2]};
        double dist = sqrt(dot3(d, d));
        for (int k = 0; k < 3; k++) nrm[k] = d[k] / dist;
        return dist;
    }
    /* centre inside: leave through the nearest face */
    int m = 0;
    double best = h[0] - fabs(l[0]);
    for (int k = 1; k < 3; k++)
        if (h[k] - fabs(l[k]) < best) best = h[k] - fabs(l[k]), m = k;
    memcpy(q, l, 3 * sizeof *q);
    q[m] = l[m] < 0 ? -h[m] : h[m];
    nrm[0] = nrm[1] = nrm[2] = 0;
    nrm[m] = l[m] < 0 ? -1.0 : 1.0;
    return -best;
}

static double cyl_dist(const dem_part_rec *r, const double l[3])
{
    const double dr = hypot(l[0], l[1]) - r->cyl_r, dz = fabs(l[2]) - 0.5 * r->cyl_len;
    if (dr <= 0 && dz <= 0) return fmax(dr, dz);
    return hypot(fmax(dr, 0), fmax(dz, 0));
}

/* The display/mesh triangle nearest to local point ql among a short list. */
static uint32_t nearest_of(const dem_part_rec *r, const double ql[3], const uint32_t *list, int n)
{
    uint32_t best = list[0];
    double bd = INFINITY;
    for (int k = 0; k < n; k++) {
        const dTriIndex *t = r->tri + 3 * list[k];
        double q[3];
        dem_closest_on_triangle(ql, r->vert + 3 * t[0], r->vert + 3 * t[1], r->vert + 3 * t[2], q);
        double d[3] = {ql[0] - q[0], ql[1] - q[1], ql[2] - q[2]}, d2 = dot3(d, d);
        if (d2 < bd) bd = d2, best = list[k];
    }
    return best;
}

/* Triangle of a primitive's display tessellation that gets the load at local point ql; for a
 * box, nl is the local normal of the contact (its largest component names the face). */
static uint32_t attribute(const dem_part_rec *r, const double ql[3], const double nl[3])
{
    static const uint32_t all[12] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
    if (r->shape == DEM_PART_PLANE) { /* square split along its (-u,-w)-(+u,+w) diagonal */
        const double d[3] = {ql[0] - r->plane_p[0], ql[1] - r->plane_p[1], ql[2] - r->plane_p[2]};
        return dot3(d, r->plane_u) >= dot3(d, r->plane_w) ? 0 : 1;
    }
    if (r->shape == DEM_PART_BOX) { /* faces +x, -x, +y, -y, +z, -z, two triangles each */
        int m = 0;
        for (int k = 1; k < 3; k++)
            if (fabs(nl[k]) > fabs(nl[m])) m = k;
        return nearest_of(r, ql, all + 4 * m + (nl[m] < 0 ? 2 : 0), 2);
    }
    const uint32_t N = DEM_CYL_SECTORS;
    double a = atan2(ql[1], ql[0]);
    if (a < 0) a += 2 * M_PI;
    uint32_t k = (uint32_t)(a / (2 * M_PI) * N);
    if (k >= N) k = N - 1;
    const uint32_t list[3] = {ql[2] > 0 ? k : N + k, 2 * N + 2 * k, 2 * N + 2 * k + 1};
    return nearest_of(r, ql, list, 3);
}

int dem_parts_tri_callback(dGeomID mesh, dGeomID sphere, int t)
{
    (void)mesh;
    struct dem_parts *P = dGeomGetData(sphere);
    if (dem_parts_grow((void **)&P->col, &P->cap_col, P->ncol + 1, sizeof *P->col)) {
        P->col_fail = 1;
        return 0;
    }
    P->col[P->ncol++] = (uint32_t)t;
    return 0;
}

/* How far beyond touching a contact of sphere material a (radius rad) with part material b
 * still carries force: the law's reach for R* = rad (contact/law.h), 0 for most laws. */
static inline double wall_reach(const struct dem_parts *P, int a, int b, double rad)
{
    const dem_contact_coef *cf = (const dem_contact_coef *)P->coef + a * DEM_MAX_MATERIALS + b;
    return cf->law->reach ? cf->law->reach(cf, rad) : 0.0;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return x < y ? -1 : x > y;
}

/* Triangles of mesh part r that ODE finds within `radius` of c: P->col[0..ncol), sorted,
 * unique. Returns DEM_E_NOMEM if the collector could not grow. */
static int query_tris(struct dem_parts *P, const dem_part_rec *r, const double c[3], double radius)
{
    P->ncol = 0;
    P->col_fail = 0;
    dGeomSphereSetRadius(P->sphere, radius);
    dGeomSetPosition(P->sphere, c[0], c[1], c[2]);
    dContactGeom cg[1];
    dCollide(r->geom, P->sphere, 1, cg, sizeof cg[0]);
    if (P->col_fail) return DEM_E_NOMEM;
    if (P->ncol > 1) {
        qsort(P->col, P->ncol, sizeof *P->col, cmp_u32);
        size_t m = 1;
        for (size_t k = 1; k < P->ncol; k++)
            if (P->col[k] != P->col[m - 1]) P->col[m++] = P->col[k];
        P->ncol = m;
    }
    return DEM_OK;
}

static int aabb_hit(const double bb[6], const double c[3], double rad)
{
    return c[0] + rad >= bb[0] && c[0] - rad <= bb[1] && c[1] + rad >= bb[2] &&
           c[1] - rad <= bb[3] && c[2] + rad >= bb[4] && c[2] - rad <= bb[5];
}

int dem_parts_init(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    if (!P) return DEM_OK;
    for (int k = 0; k < P->n; k++) {
        int m = P->p[k].material;
        if (m < 0 || m >= ctx->nmat)
            return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: material %d does not exist", k, m);
    }
    /* ODE collision data is per thread: the thread that steps may differ from the creator */
    if (!dAllocateODEDataForThread(dAllocateMaskAll))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "ODE thread data");
    return DEM_OK;
}

static int add_cand(struct dem_parts *P, size_t i, int64_t id, int part, const uint32_t *tris,
                    size_t nt)
{
    size_t e = P->ncand;
    if (e == P->cap_cand) {
        size_t nc = P->cap_cand ? 2 * P->cap_cand : 1024;
        int32_t *ci = realloc(P->c_i, nc * sizeof *ci);
        if (!ci) return DEM_E_NOMEM;
        P->c_i = ci;
        int32_t *cp = realloc(P->c_part, nc * sizeof *cp);
        if (!cp) return DEM_E_NOMEM;
        P->c_part = cp;
        int64_t *cd = realloc(P->c_id, nc * sizeof *cd);
        if (!cd) return DEM_E_NOMEM;
        P->c_id = cd;
        size_t *t0 = realloc(P->c_t0, nc * sizeof *t0);
        if (!t0) return DEM_E_NOMEM;
        P->c_t0 = t0;
        uint32_t *cn = realloc(P->c_nt, nc * sizeof *cn);
        if (!cn) return DEM_E_NOMEM;
        P->c_nt = cn;
        double *cs = realloc(P->c_slot, nc * DEM_PSLOTS * DEM_PSLOT_D * sizeof *cs);
        if (!cs) return DEM_E_NOMEM;
        P->c_slot = cs;
        unsigned char *ca = realloc(P->c_act, nc * DEM_PSLOTS);
        if (!ca) return DEM_E_NOMEM;
        P->c_act = ca;
        double *sd = realloc(P->c_sdist, nc * DEM_PSLOTS * sizeof *sd);
        if (!sd) return DEM_E_NOMEM;
        P->c_sdist = sd;
        P->cap_cand = nc;
    }
    if (dem_parts_grow((void **)&P->ctri, &P->cap_ctri, P->nctri + nt, sizeof *P->ctri))
        return DEM_E_NOMEM;
    P->c_i[e] = (int32_t)i;
    P->c_part[e] = part;
    P->c_id[e] = id;
    P->c_t0[e] = P->nctri;
    P->c_nt[e] = (uint32_t)nt;
    if (nt) memcpy(P->ctri + P->nctri, tris, nt * sizeof *tris);
    P->nctri += nt;
    memset(P->c_slot + e * DEM_PSLOTS * DEM_PSLOT_D, 0, DEM_PSLOTS * DEM_PSLOT_D * sizeof(double));
    memset(P->c_act + e * DEM_PSLOTS, 0, DEM_PSLOTS);
    for (int q = 0; q < DEM_PSLOTS; q++) P->c_sdist[e * DEM_PSLOTS + q] = NAN;
    P->ncand = e + 1;
    return DEM_OK;
}

/* Save the active histories of the current list into the stash (which may already hold
 * histories from a restart). */
static int stash_history(struct dem_parts *P)
{
    for (size_t e = 0; e < P->ncand; e++) {
        const unsigned char *a = P->c_act + e * DEM_PSLOTS;
        int any = 0;
        for (int s = 0; s < DEM_PSLOTS; s++) any |= a[s];
        if (!any) continue;
        if (dem_parts_grow((void **)&P->stash, &P->cap_stash, P->nstash + 1, sizeof *P->stash))
            return DEM_E_NOMEM;
        dem_pstash *st = &P->stash[P->nstash++];
        st->id = P->c_id[e];
        st->part = P->c_part[e];
        memcpy(st->act, a, DEM_PSLOTS);
        memcpy(st->sdist, P->c_sdist + e * DEM_PSLOTS, sizeof st->sdist);
        const double *src = P->c_slot + e * DEM_PSLOTS * DEM_PSLOT_D;
        for (int s = 0; s < DEM_PSLOTS; s++) /* active slots only: memory traffic */
            if (a[s]) memcpy(st->slot + s * DEM_PSLOT_D, src + s * DEM_PSLOT_D,
                             DEM_PSLOT_D * sizeof *src);
    }
    return DEM_OK;
}

/* ---- the part histories of particles that move to another rank (transport.c) ---- */
#define STASH_W (2 + 2 * DEM_PSLOTS + DEM_PSLOTS * DEM_PSLOT_D)

size_t dem_parts_stash_width(void) { return STASH_W; }

int dem_parts_stash_begin(dem_ctx *ctx, size_t *n)
{
    struct dem_parts *P = ctx->parts;
    *n = 0;
    if (!P || P->n == 0) return DEM_OK;
    if (stash_history(P)) return DEM_FAIL(ctx, DEM_E_NOMEM, "part contact history");
    P->ncand = 0; /* stashed: the rebuild must not stash the old candidates again */
    *n = P->nstash;
    return DEM_OK;
}

int64_t dem_parts_stash_id(const dem_ctx *ctx, size_t k) { return ctx->parts->stash[k].id; }

void dem_parts_stash_pack(const dem_ctx *ctx, size_t k, double *o)
{
    const dem_pstash *st = &ctx->parts->stash[k];
    o[0] = (double)st->id, o[1] = st->part;
    for (int q = 0; q < DEM_PSLOTS; q++) o[2 + q] = st->act[q], o[2 + DEM_PSLOTS + q] = st->sdist[q];
    for (int q = 0; q < DEM_PSLOTS * DEM_PSLOT_D; q++)
        o[2 + 2 * DEM_PSLOTS + q] = st->act[q / DEM_PSLOT_D] ? st->slot[q] : 0.0;
}

int dem_parts_stash_keep(dem_ctx *ctx, const unsigned char *keep, const double *in, size_t nin)
{
    struct dem_parts *P = ctx->parts;
    if (!P) return DEM_OK;
    size_t w = 0;
    for (size_t k = 0; k < P->nstash; k++)
        if (keep[k]) P->stash[w++] = P->stash[k];
    P->nstash = w;
    if (dem_parts_grow((void **)&P->stash, &P->cap_stash, w + nin + 1, sizeof *P->stash))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "part contact history");
    for (size_t k = 0; k < nin; k++, in += STASH_W) {
        dem_pstash *st = &P->stash[P->nstash++];
        st->id = (int64_t)in[0], st->part = (int32_t)in[1];
        for (int q = 0; q < DEM_PSLOTS; q++)
            st->act[q] = (unsigned char)in[2 + q], st->sdist[q] = in[2 + DEM_PSLOTS + q];
        memcpy(st->slot, in + 2 + 2 * DEM_PSLOTS, DEM_PSLOTS * DEM_PSLOT_D * sizeof *in);
    }
    return DEM_OK;
}

/* Make *p hold at least need elements when cap (in candidates or triangles) is below need. */
static int grow_exact(void **p, size_t cap, size_t need, size_t elem)
{
    if (need <= cap && *p) return DEM_OK;
    void *q = realloc(*p, (need ? need : 1) * elem);
    if (!q) return DEM_E_NOMEM;
    *p = q;
    return DEM_OK;
}

/* Per-thread scratch for nthr threads, each for candidates of up to max_nt triangles. */
static int ensure_scratch(struct dem_parts *P, int nthr, size_t max_nt)
{
    if (P->nscr < nthr) {
        dem_pscr *q = realloc(P->scr, (size_t)nthr * sizeof *q);
        if (!q) return DEM_E_NOMEM;
        P->scr = q;
        for (int t = P->nscr; t < nthr; t++) {
            memset(&q[t], 0, sizeof q[t]);
            q[t].sphere = dCreateSphere(0, 1.0);
        }
        P->nscr = nthr;
    }
    for (int t = 0; t < P->nscr; t++) {
        dem_pscr *w = &P->scr[t];
        if (max_nt <= w->cap) continue;
        const size_t nc = max_nt > 2 * w->cap ? max_nt : 2 * w->cap;
        if (grow_exact((void **)&w->d2, 0, nc, sizeof *w->d2) ||
            grow_exact((void **)&w->q, 0, 3 * nc, sizeof *w->q) ||
            grow_exact((void **)&w->t, 0, nc, sizeof *w->t) ||
            grow_exact((void **)&w->up, 0, nc, sizeof *w->up) ||
            grow_exact((void **)&w->best, 0, nc, sizeof *w->best))
            return DEM_E_NOMEM;
        w->cap = nc;
    }
    return DEM_OK;
}

/* The per-thread part-load sums (dem_pscr.pl, pn, rec, tmap) for the parts of now and
 * DEM_PSLOTS contacts per candidate, on every scratch; the triangle map is cleared. Grows
 * only (a rebuild with the same parts and no more candidates allocates nothing). */
static int ensure_sums(struct dem_parts *P)
{
    if (grow_exact((void **)&P->tri_off, P->sum_np ? (size_t)P->sum_np + 1 : 0,
                   (size_t)P->n + 1, sizeof *P->tri_off))
        return DEM_E_NOMEM;
    const size_t old_ntri = P->sum_np ? P->tri_off[P->sum_np] : 0;
    P->tri_off[0] = 0;
    for (int k = 0; k < P->n; k++) P->tri_off[k + 1] = P->tri_off[k] + P->p[k].nt;
    const size_t ntri = P->tri_off[P->n];
    /* records: one per (part, triangle) touched by the block, at most one per contact */
    const size_t need_rec = DEM_PSLOTS * P->ncand < ntri ? DEM_PSLOTS * P->ncand : ntri;
    for (int t = 0; t < P->nscr; t++) {
        dem_pscr *w = &P->scr[t];
        const size_t have_np = w->pl ? (size_t)P->sum_np : 0, have_tri = w->tmap ? old_ntri : 0;
        if (!w->rec) w->cap_rec = 0;
        /* geometric growth (up to all triangles): rebuilds rarely reallocate */
        size_t cap_rec = w->cap_rec;
        if (need_rec > cap_rec) cap_rec = need_rec > 2 * cap_rec || 2 * cap_rec > ntri ? need_rec
                                                                                   : 2 * cap_rec;
        if (grow_exact((void **)&w->pl, 6 * have_np, 6 * (size_t)P->n, sizeof *w->pl) ||
            grow_exact((void **)&w->pn, have_np, (size_t)P->n, sizeof *w->pn) ||
            grow_exact((void **)&w->tmap, have_tri, ntri, sizeof *w->tmap) ||
            grow_exact((void **)&w->rec, w->cap_rec, cap_rec, sizeof *w->rec))
            return DEM_E_NOMEM;
        w->cap_rec = cap_rec;
        for (size_t k = 0; k < ntri; k++) w->tmap[k] = -1;
        w->nrec = 0;
    }
    P->sum_np = P->n;
    return DEM_OK;
}

void dem_parts_scratch_free(struct dem_parts *P)
{
    for (int t = 0; t < P->nscr; t++) {
        dem_pscr *w = &P->scr[t];
        free(w->d2);
        free(w->q);
        free(w->t);
        free(w->up);
        free(w->best);
        free(w->pl);
        free(w->pn);
        free(w->rec);
        free(w->tmap);
        if (w->sphere) dGeomDestroy(w->sphere);
    }
    free(P->scr);
    P->scr = NULL;
    P->nscr = 0;
    free(P->tri_off);
    P->tri_off = NULL;
    P->sum_np = 0;
}

int dem_parts_rebuild(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    if (!P || P->n == 0) return DEM_OK;
    const dem_store *s = &ctx->p;
    const double skin = ctx->skin;
    if (stash_history(P)) return DEM_FAIL(ctx, DEM_E_NOMEM, "part contact history");
    P->ncand = 0;
    P->nctri = 0;

    for (int k = 0; k < P->n; k++) {
        dem_part_rec *r = &P->p[k];
        if (r->shape == DEM_PART_PLANE) plane_world(r, r->R, r->pos, r->wn, r->wp, &r->wd);
        else if (r->shape == DEM_PART_TRIMESH) dGeomGetAABB(r->geom, r->bb);
        else if (r->shape == DEM_PART_BOX) box_world_aabb(r, r->bb);
        r->plane_reach = 0;
    }
    /* the pair constants first: a law's reach widens the candidate test */
    if (!P->coef &&
        !(P->coef = calloc(DEM_MAX_MATERIALS * DEM_MAX_MATERIALS, sizeof(dem_contact_coef))))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "part contact constants");
    for (int a = 0; a < ctx->nmat; a++)
        for (int b = 0; b < ctx->nmat; b++)
            dem_contact_coef_of(dem_pair_of(ctx, a, b),
                                (dem_contact_coef *)P->coef + a * DEM_MAX_MATERIALS + b);
    size_t max_nt = 0;
    for (size_t i = 0; i < s->n; i++) {
        const double c[3] = {s->x[i], s->y[i], s->z[i]}, r0 = s->r[i];
        for (int k = 0; k < P->n; k++) {
            dem_part_rec *r = &P->p[k];
            const double rad = r0 + wall_reach(P, s->mat[i], r->material, r0);
            double l[3], q[3], nn[3], gap;
            int rc = DEM_OK;
            switch (r->shape) {
            case DEM_PART_PLANE: {
                gap = dot3(r->wn, c) - r->wd - rad;
                /* reach: distance from the plane's world point, for dem_parts_max_disp */
                const double dx[3] = {c[0] - r->wp[0], c[1] - r->wp[1], c[2] - r->wp[2]};
                double reach = sqrt(dot3(dx, dx));
                if (reach > r->plane_reach) r->plane_reach = reach;
                if (gap < skin) rc = add_cand(P, i, s->id[i], k, NULL, 0);
                break;
            }
            case DEM_PART_BOX:
                /* broad phase first: most particles are far from most buckets' backings */
                if (!aabb_hit(r->bb, c, rad + skin)) break;
                to_local(r, c, l);
                gap = box_closest(r->half, l, q, nn) - rad;
                if (gap < skin) rc = add_cand(P, i, s->id[i], k, NULL, 0);
                break;
            case DEM_PART_CYLINDER:
                to_local(r, c, l);
                if (cyl_dist(r, l) - rad < skin) rc = add_cand(P, i, s->id[i], k, NULL, 0);
                break;
            default: /* trimesh */
                if (!aabb_hit(r->bb, c, rad + skin)) break;
                if ((rc = query_tris(P, r, c, rad + skin))) break;
                if (P->ncol) {
                    rc = add_cand(P, i, s->id[i], k, P->col, P->ncol);
                    if (P->ncol > max_nt) max_nt = P->ncol;
                }
                break;
            }
            if (rc) return DEM_FAIL(ctx, DEM_E_NOMEM, "part candidate list");
        }
    }
    /* Attach saved histories: the new list is ordered by particle index, so the candidates of
     * particle i are [c_start[i], c_start[i+1]); a saved history finds its particle by id.
     * (No sort: a rebuild with every sphere of a floor in contact moves only what it must.) */
    if (dem_parts_grow((void **)&P->c_start, &P->cap_start, s->n + 1, sizeof *P->c_start))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "part candidate list");
    for (size_t i = 0, e = 0; i <= s->n; i++) {
        while (e < P->ncand && (size_t)P->c_i[e] < i) e++;
        P->c_start[i] = e;
    }
    for (size_t h = 0; h < P->nstash; h++) {
        const dem_pstash *f = &P->stash[h];
        if (f->id < 0 || (size_t)f->id >= ctx->id_cap || ctx->idx_of_id[f->id] < 0 ||
            (size_t)ctx->idx_of_id[f->id] >= s->n) /* gone, or a ghost here */
            continue;
        const size_t i = (size_t)ctx->idx_of_id[f->id];
        for (size_t e = P->c_start[i]; e < P->c_start[i + 1]; e++) {
            if (P->c_part[e] != f->part) continue;
            memcpy(P->c_act + e * DEM_PSLOTS, f->act, DEM_PSLOTS);
            memcpy(P->c_sdist + e * DEM_PSLOTS, f->sdist, sizeof f->sdist);
            double *dst = P->c_slot + e * DEM_PSLOTS * DEM_PSLOT_D;
            for (int q = 0; q < DEM_PSLOTS; q++)
                if (f->act[q]) memcpy(dst + q * DEM_PSLOT_D, f->slot + q * DEM_PSLOT_D,
                                      DEM_PSLOT_D * sizeof *dst);
            break;
        }
    }
    P->nstash = 0;
    /* scratch and outputs for the step, per thread: no allocation until the next rebuild */
    if (ensure_scratch(P, ctx->n_threads, max_nt) || ensure_sums(P))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "part contact scratch");
    if (P->ncand > P->cap_out || !P->out) { /* geometric growth: rebuilds rarely reallocate */
        const size_t nc = P->ncand > 2 * P->cap_out ? P->ncand : 2 * P->cap_out;
        if (grow_exact((void **)&P->out, 0, DEM_PSLOTS * nc, sizeof *P->out) ||
            grow_exact((void **)&P->nout, 0, nc, sizeof *P->nout))
            return DEM_FAIL(ctx, DEM_E_NOMEM, "part contact scratch");
        P->cap_out = nc;
    }
    size_t need = DEM_PSLOTS * P->ncand, c1 = P->cap_touch, c2 = P->cap_touch;
    if (dem_parts_grow((void **)&P->touch_part, &c1, need, sizeof *P->touch_part) ||
        dem_parts_grow((void **)&P->touch_tri, &c2, need, sizeof *P->touch_tri))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "part contact scratch");
    P->cap_touch = c1 < c2 ? c1 : c2;
    for (int k = 0; k < P->n; k++) {
        dem_part_rec *r = &P->p[k];
        memcpy(r->pos0, r->pos, sizeof r->pos);
        memcpy(r->R0, r->R, sizeof r->R);
        r->plane_reach += skin;
    }
    ctx->nl.own_nt = 0; /* the thread blocks weigh the candidates (force.c): cut them anew */
    return DEM_OK;
}

double dem_parts_max_disp(const dem_ctx *ctx)
{
    const struct dem_parts *P = ctx->parts;
    if (!P) return 0.0;
    double dmax = 0.0;
    for (int k = 0; k < P->n; k++) {
        const dem_part_rec *r = &P->p[k];
        double f2 = 0;
        for (int m = 0; m < 9; m++) f2 += (r->R[m] - r->R0[m]) * (r->R[m] - r->R0[m]);
        /* ||R - R0||_F^2 = 8 sin^2(theta/2): a point at distance e moves 2 e sin(theta/2) */
        const double chord = sqrt(0.5 * f2);
        const double dp[3] = {r->pos[0] - r->pos0[0], r->pos[1] - r->pos0[1],
                              r->pos[2] - r->pos0[2]};
        double d;
        if (r->shape == DEM_PART_PLANE) {
            /* change of a fixed point's signed distance: |n1.(p0 - p1)| + |n1 - n0| |x - p0| */
            double n0[3], n1[3], p0[3], p1[3], d0, d1;
            plane_world(r, r->R0, r->pos0, n0, p0, &d0);
            plane_world(r, r->R, r->pos, n1, p1, &d1);
            const double dn[3] = {n1[0] - n0[0], n1[1] - n0[1], n1[2] - n0[2]};
            const double dpp[3] = {p0[0] - p1[0], p0[1] - p1[1], p0[2] - p1[2]};
            d = fabs(dot3(n1, dpp)) + sqrt(dot3(dn, dn)) * r->plane_reach;
        } else {
            d = sqrt(dot3(dp, dp)) + chord * r->extent;
        }
        if (d > dmax) dmax = d;
    }
    return dmax;
}

static inline int find_root(int32_t *up, int32_t j)
{
    while (up[j] != j) {
        up[j] = up[up[j]];
        j = up[j];
    }
    return j;
}

/* Index of triangle u among the in-contact triangles t[0..k) (ascending, because the candidate
 * triangles are: query_tris sorts them), or -1. */
static int32_t find_tri(const uint32_t *t, int32_t k, uint32_t u)
{
    int32_t lo = 0, hi = k;
    while (lo < hi) {
        const int32_t m = lo + (hi - lo) / 2;
        if (t[m] < u) lo = m + 1;
        else hi = m;
    }
    return lo < k && t[lo] == u ? lo : -1;
}

/* Contacts of the sphere (c, rad) with mesh part r over the candidate triangles tris[0..nt)
 * (ascending), with the thread's scratch w. Returns the number written to out (<= DEM_PSLOTS,
 * the deepest patches first cut). Reads r only. */
static int mesh_contacts(dem_pscr *w, const dem_part_rec *r, const double c[3], double rad,
                         const uint32_t *tris, uint32_t nt, pcontact *out)
{
    double cl[3];
    to_local(r, c, cl);
    const double r2 = rad * rad;
    int32_t k = 0;
    for (uint32_t m = 0; m < nt; m++) {
        const uint32_t t = tris[m];
        const dTriIndex *v = r->tri + 3 * t;
        double *q = w->q + 3 * k;
        dem_closest_on_triangle(cl, r->vert + 3 * v[0], r->vert + 3 * v[1], r->vert + 3 * v[2], q);
        const double d[3] = {cl[0] - q[0], cl[1] - q[1], cl[2] - q[2]};
        const double d2 = dot3(d, d);
        if (d2 >= r2) continue;
        w->d2[k] = d2;
        w->t[k] = t;
        w->up[k] = k;
        k++;
    }
    if (k == 0) return 0;
    /* patches: union across joinable edges between in-contact triangles */
    for (int32_t j = 0; j < k; j++) {
        const uint32_t t = w->t[j];
        for (int e = 0; e < 3; e++) {
            const int32_t u = r->nbr[3 * t + e];
            if (u < 0 || !r->join[3 * t + e]) continue;
            const int32_t ju = find_tri(w->t, k, (uint32_t)u);
            if (ju < 0) continue;
            int32_t a = find_root(w->up, j), b = find_root(w->up, ju);
            if (a != b) w->up[a > b ? a : b] = a < b ? a : b; /* lower index is the root */
        }
    }
    for (int32_t j = 0; j < k; j++) w->best[j] = -1;
    for (int32_t j = 0; j < k; j++) {
        int32_t a = find_root(w->up, j);
        if (w->best[a] < 0 || w->d2[j] < w->d2[w->best[a]]) w->best[a] = j;
    }
    int nout = 0;
    for (int32_t j = 0; j < k; j++) {
        if (w->up[j] != j) continue;
        const int32_t b = w->best[j];
        pcontact pc;
        const double *q = w->q + 3 * b;
        const double dl[3] = {cl[0] - q[0], cl[1] - q[1], cl[2] - q[2]};
        pc.dist = sqrt(w->d2[b]);
        double nl[3];
        if (pc.dist > 1e-12 * rad) {
            for (int m = 0; m < 3; m++) nl[m] = dl[m] / pc.dist;
        } else { /* centre on the surface: the face normal */
            memcpy(nl, r->tri_n + 3 * w->t[b], sizeof nl);
        }
        rot(r->R, nl, pc.n);
        to_world(r, q, pc.q);
        pc.tri = w->t[b];
        if (nout < DEM_PSLOTS) {
            out[nout++] = pc;
        } else { /* keep the deepest: replace the shallowest if this one is deeper */
            int wi = 0;
            for (int m = 1; m < nout; m++)
                if (out[m].dist > out[wi].dist) wi = m;
            if (pc.dist < out[wi].dist) out[wi] = pc;
        }
    }
    return nout;
}

/* Match this step's contacts to the candidate's history slots by normal direction (a contact
 * keeps its slot while its normal turns by less than 60 degrees per step). */
static void match_slots(const pcontact *pc, int nc, double *slot, unsigned char *act, int *use)
{
    int claimed[DEM_PSLOTS] = {0};
    for (int k = 0; k < nc; k++) {
        use[k] = -1;
        double best = 0.5;
        for (int s = 0; s < DEM_PSLOTS; s++) {
            if (!act[s] || claimed[s]) continue;
            double dp = dot3(pc[k].n, slot + s * DEM_PSLOT_D + DEM_HIST);
            if (dp > best) best = dp, use[k] = s;
        }
        if (use[k] >= 0) claimed[use[k]] = 1;
    }
    for (int k = 0; k < nc; k++) {
        if (use[k] >= 0) continue;
        int s = -1;
        for (int m = 0; m < DEM_PSLOTS && s < 0; m++)
            if (!claimed[m] && !act[m]) s = m;
        for (int m = 0; m < DEM_PSLOTS && s < 0; m++)
            if (!claimed[m]) s = m;
        memset(slot + s * DEM_PSLOT_D, 0, DEM_PSLOT_D * sizeof *slot);
        act[s] = 1;
        claimed[s] = 1;
        use[k] = s;
    }
    for (int s = 0; s < DEM_PSLOTS; s++)
        if (act[s] && !claimed[s]) {
            memset(slot + s * DEM_PSLOT_D, 0, DEM_PSLOT_D * sizeof *slot);
            act[s] = 0;
        }
    for (int k = 0; k < nc; k++) memcpy(slot + use[k] * DEM_PSLOT_D + DEM_HIST, pc[k].n, 3 * sizeof *slot);
}

/* Sheet side (dem_part_set_sheet_side). A mesh is a zero-thickness, two-sided surface: the
 * closest point q and |c - q| are continuous as a sphere centre c passes through it, but the
 * direction (c - q)/|c - q| turns by 180 degrees there. A contact that followed it would push
 * a sphere that a bucket squeezes into a trough or bed beyond overlap = radius out on the far
 * side, with the elastic energy of an overlap of about one radius and a normal force that
 * reverses in one step: energy appears (the DEM's dissipation counter runs negative) and the
 * sphere passes through the part (docs/coupled-run.md, shaped-boot scooping). A rigid sheet
 * pushes the sphere back to where it came from, as a plane's half-space does (Cundall and
 * Strack 1979 contact on the side of first touch; the same rule as the signed distance of a
 * plane part here): the contact keeps its side.
 *
 * Rule, per contact k of this step: its normal matches no active slot (dot < 0.5, a jump of
 * more than 60 degrees in one step, which only a passage within ~|v| dt of the surface gives)
 * but is opposite (dot < -0.5) to an active slot that no other contact matches, whose last
 * signed distance was below R/2 (a deep contact, or one already behind): the centre is behind
 * the side that contact began on. Then n = -(c - q)/|c - q|, signed distance -|c - q|,
 * overlap R + |c - q|, lever 0 (a centre behind the surface), continuous with the contact of
 * the last step. behind[k] is set in either mode; the normal is turned only when the part
 * keeps sides (sheet_flip 0). */
static void sheet_sides(pcontact *pc, int nc, const double *slot, const unsigned char *act,
                        const double *sd, double rad, int flip, unsigned char *behind)
{
    int matched[DEM_PSLOTS] = {0};
    int raw_ok[DEM_PSLOTS] = {0};
    for (int k = 0; k < nc; k++)
        for (int s = 0; s < DEM_PSLOTS; s++)
            if (act[s] && dot3(pc[k].n, slot + s * DEM_PSLOT_D + DEM_HIST) > 0.5)
                matched[s] = 1, raw_ok[k] = 1;
    for (int k = 0; k < nc; k++) {
        behind[k] = 0;
        if (raw_ok[k]) continue;
        for (int s = 0; s < DEM_PSLOTS; s++) {
            if (!act[s] || matched[s] || !(sd[s] < 0.5 * rad)) continue;
            if (dot3(pc[k].n, slot + s * DEM_PSLOT_D + DEM_HIST) >= -0.5) continue;
            behind[k] = 1;
            matched[s] = 1;
            if (!flip) {
                for (int m = 0; m < 3; m++) pc[k].n[m] = -pc[k].n[m];
                pc[k].dist = -pc[k].dist;
            }
            break;
        }
    }
}

/* Evaluate candidate e (geometry, history slots, law) into its outputs P->out[e * DEM_PSLOTS
 * + k], k < P->nout[e], and add the forces to its particle. Writes only candidate e's slots and
 * outputs, its particle's force and torque and the scratch w, so candidates can be evaluated on
 * any thread that owns all candidates of the particle. Returns -1 for a stale candidate. */
static int eval_cand(struct dem_parts *P, dem_store *s, double dt, size_t e, dem_pscr *w)
{
    P->nout[e] = 0;
    const size_t i = (size_t)P->c_i[e];
    if (i >= s->n || s->id[i] != P->c_id[e]) return -1;
    const dem_part_rec *r = &P->p[P->c_part[e]];
    const double c[3] = {s->x[i], s->y[i], s->z[i]}, rad = s->r[i];
    const dem_contact_coef *cf =
        (const dem_contact_coef *)P->coef + s->mat[i] * DEM_MAX_MATERIALS + r->material;
    /* the contact test's radius: the sphere's, widened by the law's reach (an adhesive neck) */
    const double rc = rad + (cf->law->reach ? cf->law->reach(cf, rad) : 0.0);
    pcontact pc[DEM_PSLOTS];
    int nc = 0;
    switch (r->shape) {
    case DEM_PART_PLANE: {
        const double *n = r->wn;
        const double sd = dot3(n, c) - r->wd;
        if (sd < rc) {
            memcpy(pc[0].n, n, sizeof pc[0].n);
            pc[0].dist = sd;
            for (int m = 0; m < 3; m++) pc[0].q[m] = c[m] - sd * n[m];
            double ql[3];
            to_local(r, pc[0].q, ql);
            pc[0].tri = attribute(r, ql, NULL);
            nc = 1;
        }
        break;
    }
    case DEM_PART_BOX: {
        double l[3], ql[3], nl[3];
        to_local(r, c, l);
        const double d = box_closest(r->half, l, ql, nl);
        if (d < rc) {
            pc[0].dist = d;
            rot(r->R, nl, pc[0].n);
            to_world(r, ql, pc[0].q);
            pc[0].tri = attribute(r, ql, nl);
            nc = 1;
        }
        break;
    }
    case DEM_PART_CYLINDER: {
        dGeomSphereSetRadius(w->sphere, rc);
        dGeomSetPosition(w->sphere, c[0], c[1], c[2]);
        dContactGeom cg;
        /* dCollide(sphere, cylinder): normal points from the cylinder into the sphere, depth is
         * the overlap of the query sphere (radius rc) */
        if (dCollide(w->sphere, r->geom, 1, &cg, sizeof cg) > 0 && cg.depth > 0) {
            double nn = sqrt(cg.normal[0] * cg.normal[0] + cg.normal[1] * cg.normal[1] +
                             cg.normal[2] * cg.normal[2]);
            for (int m = 0; m < 3; m++) pc[0].n[m] = cg.normal[m] / nn;
            pc[0].dist = rc - cg.depth;
            for (int m = 0; m < 3; m++) pc[0].q[m] = c[m] - pc[0].dist * pc[0].n[m];
            double ql[3];
            to_local(r, pc[0].q, ql);
            pc[0].tri = attribute(r, ql, NULL);
            nc = 1;
        }
        break;
    }
    default:
        nc = mesh_contacts(w, r, c, rc, P->ctri + P->c_t0[e], P->c_nt[e], pc);
        break;
    }
    double *slot = P->c_slot + e * DEM_PSLOTS * DEM_PSLOT_D;
    unsigned char *act = P->c_act + e * DEM_PSLOTS;
    int use[DEM_PSLOTS];
    unsigned char behind[DEM_PSLOTS] = {0};
    if (r->shape != DEM_PART_TRIMESH) {
        /* one contact at most: slot 0, history cleared when the contact ends */
        use[0] = 0;
        if (nc != act[0]) {
            memset(slot, 0, DEM_PSLOT_D * sizeof *slot);
            act[0] = (unsigned char)nc;
        }
    } else {
        double *sd = P->c_sdist + e * DEM_PSLOTS;
        sheet_sides(pc, nc, slot, act, sd, rad, r->sheet_flip, behind);
        match_slots(pc, nc, slot, act, use);
        for (int s = 0; s < DEM_PSLOTS; s++)
            if (!act[s]) sd[s] = NAN;
        for (int k = 0; k < nc; k++) sd[use[k]] = pc[k].dist;
    }
    if (!nc) return 0;
    const double wi[3] = {s->wx[i], s->wy[i], s->wz[i]}, vi[3] = {s->vx[i], s->vy[i], s->vz[i]};
    const int wear = r->wear_W != NULL;
    for (int k = 0; k < nc; k++) {
        dem_pout *out = P->out + e * DEM_PSLOTS + k;
        dem_cgeom g;
        for (int m = 0; m < 3; m++) g.n[m] = -pc[k].n[m]; /* from the particle to the part */
        g.delta = rad - pc[k].dist;
        g.R_star = rad;
        g.m_star = s->m[i];
        g.li = pc[k].dist > 0 ? pc[k].dist : 0.0;
        g.lj = 0.0;
        g.Ri = rad;
        g.Rj = 0.0;
        g.I_roll = cf->hm.roll && cf->hm.roll->inertia ? 1.0 / s->inv_I[i] + s->m[i] * rad * rad
                                                        : 0.0;
        /* velocity of the part's material point at q: v + w x (q - pos) */
        const double rq[3] = {pc[k].q[0] - r->pos[0], pc[k].q[1] - r->pos[1],
                              pc[k].q[2] - r->pos[2]};
        double wxr[3], wxn[3];
        dem_cross(r->w, rq, wxr);
        dem_cross(wi, g.n, wxn);
        for (int m = 0; m < 3; m++) {
            g.vrel[m] = vi[m] + g.li * wxn[m] - (r->v[m] + wxr[m]);
            g.wrel[m] = wi[m] - r->w[m];
        }
        dem_cforce o;
        cf->law->eval(cf, &g, slot + use[k] * DEM_PSLOT_D, dt, &o);
        out->diss = o.Pdiss * dt;
        /* energy account: elastic energy now stored, and the work the moving part does on the
         * particle over the step (reaction -F at the centre c and couple -Ti on a part moving
         * with v + w x (c - pos), w) */
        out->U = cf->law->energy(cf, g.R_star, g.delta, slot + use[k] * DEM_PSLOT_D);
        {
            const double rcp[3] = {c[0] - r->pos[0], c[1] - r->pos[1], c[2] - r->pos[2]};
            double wxc[3];
            dem_cross(r->w, rcp, wxc);
            out->win = (o.F[0] * (r->v[0] + wxc[0]) + o.F[1] * (r->v[1] + wxc[1]) +
                        o.F[2] * (r->v[2] + wxc[2]) + o.Ti[0] * r->w[0] + o.Ti[1] * r->w[1] +
                        o.Ti[2] * r->w[2]) * dt;
        }
        memcpy(out->F, o.F, sizeof out->F);
        memcpy(out->Ti, o.Ti, sizeof out->Ti);
        memcpy(out->c, c, sizeof out->c);
        /* the particle's own sum: all its candidates are in this thread's block, in order */
        s->fx[i] += o.F[0];
        s->fy[i] += o.F[1];
        s->fz[i] += o.F[2];
        s->tx[i] += o.Ti[0];
        s->ty[i] += o.Ti[1];
        s->tz[i] += o.Ti[2];
        /* per triangle: tangential force F + fn n (F = -fn n + F_t) and slip velocity */
        double ft[3];
        for (int m = 0; m < 3; m++) ft[m] = o.F[m] + o.fn * g.n[m];
        const double vn = dot3(g.vrel, g.n);
        const double vt[3] = {g.vrel[0] - vn * g.n[0], g.vrel[1] - vn * g.n[1],
                              g.vrel[2] - vn * g.n[2]};
        out->fn = o.fn;
        out->ftm = sqrt(dot3(ft, ft));
        out->vtm = sqrt(dot3(vt, vt));
        /* wear: Archard's sliding work and load-distance, in gross sliding only (dem/wear.h) */
        out->slide = wear ? o.Pslide : 0.0;
        out->lslide = wear && o.Pslide > 0.0 ? o.fn * out->vtm : 0.0;
        out->tri = pc[k].tri;
        out->ovr = g.delta / rad;
        memcpy(out->q, pc[k].q, sizeof out->q);
        out->behind = behind[k];
    }
    P->nout[e] = (unsigned char)nc;
    return 0;
}

/* First candidate of thread t's block of [0, nc): an equal share, moved up to the next change
 * of particle, so that each particle's candidates fall in one block. */
static size_t block_start(const struct dem_parts *P, size_t nc, int t, int nthr)
{
    size_t e = nc * (size_t)t / (size_t)nthr;
    while (e > 0 && e < nc && P->c_i[e] == P->c_i[e - 1]) e++;
    return e;
}

/* Diagnostics (dem/diag.h) of candidate (id, part)'s ne contacts o at time t: the part it
 * touched last, the deepest overlap, contacts with the centre behind a sheet. */
static void part_diag(dem_diag_state *d, double t, int64_t id, int part, const dem_pout *o,
                      int ne)
{
    if (id >= 0 && (size_t)id < d->cap_last) d->last_part[id] = part, d->last_t[id] = t;
    for (int k = 0; k < ne; k++) {
        if (part < d->cap_part_U) d->part_U[part] += o[k].U;
        if (o[k].ovr > d->c.part_overlap_R) {
            d->c.part_overlap_R = o[k].ovr;
            d->c.part_t_s = t;
            d->c.part_id = id;
            d->c.part = part;
            memcpy(d->c.part_pos_m, o[k].q, sizeof d->c.part_pos_m);
        }
        if (o[k].behind) {
            if (d->c.behind_steps++ == 0) {
                d->c.behind_first_t_s = t;
                d->c.behind_first_id = id;
                d->c.behind_first_part = part;
                memcpy(d->c.behind_first_pos_m, o[k].q, sizeof d->c.behind_first_pos_m);
            }
        }
    }
}

const int32_t *dem_parts_cand_index(const dem_ctx *ctx, size_t *n)
{
    const struct dem_parts *P = ctx->parts;
    *n = P && P->n ? P->ncand : 0;
    return *n ? P->c_i : NULL;
}

size_t dem_parts_cands_below(const dem_ctx *ctx, size_t i)
{
    const struct dem_parts *P = ctx->parts;
    if (!P || P->n == 0) return 0;
    size_t lo = 0, hi = P->ncand; /* c_i is non-decreasing (the rebuild walks particles) */
    while (lo < hi) {
        const size_t mid = lo + (hi - lo) / 2;
        if ((size_t)P->c_i[mid] < i) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

/* Per step, before any candidate is evaluated: zero the part loads and the per-triangle force
 * sums of the last step, and bring the planes' world form up to date. */
static void parts_prepare(struct dem_parts *P)
{
    for (size_t k = 0; k < P->ntouch; k++) {
        dem_part_rec *r = &P->p[P->touch_part[k]];
        r->tri_fn[P->touch_tri[k]] = 0;
        r->tri_ft[P->touch_tri[k]] = 0;
    }
    P->ntouch = 0;
    for (int k = 0; k < P->n; k++) {
        dem_part_rec *r = &P->p[k];
        memset(r->F, 0, sizeof r->F);
        memset(r->T, 0, sizeof r->T);
        r->ncontacts = 0;
        if (r->shape == DEM_PART_PLANE) plane_world(r, r->R, r->pos, r->wn, r->wp, &r->wd);
    }
    for (int t = 0; t < P->nscr; t++) P->scr[t].fail = 0;
}

/* Evaluate candidates [e0, e1) with scratch w (eval_cand); a stale one is noted in w. */
static void eval_block(struct dem_parts *P, dem_store *s, double dt, size_t e0, size_t e1,
                       dem_pscr *w)
{
    for (size_t e = e0; e < e1; e++)
        if (eval_cand(P, s, dt, e, w)) {
            w->fail = 1;
            w->bad = e;
            break;
        }
}

int dem_parts_begin_on_threads(dem_ctx *ctx, int nt)
{
    struct dem_parts *P = ctx->parts;
    /* the scratch and the load sums were sized at the rebuild (for the parts of then) */
    if (!P || P->n == 0 || P->nscr < nt || P->sum_np != P->n) return 0;
    parts_prepare(P);
    P->on_pair_threads = 1;
    P->sum_nt = nt;
    return 1;
}

/* The part loads of the evaluated candidates [e0, e1) into the thread's sums w (see dem_pscr):
 * the operations of parts_sum, in candidate order, on per-thread accumulators. */
static void sum_block(struct dem_parts *P, double dt, size_t e0, size_t e1, dem_pscr *w)
{
    for (size_t k = 0; k < w->nrec; k++) /* last step's triangles */
        w->tmap[P->tri_off[w->rec[k].part] + w->rec[k].tri] = -1;
    w->nrec = 0;
    memset(w->pl, 0, 6 * (size_t)P->n * sizeof *w->pl);
    memset(w->pn, 0, (size_t)P->n * sizeof *w->pn);
    double diss = 0.0, Uel = 0.0, win = 0.0;
    for (size_t e = e0; e < e1 && !w->fail; e++) {
        const int ne = P->nout[e];
        if (!ne) continue;
        const int32_t part = P->c_part[e];
        const dem_part_rec *r = &P->p[part];
        double *pl = w->pl + 6 * part;
        int32_t *tmap = w->tmap + P->tri_off[part];
        const double *ce = P->out[e * DEM_PSLOTS].c;
        const double rc[3] = {ce[0] - r->tpoint[0], ce[1] - r->tpoint[1], ce[2] - r->tpoint[2]};
        for (int k = 0; k < ne; k++) {
            const dem_pout *o = P->out + e * DEM_PSLOTS + k;
            diss += o->diss;
            Uel += o->U;
            win += o->win;
            double m1[3];
            dem_cross(rc, o->F, m1);
            for (int m = 0; m < 3; m++) {
                pl[m] -= o->F[m];
                pl[3 + m] -= m1[m] + o->Ti[m];
            }
            w->pn[part]++;
            const uint32_t t = o->tri;
            dem_ptri *q;
            if (tmap[t] >= 0) {
                q = w->rec + tmap[t];
            } else {
                if (w->nrec == w->cap_rec) { /* cannot happen: cap_rec >= contacts, triangles */
                    w->fail = 1;
                    w->bad = e;
                    break;
                }
                tmap[t] = (int32_t)w->nrec;
                q = w->rec + w->nrec++;
                *q = (dem_ptri){.part = part, .tri = t};
            }
            q->fn += o->fn;
            q->ft += o->ftm;
            q->shear += o->ftm * o->vtm * dt;
            q->archard += o->fn * o->vtm * dt;
            q->imp += o->fn * dt;
            q->slide += o->slide * dt;
            q->lslide += o->lslide * dt;
        }
    }
    w->diss = diss;
    w->U = Uel;
    w->win = win;
}

void dem_parts_eval_range(dem_ctx *ctx, size_t i0, size_t i1, int t)
{
    struct dem_parts *P = ctx->parts;
    const size_t e0 = dem_parts_cands_below(ctx, i0), e1 = dem_parts_cands_below(ctx, i1);
    eval_block(P, &ctx->p, ctx->dt, e0, e1, &P->scr[t]);
    sum_block(P, ctx->dt, e0, e1, &P->scr[t]);
}

/* The first thread scratch whose evaluation met a stale candidate, or -1. */
static int stale_scratch(const struct dem_parts *P)
{
    for (int t = 0; t < P->nscr; t++)
        if (P->scr[t].fail) return t;
    return -1;
}

/* Book one triangle's share of a step on part `part` (the per-triangle sums and, when the part
 * keeps a wear account, its energy-form terms), listing the triangle as touched when this is
 * its first load of the step. Both summing paths use it, per contact or per thread total. */
static void tri_book(struct dem_parts *P, int32_t part, uint32_t t, double fn, double ft,
                     double shear, double archard, double imp, double slide, double lslide)
{
    dem_part_rec *r = &P->p[part];
    if (r->tri_fn[t] == 0 && r->tri_ft[t] == 0 && P->ntouch < P->cap_touch) {
        P->touch_part[P->ntouch] = part;
        P->touch_tri[P->ntouch++] = t;
    }
    r->tri_fn[t] += fn;
    r->tri_ft[t] += ft;
    r->tri_shear[t] += shear;
    r->tri_archard[t] += archard;
    r->tri_imp[t] += imp;
    if (r->wear_W) {
        r->wear_W[t] += slide;
        r->wear_L[t] += lslide;
        r->wear_J[t] += imp;
    }
}

/* The part loads of the evaluated candidates: sums in candidate order (particle, then part),
 * so independent of the threads that evaluated them. The energy terms go to P->sum_*. */
static int parts_sum(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    const double dt = ctx->dt;
    const size_t nc = P->ncand;
    P->sum_diss = P->sum_U = P->sum_win = 0.0;
    const int bad = stale_scratch(P);
    if (bad >= 0)
        return DEM_FAIL(ctx, DEM_E_INTERNAL, "part candidate %zu is stale (particle %lld)",
                        P->scr[bad].bad, (long long)P->c_id[P->scr[bad].bad]);
    /* part loads: sums in candidate order */
    double diss = 0.0, Uel = 0.0, win = 0.0;
    dem_diag_state *dg = P->diag.on ? &P->diag : NULL;
    if (dg)
        for (int k = 0; k < P->n && k < dg->cap_part_U; k++) dg->part_U[k] = 0;
    for (size_t e = 0; e < nc; e++) {
        const int ne = P->nout[e];
        if (!ne) continue;
        dem_part_rec *r = &P->p[P->c_part[e]];
        if (dg) part_diag(dg, ctx->t, P->c_id[e], P->c_part[e], P->out + e * DEM_PSLOTS, ne);
        /* reaction on the part: -F at the particle centre and -Ti, i.e. the exact opposite of
         * the contact's moment on the particle about the torque point */
        const double *ce = P->out[e * DEM_PSLOTS].c; /* = s->x[i], ...: set by the eval */
        const double rc[3] = {ce[0] - r->tpoint[0], ce[1] - r->tpoint[1], ce[2] - r->tpoint[2]};
        for (int k = 0; k < ne; k++) {
            const dem_pout *o = P->out + e * DEM_PSLOTS + k;
            diss += o->diss;
            Uel += o->U;
            win += o->win;
            double m1[3];
            dem_cross(rc, o->F, m1);
            for (int m = 0; m < 3; m++) {
                r->F[m] -= o->F[m];
                r->T[m] -= m1[m] + o->Ti[m];
            }
            r->ncontacts++;
            tri_book(P, P->c_part[e], o->tri, o->fn, o->ftm, o->ftm * o->vtm * dt,
                     o->fn * o->vtm * dt, o->fn * dt, o->slide * dt, o->lslide * dt);
        }
    }
    P->sum_diss = diss;
    P->sum_U = Uel;
    P->sum_win = win;
    return DEM_OK;
}


int dem_parts_sum_on_thread(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    P->on_pair_threads = 2;
    P->sum_diss = P->sum_U = P->sum_win = 0.0;
    const int bad = stale_scratch(P);
    if (bad >= 0)
        return DEM_FAIL(ctx, DEM_E_INTERNAL, "part candidate %zu is stale (particle %lld)",
                        P->scr[bad].bad, (long long)P->c_id[P->scr[bad].bad]);
    dem_diag_state *dg = P->diag.on ? &P->diag : NULL;
    if (dg) { /* diagnostics only (no load): in candidate order, as parts_sum */
        for (int k = 0; k < P->n && k < dg->cap_part_U; k++) dg->part_U[k] = 0;
        for (size_t e = 0; e < P->ncand; e++)
            if (P->nout[e])
                part_diag(dg, ctx->t, P->c_id[e], P->c_part[e], P->out + e * DEM_PSLOTS,
                          P->nout[e]);
    }
    /* the threads' sums in thread order (parts_prepare zeroed the loads): deterministic for
     * a given thread count, though not the bits of parts_sum (the per-triangle and wear sums
     * get each thread's total of the step, not each contact) */
    double diss = 0.0, Uel = 0.0, win = 0.0;
    for (int t = 0; t < P->sum_nt; t++) {
        const dem_pscr *w = &P->scr[t];
        diss += w->diss;
        Uel += w->U;
        win += w->win;
        for (int k = 0; k < P->n; k++) {
            if (!w->pn[k]) continue;
            dem_part_rec *r = &P->p[k];
            const double *pl = w->pl + 6 * k;
            for (int m = 0; m < 3; m++) {
                r->F[m] += pl[m];
                r->T[m] += pl[3 + m];
            }
            r->ncontacts += w->pn[k];
        }
        for (size_t q = 0; q < w->nrec; q++) {
            const dem_ptri *a = w->rec + q;
            tri_book(P, a->part, a->tri, a->fn, a->ft, a->shear, a->archard, a->imp, a->slide, a->lslide);
        }
    }
    P->sum_diss = diss;
    P->sum_U = Uel;
    P->sum_win = win;
    return DEM_OK;
}

/* The part loads summed over the ranks (dem_xport_sum: in rank order), so that every rank and
 * the coupled drive see the whole machine's. The energy terms stay per rank (summed where they
 * are reported: dem_ctx_get_energy). */
static int reduce_loads(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    double *v = malloc((size_t)P->n * 7 * sizeof *v);
    if (!v) return DEM_FAIL(ctx, DEM_E_NOMEM, "part loads over the ranks");
    for (int k = 0; k < P->n; k++) {
        memcpy(v + 7 * k, P->p[k].F, 3 * sizeof *v);
        memcpy(v + 7 * k + 3, P->p[k].T, 3 * sizeof *v);
        v[7 * k + 6] = (double)P->p[k].ncontacts;
    }
    const int rc = dem_xport_sum(ctx, v, 7 * P->n);
    for (int k = 0; !rc && k < P->n; k++) {
        memcpy(P->p[k].F, v + 7 * k, 3 * sizeof *v);
        memcpy(P->p[k].T, v + 7 * k + 3, 3 * sizeof *v);
        P->p[k].ncontacts = (long)v[7 * k + 6];
    }
    free(v);
    return rc ? DEM_FAIL(ctx, rc, "part loads over the ranks: out of memory") : DEM_OK;
}

int dem_parts_forces(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    if (!P || P->n == 0) return DEM_OK;
    dem_store *s = &ctx->p;
    const double dt = ctx->dt;
    const size_t nc = P->ncand;
    const int done = P->on_pair_threads;
    P->on_pair_threads = 0;
    if (!done) {
        parts_prepare(P);
        /* the scratch was sized at the rebuild for the thread count of then */
        int nthr = ctx->n_threads < P->nscr ? ctx->n_threads : P->nscr;
        if (nc < 64 || nthr < 1) nthr = 1;
        if (nc > 0) {
#pragma omp parallel num_threads(nthr) if (nthr > 1)
            {
                const int t = nthr > 1 ? omp_get_thread_num() : 0;
                eval_block(P, s, dt, block_start(P, nc, t, nthr), block_start(P, nc, t + 1, nthr),
                           &P->scr[t]);
            }
        }
    }
    if (done < 2) { /* else summed on the pair loop's thread 0 (force.c returned its status) */
        const int rc = parts_sum(ctx);
        if (rc) return rc;
    }
    if (ctx->xp) { /* a distributed run: each rank has the contacts of its own particles */
        const int rc = reduce_loads(ctx);
        if (rc) return rc;
    }
    if (nc == 0) {
        ctx->U_parts = 0.0;
        return DEM_OK;
    }
    ctx->dissipated += P->sum_diss;
    ctx->U_parts = P->sum_U;
    ctx->work_parts_in += P->sum_win;
    return DEM_OK;
}

int dem_parts_overlap(const dem_ctx *ctx, const double x[3], double rad)
{
    struct dem_parts *P = ctx->parts;
    if (!P) return 0;
    for (int k = 0; k < P->n; k++) {
        dem_part_rec *r = &P->p[k];
        double l[3], q[3], nn[3];
        switch (r->shape) {
        case DEM_PART_PLANE: {
            double n[3], p[3], d;
            plane_world(r, r->R, r->pos, n, p, &d);
            if (dot3(n, x) - d < rad) return 1;
            break;
        }
        case DEM_PART_BOX:
            to_local(r, x, l);
            if (box_closest(r->half, l, q, nn) < rad) return 1;
            break;
        case DEM_PART_CYLINDER:
            to_local(r, x, l);
            if (cyl_dist(r, l) < rad) return 1;
            break;
        default: {
            double bb[6];
            dGeomGetAABB(r->geom, bb);
            if (!aabb_hit(bb, x, rad)) break;
            if (query_tris(P, r, x, rad)) return 1; /* no memory: refuse the placement */
            to_local(r, x, l);
            for (size_t m = 0; m < P->ncol; m++) {
                const dTriIndex *v = r->tri + 3 * P->col[m];
                dem_closest_on_triangle(l, r->vert + 3 * v[0], r->vert + 3 * v[1],
                                        r->vert + 3 * v[2], q);
                const double d[3] = {l[0] - q[0], l[1] - q[1], l[2] - q[2]};
                if (dot3(d, d) < rad * rad) return 1;
            }
            break;
        }
        }
    }
    return 0;
}
