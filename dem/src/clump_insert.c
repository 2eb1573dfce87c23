/* Clump inserters: random, non-overlapping placement of clump bodies in a box or cylinder,
 * all at once at dem_ctx_init or at a count or mass rate during the steps (the schedules of
 * the sphere inserters, insert/insert.c).
 *
 * A trial pose is a centre of mass uniform in the region and an orientation uniform on SO(3)
 * (Shoemake 1992, "Uniform random rotations", Graphics Gems III, 124-132: from three uniform
 * numbers u1..u3, q = (sqrt(1-u1) sin 2 pi u2, sqrt(1-u1) cos 2 pi u2, sqrt(u1) sin 2 pi u3,
 * sqrt(u1) cos 2 pi u3)), all from the context's RNG stream, so a run is a function of its
 * seed. The pose is kept when every member lies wholly inside the region and overlaps no
 * particle (tested against a cell grid of the particles near the region, updated as members
 * are placed) and no part. */
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "dem_impl.h"

int dem_clump_insert_add(dem_ctx *ctx, const dem_clump_insert_spec *sp, int *id)
{
    if (ctx->initialised)
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump inserters must be added before dem_ctx_init");
    const int k = ctx->cl ? ctx->cl->nins : 0;
    char name[64];
    snprintf(name, sizeof name, "%s", sp->name ? sp->name : "");
    if (!*name) snprintf(name, sizeof name, "clump insert %d", k);
    const size_t nt = sp->n_types;
    if (nt > DEM_CLUMP_MAX_TYPES_PER_INSERT || (nt && (!sp->types || !sp->mass_fraction)))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %zu types: need 1..%d with their mass fractions",
                        name, nt, DEM_CLUMP_MAX_TYPES_PER_INSERT);
    double fsum = 0;
    for (size_t k = 0; k < nt; k++) {
        if (!ctx->cl || sp->types[k] < 0 || sp->types[k] >= ctx->cl->ntypes)
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: clump type %d does not exist", name,
                            sp->types[k]);
        if (!(sp->mass_fraction[k] >= 0) || !isfinite(sp->mass_fraction[k]))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: mass_fraction[%zu] = %g: must be >= 0", name,
                            k, sp->mass_fraction[k]);
        fsum += sp->mass_fraction[k];
    }
    if (nt && !(fsum > 0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: the mass fractions sum to 0", name);
    if (!nt && (!ctx->cl || sp->type < 0 || sp->type >= ctx->cl->ntypes))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: clump type %d does not exist", name, sp->type);
    if (!(sp->count_per_s >= 0) || !isfinite(sp->count_per_s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: count_per_s = %g: must be >= 0", name,
                        sp->count_per_s);
    if (!(sp->mass_rate_kg_s >= 0) || !isfinite(sp->mass_rate_kg_s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: mass_rate_kg_s = %g: must be >= 0", name,
                        sp->mass_rate_kg_s);
    if (!(sp->start_s >= 0) || !isfinite(sp->start_s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: start_s = %g: must be >= 0", name, sp->start_s);
    if (!(sp->duration_s >= 0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: duration_s = %g: must be >= 0 (0: to the end)",
                        name, sp->duration_s);
    if (sp->mass_rate_kg_s > 0) {
        if (sp->count_per_s > 0 || sp->count != 0)
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: a mass rate (mass_rate_kg_s = %g) takes no "
                            "count (%ld) and no count_per_s (%g)", name, sp->mass_rate_kg_s,
                            sp->count, sp->count_per_s);
    } else {
        if (sp->duration_s > 0)
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: duration_s = %g: only with mass_rate_kg_s "
                            "(a count schedule ends at its count)", name, sp->duration_s);
        if (sp->count < 1)
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: count = %ld: must be > 0", name, sp->count);
    }
    if (sp->max_attempts < 0)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: max_attempts = %d: must be >= 0", name,
                        sp->max_attempts);
    const dem_region *g = &sp->region;
    const char *t = g->type ? g->type : "";
    for (int a = 0; a < 3; a++)
        if (!isfinite(sp->v_m_s[a]) || !isfinite(sp->w_rad_s[a]))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: velocity and spin must be finite", name);
    if (!strcmp(t, "box")) {
        for (int a = 0; a < 3; a++)
            if (!(g->lo_m[a] < g->hi_m[a]) || !isfinite(g->lo_m[a]) || !isfinite(g->hi_m[a]))
                return DEM_FAIL(ctx, DEM_E_INPUT, "%s: box: need finite lo_m < hi_m on every "
                                "axis (axis %d: %g, %g)", name, a, g->lo_m[a], g->hi_m[a]);
    } else if (!strcmp(t, "cylinder")) {
        const double n = sqrt(g->axis[0] * g->axis[0] + g->axis[1] * g->axis[1] +
                              g->axis[2] * g->axis[2]);
        if (!(n > 0) || !(g->radius_m > 0) || !(g->length_m > 0) || !isfinite(g->radius_m) ||
            !isfinite(g->length_m))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: cylinder: need a non-zero axis, radius_m > 0 "
                            "and length_m > 0", name);
    } else {
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: region type '%s' unknown for clumps (known: "
                        "box, cylinder)", name, t);
    }
    struct dem_clumps *C = ctx->cl;
    if (C->nins == C->cap_ins) {
        int nc = C->cap_ins ? 2 * C->cap_ins : 4;
        dem_clump_ins *p = realloc(C->ins, (size_t)nc * sizeof *p);
        if (!p) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", name);
        C->ins = p;
        C->cap_ins = nc;
    }
    dem_clump_ins *I = &C->ins[C->nins];
    memset(I, 0, sizeof *I);
    snprintf(I->name, sizeof I->name, "%s", name);
    I->region = *g;
    I->region.type = !strcmp(t, "box") ? "box" : "cylinder"; /* static strings: not the caller's */
    if (!strcmp(t, "cylinder")) {
        double *a = I->region.axis, n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        for (int q = 0; q < 3; q++) a[q] /= n;
    }
    I->type = nt ? sp->types[0] : sp->type;
    I->ntypes = (int)nt;
    if (nt) { /* number fractions ~ mass fraction / body mass */
        double c = 0, tot = 0;
        for (size_t k = 0; k < nt; k++)
            tot += sp->mass_fraction[k] / C->types[sp->types[k]].M;
        for (size_t k = 0; k < nt; k++) {
            I->types[k] = sp->types[k];
            c += sp->mass_fraction[k] / C->types[sp->types[k]].M / tot;
            I->cum[k] = c;
        }
        I->cum[nt - 1] = 1.0;
    }
    I->count = sp->count;
    I->count_per_s = sp->count_per_s;
    I->mass_rate = sp->mass_rate_kg_s;
    I->duration = sp->duration_s > 0 ? sp->duration_s : INFINITY;
    I->start = sp->start_s;
    I->next_type = -1;
    I->max_attempts = sp->max_attempts ? sp->max_attempts : 1000;
    memcpy(I->v, sp->v_m_s, sizeof I->v);
    memcpy(I->w, sp->w_rad_s, sizeof I->w);
    if (id) *id = C->nins;
    C->nins++;
    return DEM_OK;
}

int dem_clump_insert_get_placed(const dem_ctx *ctx, int id, long *placed)
{
    if (!ctx->cl || id < 0 || id >= ctx->cl->nins) return DEM_E_INPUT;
    *placed = ctx->cl->ins[id].placed;
    return DEM_OK;
}

int dem_clump_insert_get_stats(const dem_ctx *ctx, int id, dem_clump_insert_stats *out)
{
    if (!ctx->cl || id < 0 || id >= ctx->cl->nins) return DEM_E_INPUT;
    const dem_clump_ins *I = &ctx->cl->ins[id];
    *out = (dem_clump_insert_stats){.placed = I->placed, .mass_kg = I->mass, .failed = I->failed,
                                    .done = I->done};
    return DEM_OK;
}

/* A cell grid over the inserter's region (grown by the largest radius) of particle indices. */
typedef struct {
    double lo[3], cell;
    int nc[3];
    long *head, *next; /* head[cell], next[particle slot] */
    size_t *idx;       /* slot -> store index */
    size_t nslot, cap;
} grid;

static int grid_cell(const grid *G, const double x[3], int c[3])
{
    for (int a = 0; a < 3; a++) {
        c[a] = (int)floor((x[a] - G->lo[a]) / G->cell);
        if (c[a] < 0 || c[a] >= G->nc[a]) return 0;
    }
    return 1;
}

static int grid_add(grid *G, const dem_store *s, size_t i)
{
    const double x[3] = {s->x[i], s->y[i], s->z[i]};
    int c[3];
    if (!grid_cell(G, x, c)) return DEM_OK;
    if (G->nslot == G->cap) {
        size_t nc = G->cap ? 2 * G->cap : 1024;
        long *n = realloc(G->next, nc * sizeof *n);
        if (!n) return DEM_E_NOMEM;
        G->next = n;
        size_t *ix = realloc(G->idx, nc * sizeof *ix);
        if (!ix) return DEM_E_NOMEM;
        G->idx = ix;
        G->cap = nc;
    }
    const size_t cc = ((size_t)c[2] * (size_t)G->nc[1] + (size_t)c[1]) * (size_t)G->nc[0] +
                      (size_t)c[0];
    G->idx[G->nslot] = i;
    G->next[G->nslot] = G->head[cc];
    G->head[cc] = (long)G->nslot;
    G->nslot++;
    return DEM_OK;
}

/* 1 if a sphere (x, r) overlaps a particle listed in the grid (all radii <= rmax). */
static int grid_hit(const grid *G, const dem_store *s, const double x[3], double r)
{
    int c[3];
    for (int a = 0; a < 3; a++) c[a] = (int)floor((x[a] - G->lo[a]) / G->cell);
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                const int q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
                if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= G->nc[0] || q[1] >= G->nc[1] ||
                    q[2] >= G->nc[2])
                    continue;
                const size_t cc = ((size_t)q[2] * (size_t)G->nc[1] + (size_t)q[1]) *
                                      (size_t)G->nc[0] + (size_t)q[0];
                for (long e = G->head[cc]; e >= 0; e = G->next[e]) {
                    const size_t i = G->idx[e];
                    const double ex = s->x[i] - x[0], ey = s->y[i] - x[1], ez = s->z[i] - x[2];
                    const double rr = s->r[i] + r;
                    if (ex * ex + ey * ey + ez * ez < rr * rr) return 1;
                }
            }
    return 0;
}

