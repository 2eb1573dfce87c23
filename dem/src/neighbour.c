/* Neighbour search: linked cells + Verlet list with a skin (Allen & Tildesley 1987, ch. 5).
 *
 * The list holds every pair closer than r_i + r_j + skin, once (half list, j > i). It is
 * rebuilt when some particle has moved more than skin/2 since the build (two particles
 * approaching each other then cannot have closed the gap unseen). At a build the store may be
 * re-sorted into cell order, so that particles near in space are near in memory.
 *
 * Contact history travels with the pair ids: before a build every pair in contact is saved
 * as (id_lo, id_hi, history); after it, each saved pair finds its two particles by id
 * (idx_of_id) and its entry in the row of the lower index. Swapping the roles of i and j
 * negates the history vectors (they are displacements/torques of i relative to j). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_impl.h"

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap) return DEM_OK;
    size_t nc = *cap ? *cap : 1024;
    while (nc < need) nc *= 2;
    void *q = realloc(*p, nc * elem);
    if (!q) return DEM_E_NOMEM;
    *p = q;
    *cap = nc;
    return DEM_OK;
}

/* Grow j, hist and touch together (they are indexed by the same entry). */
static int grow_entries(dem_nlist *nl, size_t need)
{
    size_t nc = nl->cap_entries ? nl->cap_entries : 4096;
    while (nc < need) nc *= 2;
    int32_t *j = realloc(nl->j, nc * sizeof *j);
    if (!j) return DEM_E_NOMEM;
    nl->j = j;
    double *h = realloc(nl->hist, nc * DEM_HIST * sizeof *h);
    if (!h) return DEM_E_NOMEM;
    nl->hist = h;
    unsigned char *t = realloc(nl->touch, nc);
    if (!t) return DEM_E_NOMEM;
    nl->touch = t;
    nl->cap_entries = nc;
    return DEM_OK;
}

void dem_nlist_free(dem_nlist *nl)
{
    free(nl->start);
    free(nl->j);
    free(nl->hist);
    free(nl->touch);
    free(nl->cell_start);
    free(nl->cell_idx);
    free(nl->pending);
    memset(nl, 0, sizeof *nl);
}

void dem_nlist_invalidate(dem_ctx *ctx)
{
    ctx->nl.cell = -1.0; /* forces a rebuild at the next check */
}

static void *save_history(const dem_ctx *ctx, size_t *count);

int dem_nlist_stash_history(dem_ctx *ctx)
{
    dem_nlist *nl = &ctx->nl;
    if (nl->pending) return DEM_OK; /* already stashed since the last build */
    size_t cnt = 0;
    void *sv = save_history(ctx, &cnt);
    if (!sv && nl->n_listed) return DEM_E_NOMEM;
    nl->pending = sv;
    nl->npending = cnt;
    nl->n_listed = 0; /* indices are about to change: the old list is dead */
    nl->cell = -1.0;
    return DEM_OK;
}

int dem_nlist_needs_rebuild(dem_ctx *ctx, double part_disp)
{
    if (ctx->nl.cell <= 0.0) return 1;
    const dem_store *s = &ctx->p;
    const double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    const double *restrict x0 = s->x0, *restrict y0 = s->y0, *restrict z0 = s->z0;
    const long n = (long)s->n;
    double m2 = 0.0;
    /* The drift of this step has found the maximum already (particles appended since, by an
     * inserter, sit at their x0); removals invalidate the list, caught above. */
    if (ctx->disp_step == ctx->step && s->n >= ctx->disp_n) {
        const double dmax = sqrt(ctx->disp2_max);
        return 2.0 * dmax > ctx->skin || dmax + part_disp > ctx->skin;
    }
    /* a max is exact, so the threaded reduction is deterministic */
#pragma omp parallel for schedule(static) reduction(max : m2) num_threads(ctx->n_threads) \
    if (ctx->n_threads > 1)
    for (long i = 0; i < n; i++) {
        const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
        const double d2 = dx * dx + dy * dy + dz * dz;
        m2 = d2 > m2 ? d2 : m2;
    }
    double dmax = sqrt(m2);
    return 2.0 * dmax > ctx->skin || dmax + part_disp > ctx->skin;
}

/* Save the history of every pair in contact, keyed by ids (old indices die with the build). */
static void *save_history(const dem_ctx *ctx, size_t *count)
{
    const dem_nlist *nl = &ctx->nl;
    const dem_store *s = &ctx->p;
    size_t cnt = 0;
    if (!nl->n_listed) {
        *count = 0;
        return NULL;
    }
    for (size_t e = 0; e < nl->n_entries; e++) cnt += nl->touch[e];
    dem_saved_hist *sv = malloc((cnt ? cnt : 1) * sizeof *sv);
    if (!sv) return NULL;
    size_t k = 0;
    for (size_t i = 0; i < nl->n_listed; i++) {
        for (size_t e = nl->start[i]; e < nl->start[i + 1]; e++) {
            if (!nl->touch[e]) continue;
            size_t j = (size_t)nl->j[e];
            int64_t a = s->id[i], b = s->id[j];
            double sg = 1.0;
            if (a > b) {
                int64_t t = a;
                a = b;
                b = t;
                sg = -1.0;
            }
            sv[k].a = a;
            sv[k].b = b;
            for (int q = 0; q < DEM_HIST; q++) sv[k].h[q] = sg * nl->hist[e * DEM_HIST + q];
            k++;
        }
    }
    *count = k;
    return sv;
}