static void grid_free(grid *G)
{
    free(G->head);
    free(G->next);
    free(G->idx);
}

/* Bounding box of the region. */
static void region_box(const dem_region *g, double lo[3], double hi[3])
{
    if (!strcmp(g->type, "box")) {
        memcpy(lo, g->lo_m, 3 * sizeof *lo);
        memcpy(hi, g->hi_m, 3 * sizeof *hi);
        return;
    }
    for (int a = 0; a < 3; a++) {
        const double e = g->base_m[a] + g->length_m * g->axis[a];
        lo[a] = fmin(g->base_m[a], e) - g->radius_m;
        hi[a] = fmax(g->base_m[a], e) + g->radius_m;
    }
}

/* 1 when the sphere (x, r) lies wholly inside the region. */
static int inside(const dem_region *g, const double x[3], double r)
{
    if (!strcmp(g->type, "box")) {
        for (int a = 0; a < 3; a++)
            if (x[a] - r < g->lo_m[a] || x[a] + r > g->hi_m[a]) return 0;
        return 1;
    }
    const double d[3] = {x[0] - g->base_m[0], x[1] - g->base_m[1], x[2] - g->base_m[2]};
    const double t = d[0] * g->axis[0] + d[1] * g->axis[1] + d[2] * g->axis[2];
    if (t < r || t > g->length_m - r) return 0;
    const double p[3] = {d[0] - t * g->axis[0], d[1] - t * g->axis[1], d[2] - t * g->axis[2]};
    const double rho = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return rho <= g->radius_m - r;
}

/* A uniform point of the region. */
static void sample_point(gsl_rng *rng, const dem_region *g, double x[3])
{
    if (!strcmp(g->type, "box")) {
        for (int a = 0; a < 3; a++)
            x[a] = g->lo_m[a] + (g->hi_m[a] - g->lo_m[a]) * gsl_rng_uniform(rng);
        return;
    }
    /* perpendicular basis (e1, e2) of the axis */
    const double *ax = g->axis;
    double e1[3] = {0, 0, 0};
    e1[fabs(ax[0]) < 0.9 ? 0 : 1] = 1.0;
    const double d = e1[0] * ax[0] + e1[1] * ax[1] + e1[2] * ax[2];
    for (int a = 0; a < 3; a++) e1[a] -= d * ax[a];
    const double n = sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (int a = 0; a < 3; a++) e1[a] /= n;
    const double e2[3] = {ax[1] * e1[2] - ax[2] * e1[1], ax[2] * e1[0] - ax[0] * e1[2],
                          ax[0] * e1[1] - ax[1] * e1[0]};
    const double t = g->length_m * gsl_rng_uniform(rng);
    const double rho = g->radius_m * sqrt(gsl_rng_uniform(rng));
    const double ph = 2.0 * M_PI * gsl_rng_uniform(rng);
    for (int a = 0; a < 3; a++)
        x[a] = g->base_m[a] + t * ax[a] + rho * (cos(ph) * e1[a] + sin(ph) * e2[a]);
}