/* Bin particles [0, np) (the owned ones and, on a rank of a distributed run, its ghosts) into
 * cells of their bounding box; fills cell_start/cell_idx. */
static int bin(dem_ctx *ctx, double cell, size_t np)
{
    dem_nlist *nl = &ctx->nl;
    const dem_store *sp = &ctx->p;
    struct {
        size_t n;
        const double *x, *y, *z;
    } sv = {np, sp->x, sp->y, sp->z}, *s = &sv;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    const double *c[3] = {s->x, s->y, s->z};
    for (int a = 0; a < 3; a++)
        for (size_t i = 0; i < s->n; i++) {
            if (c[a][i] < lo[a]) lo[a] = c[a][i];
            if (c[a][i] > hi[a]) hi[a] = c[a][i];
        }
    if (s->n == 0)
        for (int a = 0; a < 3; a++) lo[a] = hi[a] = 0.0;
    /* A particle flying far away must not blow up the grid: cap cells at ~2 per particle. */
    size_t ncell;
    for (;;) {
        ncell = 1;
        for (int a = 0; a < 3; a++) {
            nl->nc[a] = (int)floor((hi[a] - lo[a]) / cell) + 1;
            ncell *= (size_t)nl->nc[a];
        }
        if (ncell <= 2 * s->n + 64) break;
        cell *= 1.25;
    }
    memcpy(nl->lo, lo, sizeof lo);
    nl->cell = cell;
    if (grow((void **)&nl->cell_start, &nl->cap_cells, ncell + 1, sizeof(size_t)) ||
        grow((void **)&nl->cell_idx, &nl->cap_cellidx, s->n + 1, sizeof(size_t)))
        return DEM_E_NOMEM;
    size_t *cs = nl->cell_start;
    memset(cs, 0, (ncell + 1) * sizeof *cs);
    size_t *cellof = malloc((s->n ? s->n : 1) * sizeof *cellof);
    if (!cellof) return DEM_E_NOMEM;
    for (size_t i = 0; i < s->n; i++) {
        int ix = (int)((s->x[i] - lo[0]) / cell), iy = (int)((s->y[i] - lo[1]) / cell),
            iz = (int)((s->z[i] - lo[2]) / cell);
        cellof[i] = ((size_t)iz * (size_t)nl->nc[1] + (size_t)iy) * (size_t)nl->nc[0] + (size_t)ix;
        cs[cellof[i] + 1]++;
    }
    for (size_t q = 0; q < ncell; q++) cs[q + 1] += cs[q];
    /* counting sort, stable: particles keep their relative order within a cell */
    size_t *fill = malloc((ncell ? ncell : 1) * sizeof *fill);
    if (!fill) {
        free(cellof);
        return DEM_E_NOMEM;
    }
    memcpy(fill, cs, ncell * sizeof *fill);
    for (size_t i = 0; i < s->n; i++) nl->cell_idx[fill[cellof[i]]++] = i;
    free(fill);
    free(cellof);
    return DEM_OK;
}