static void sample_rotation(gsl_rng *rng, double q[4])
{
    const double u1 = gsl_rng_uniform(rng), u2 = gsl_rng_uniform(rng), u3 = gsl_rng_uniform(rng);
    const double a = sqrt(1.0 - u1), b = sqrt(u1);
    q[0] = a * sin(2.0 * M_PI * u2);
    q[1] = a * cos(2.0 * M_PI * u2);
    q[2] = b * sin(2.0 * M_PI * u3);
    q[3] = b * cos(2.0 * M_PI * u3);
}

/* The grid over the inserter's region of the store's particles now (cells of twice the largest
 * radius of the store and of the inserter's types). */
static int grid_make(dem_ctx *ctx, const dem_clump_ins *I, grid *G)
{
    const dem_store *s = &ctx->p;
    double lo[3], hi[3], rmax = 0;
    region_box(&I->region, lo, hi);
    for (size_t i = 0; i < s->n; i++) rmax = fmax(rmax, s->r[i]);
    const int nty = I->ntypes ? I->ntypes : 1;
    for (int q = 0; q < nty; q++) {
        const dem_clump_type_rec *Tq = &ctx->cl->types[I->ntypes ? I->types[q] : I->type];
        for (int k = 0; k < Tq->n; k++) rmax = fmax(rmax, Tq->r[k]);
    }
    memset(G, 0, sizeof *G);
    G->cell = 2.0 * rmax;
    size_t ncell = 1;
    for (int a = 0; a < 3; a++) {
        G->lo[a] = lo[a] - G->cell;
        G->nc[a] = (int)ceil((hi[a] - lo[a] + 2 * G->cell) / G->cell) + 1;
        ncell *= (size_t)G->nc[a];
    }
    if (ncell > ((size_t)1 << 27)) {
        /* a region huge against the grains: coarser cells (a hit test scans more) */
        const double f = cbrt((double)ncell / (double)((size_t)1 << 27)) * 1.01;
        G->cell *= f;
        ncell = 1;
        for (int a = 0; a < 3; a++) {
            G->lo[a] = lo[a] - G->cell;
            G->nc[a] = (int)ceil((hi[a] - lo[a] + 2 * G->cell) / G->cell) + 1;
            ncell *= (size_t)G->nc[a];
        }
    }
    G->head = malloc(ncell * sizeof *G->head);
    if (!G->head) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory for the grid", I->name);
    for (size_t c = 0; c < ncell; c++) G->head[c] = -1;
    for (size_t i = 0; i < s->n; i++)
        if (grid_add(G, s, i)) {
            grid_free(G);
            return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory for the grid", I->name);
        }
    return DEM_OK;
}

/* Try to place one body of `type`: 1 placed (and added to the grid), 0 no room within
 * max_attempts, < 0 an error status. */
static int place_one(dem_ctx *ctx, dem_clump_ins *I, grid *G, int type)
{
    const dem_store *s = &ctx->p;
    int ok = 0;
    const dem_clump_type_rec *T = &ctx->cl->types[type];
    dem_clump c = {.type = type};
    memcpy(c.v_m_s, I->v, sizeof c.v_m_s);
    memcpy(c.w_rad_s, I->w, sizeof c.w_rad_s);
    for (int att = 0; att < I->max_attempts && !ok; att++) {
        sample_point(ctx->rng, &I->region, c.x_m);
        sample_rotation(ctx->rng, c.q);
        double qb[4], R[9];
        dem_quat_mul(c.q, T->qA, qb);
        dem_quat_to_matrix(qb, R);
        ok = 1;
        for (int k = 0; k < T->n && ok; k++) {
            const double *o = T->b[k];
            const double x[3] = {c.x_m[0] + R[0] * o[0] + R[1] * o[1] + R[2] * o[2],
                                 c.x_m[1] + R[3] * o[0] + R[4] * o[1] + R[5] * o[2],
                                 c.x_m[2] + R[6] * o[0] + R[7] * o[1] + R[8] * o[2]};
            ok = inside(&I->region, x, T->r[k]) && !grid_hit(G, s, x, T->r[k]) &&
                 !dem_parts_overlap(ctx, x, T->r[k]);
        }
    }
    if (!ok) {
        I->failed++;
        return 0;
    }
    const size_t n0 = ctx->p.n;
    int rc = dem_clump_add(ctx, &c, 0, NULL);
    if (rc) return rc;
    s = &ctx->p;
    for (size_t i = n0; i < s->n; i++)
        if (grid_add(G, s, i))
            return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory for the grid", I->name);
    I->placed++;
    I->mass += T->M;
    return 1;
}

/* The type of the next body: drawn from the stream by the number fractions. */
static int draw_type(dem_ctx *ctx, const dem_clump_ins *I)
{
    if (!I->ntypes) return I->type;
    const double u = gsl_rng_uniform(ctx->rng);
    int q = 0;
    while (q < I->ntypes - 1 && u >= I->cum[q]) q++;
    return I->types[q];
}

/* All at once: every body's type drawn first, placed heaviest first; a body that finds no room
 * ends the placement (the region is full). Returns bodies placed or < 0. */