int dem_nlist_build(dem_ctx *ctx, int resort)
{
    dem_nlist *nl = &ctx->nl;
    dem_store *s = &ctx->p;
    size_t nsaved = 0;
    dem_saved_hist *sv;
    if (nl->pending) { /* stashed before a removal changed the indices */
        sv = nl->pending;
        nsaved = nl->npending;
        nl->pending = NULL;
        nl->npending = 0;
    } else {
        sv = save_history(ctx, &nsaved);
        if (!sv && nl->n_listed) return DEM_FAIL(ctx, DEM_E_NOMEM, "neighbour list");
    }

    double rmin, rmax;
    dem_radius_range(ctx, &rmin, &rmax);
    if (!isfinite(rmax) || rmax <= 0) rmax = rmin = 1e-3;
    const double cell = 2.0 * rmax + ctx->skin + ctx->contact_reach;
    /* a distributed run: particles that left the slab go to their owners first (transport.c) */
    int rc = dem_xport_migrate(ctx, &sv, &nsaved);
    if (rc) {
        free(sv);
        return rc;
    }
    if ((rc = bin(ctx, cell, s->n))) goto fail;
    if (resort && s->n > 1) {
        if ((rc = dem_store_permute(ctx, nl->cell_idx))) goto fail;
        for (size_t i = 0; i < s->n; i++) nl->cell_idx[i] = i;
    }
    if (ctx->xp) { /* then the ghosts, binned with the owned particles */
        if ((rc = dem_xport_ghosts(ctx))) {
            free(sv);
            return rc;
        }
        if ((rc = bin(ctx, cell, s->n + ctx->ng))) goto fail;
    }
    const size_t n_own = s->n;
    /* inverse of cell_idx: which cell each particle is in */
    const int nx = nl->nc[0], ny = nl->nc[1], nz = nl->nc[2];
    if (grow((void **)&nl->start, &nl->cap_start, s->n + 1, sizeof(size_t))) {
        rc = DEM_E_NOMEM;
        goto fail;
    }
    size_t ne = 0;
    nl->start[0] = 0;
    for (size_t i = 0; i < s->n; i++) {
        const double xi = s->x[i], yi = s->y[i], zi = s->z[i], ri = s->r[i];
        int cx = (int)((xi - nl->lo[0]) / nl->cell), cy = (int)((yi - nl->lo[1]) / nl->cell),
            cz = (int)((zi - nl->lo[2]) / nl->cell);
        for (int dz = -1; dz <= 1; dz++) {
            int z = cz + dz;
            if (z < 0 || z >= nz) continue;
            for (int dy = -1; dy <= 1; dy++) {
                int y = cy + dy;
                if (y < 0 || y >= ny) continue;
                for (int dx = -1; dx <= 1; dx++) {
                    int x = cx + dx;
                    if (x < 0 || x >= nx) continue;
                    size_t c = ((size_t)z * (size_t)ny + (size_t)y) * (size_t)nx + (size_t)x;
                    for (size_t q = nl->cell_start[c]; q < nl->cell_start[c + 1]; q++) {
                        size_t j = nl->cell_idx[q];
                        if (j <= i) continue;
                        /* a ghost pair is listed by the rank of its lower id (transport.c) */
                        if (j >= n_own && s->id[j] < s->id[i]) continue;
                        double ddx = s->x[j] - xi, ddy = s->y[j] - yi, ddz = s->z[j] - zi;
                        double cut = ri + s->r[j] + ctx->skin + ctx->contact_reach;
                        if (ddx * ddx + ddy * ddy + ddz * ddz >= cut * cut) continue;
                        if (ne >= nl->cap_entries && grow_entries(nl, ne + 1)) {
                            rc = DEM_E_NOMEM;
                            goto fail;
                        }
                        nl->j[ne] = (int32_t)j;
                        ne++;
                    }
                }
            }
        }
        nl->start[i + 1] = ne;
    }
    nl->n_entries = ne;
    nl->n_listed = s->n;
    nl->own_nt = 0; /* new list, new thread blocks (force.c) */
    /* carry history over: a saved pair finds its particles by id and then its entry among the
     * few of the lower index's row (no sort, no search over all saved pairs) */
    if (ne) { /* an empty list may have no arrays yet (memset(NULL, ...) is undefined) */
        memset(nl->touch, 0, ne);
        memset(nl->hist, 0, ne * DEM_HIST * sizeof *nl->hist);
    }
    for (size_t k = 0; k < nsaved; k++) {
        const dem_saved_hist *f = &sv[k];
        if (f->a < 0 || f->b < 0 || (size_t)f->a >= ctx->id_cap || (size_t)f->b >= ctx->id_cap)
            continue;
        int64_t ia = ctx->idx_of_id[f->a], ib = ctx->idx_of_id[f->b];
        if (ia < 0 || ib < 0 || (size_t)ia >= n_own + ctx->ng || (size_t)ib >= n_own + ctx->ng)
            continue; /* gone */
        double sg = 1.0; /* saved as i = lower id: negated when that is the higher index */
        if (ia > ib) {
            const int64_t t = ia;
            ia = ib;
            ib = t;
            sg = -1.0;
        }
        if ((size_t)ia >= n_own) continue; /* two ghosts: the pair is another rank's */
        for (size_t e = nl->start[ia]; e < nl->start[ia + 1]; e++) {
            if (nl->j[e] != (int32_t)ib) continue;
            double *h = nl->hist + e * DEM_HIST;
            for (int q = 0; q < DEM_HIST; q++) h[q] = sg * f->h[q];
            nl->touch[e] = 1;
            break;
        }
    }
    for (size_t i = 0; i < s->n; i++) {
        s->x0[i] = s->x[i];
        s->y0[i] = s->y[i];
        s->z0[i] = s->z[i];
    }
    free(sv);
    ctx->rebuilds++;
    return DEM_OK;
fail:
    free(sv);
    return DEM_FAIL(ctx, rc, "neighbour list build failed (%zu particles): %s", s->n,
                    dem_strerror(rc));
}