static long place(dem_ctx *ctx, dem_clump_ins *I)
{
    /* the type of every body, drawn first (one number per body) and sorted heaviest first */
    int *order = malloc((size_t)(I->count > 0 ? I->count : 1) * sizeof *order);
    if (!order) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", I->name);
    for (long b = 0; b < I->count; b++) order[b] = draw_type(ctx, I);
    if (I->ntypes) { /* heaviest type first (ties by index): a counting sort over the types */
        long cnt[DEM_CLUMP_MAX_TYPES_PER_INSERT] = {0};
        int rank[DEM_CLUMP_MAX_TYPES_PER_INSERT];
        for (long b = 0; b < I->count; b++)
            for (int q = 0; q < I->ntypes; q++)
                if (order[b] == I->types[q]) {
                    cnt[q]++;
                    break;
                }
        for (int q = 0; q < I->ntypes; q++) rank[q] = q;
        for (int q = 1; q < I->ntypes; q++)
            for (int p = q; p > 0; p--) {
                const double ma = ctx->cl->types[I->types[rank[p - 1]]].M;
                const double mb = ctx->cl->types[I->types[rank[p]]].M;
                if (mb <= ma) break;
                const int t = rank[p];
                rank[p] = rank[p - 1];
                rank[p - 1] = t;
            }
        long b = 0;
        for (int q = 0; q < I->ntypes; q++)
            for (long k = 0; k < cnt[rank[q]]; k++) order[b++] = I->types[rank[q]];
    }
    grid G;
    int rc = grid_make(ctx, I, &G);
    if (rc) {
        free(order);
        return rc;
    }
    const long before = I->placed;
    for (long b = 0; b < I->count; b++) {
        rc = place_one(ctx, I, &G, order[b]);
        if (rc <= 0) break; /* no room: the region is full, report what was placed */
    }
    grid_free(&G);
    free(order);
    I->done = 1;
    if (rc < 0) return rc;
    return I->placed - before;
}

static int is_rate(const dem_clump_ins *I) { return I->count_per_s > 0 || I->mass_rate > 0; }

long dem_clumps_insert_init(dem_ctx *ctx)
{
    if (!ctx->cl) return 0;
    long total = 0;
    for (int k = 0; k < ctx->cl->nins; k++) {
        dem_clump_ins *I = &ctx->cl->ins[k];
        if (is_rate(I) || I->start > 0) continue; /* in dem_ctx_step */
        long p = place(ctx, I);
        if (p < 0) return p;
        total += p;
    }
    return total;
}

/* Rate schedules: the bodies due now, as insert.c's run_one for spheres. A body that finds no
 * room keeps its drawn type and is retried at the next step. */
static int step_one(dem_ctx *ctx, dem_clump_ins *I, int *added)
{
    const double el = ctx->t - I->start;
    /* half a step of slack: t is a sum of dt and may fall just short of start_s */
    if (I->done || el < -0.5 * ctx->dt) return DEM_OK;
    if (!is_rate(I)) {
        long p = place(ctx, I);
        if (p < 0) return (int)p;
        *added += p > 0;
        return DEM_OK;
    }
    grid G;
    int built = 0, rc = DEM_OK;
    for (;;) {
        if (I->mass_rate > 0) {
            if (I->next_type < 0) I->next_type = draw_type(ctx, I);
            const double due = I->mass_rate * fmin(fmax(el, 0.0), I->duration);
            /* due once the schedule has reached the body's half mass: the placed mass stays
             * within half a body of rate * time */
            if (I->mass + 0.5 * ctx->cl->types[I->next_type].M > due) break;
        } else {
            const double d = floor(fmax(el, 0.0) * I->count_per_s + 1e-9) + 1.0;
            const long due = d > (double)I->count ? I->count : (long)d;
            if (I->placed >= due) break;
            if (I->next_type < 0) I->next_type = draw_type(ctx, I);
        }
        if (!built) {
            if ((rc = grid_make(ctx, I, &G))) return rc;
            built = 1;
        }
        rc = place_one(ctx, I, &G, I->next_type);
        if (rc <= 0) break;
        I->next_type = -1;
        (*added)++;
    }
    if (built) grid_free(&G);
    if (rc < 0) return rc;
    if (I->mass_rate > 0 ? el >= I->duration : I->placed >= I->count) I->done = 1;
    return DEM_OK;
}

int dem_clumps_insert_step(dem_ctx *ctx)
{
    if (!ctx->cl) return DEM_OK;
    int added = 0;
    for (int k = 0; k < ctx->cl->nins; k++) {
        int rc = step_one(ctx, &ctx->cl->ins[k], &added);
        if (rc) return rc;
    }
    return DEM_OK; /* dem_clump_add invalidated the list when bodies were added */
}
