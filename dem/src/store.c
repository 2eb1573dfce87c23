/* The particle store: a structure of arrays that grows geometrically at insertion only. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_impl.h"

#define DOUBLE_ARRAYS(s)                                                                         \
    &(s)->x, &(s)->y, &(s)->z, &(s)->vx, &(s)->vy, &(s)->vz, &(s)->wx, &(s)->wy, &(s)->wz,         \
        &(s)->fx, &(s)->fy, &(s)->fz, &(s)->tx, &(s)->ty, &(s)->tz, &(s)->r, &(s)->m,             \
        &(s)->inv_m, &(s)->inv_I, &(s)->x0, &(s)->y0, &(s)->z0, &(s)->mass

int dem_store_reserve(dem_ctx *ctx, size_t cap)
{
    dem_store *s = &ctx->p;
    if (cap <= s->cap) return DEM_OK;
    size_t nc = s->cap ? s->cap : 64;
    while (nc < cap) nc *= 2;
    double **arrs[] = {DOUBLE_ARRAYS(s)};
    for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) {
        double *p = realloc(*arrs[i], nc * sizeof(double));
        if (!p) return DEM_E_NOMEM;
        *arrs[i] = p;
    }
    int *mat = realloc(s->mat, nc * sizeof *mat);
    if (!mat) return DEM_E_NOMEM;
    s->mat = mat;
    int64_t *id = realloc(s->id, nc * sizeof *id);
    if (!id) return DEM_E_NOMEM;
    s->id = id;
    int32_t *cl = realloc(s->clump, nc * sizeof *cl);
    if (!cl) return DEM_E_NOMEM;
    s->clump = cl;
    s->cap = nc;
    return DEM_OK;
}

static int ensure_id_map(dem_ctx *ctx, int64_t id)
{
    if ((size_t)id < ctx->id_cap) return DEM_OK;
    size_t nc = ctx->id_cap ? ctx->id_cap : 256;
    while (nc <= (size_t)id) nc *= 2;
    int64_t *m = realloc(ctx->idx_of_id, nc * sizeof *m);
    if (!m) return DEM_E_NOMEM;
    for (size_t i = ctx->id_cap; i < nc; i++) m[i] = -1;
    ctx->idx_of_id = m;
    ctx->id_cap = nc;
    return DEM_OK;
}

int dem_store_id_map(dem_ctx *ctx, int64_t max_id)
{
    return max_id < 0 ? DEM_OK : ensure_id_map(ctx, max_id);
}

void dem_store_compact(dem_ctx *ctx, const unsigned char *keep)
{
    dem_store *s = &ctx->p;
    double **arrs[] = {DOUBLE_ARRAYS(s)};
    size_t w = 0;
    for (size_t k = 0; k < s->n; k++) {
        if (!keep[k]) {
            ctx->idx_of_id[s->id[k]] = -1;
            continue;
        }
        if (w != k) {
            for (size_t a = 0; a < sizeof arrs / sizeof arrs[0]; a++) (*arrs[a])[w] = (*arrs[a])[k];
            s->mat[w] = s->mat[k];
            s->clump[w] = s->clump[k];
            s->id[w] = s->id[k];
        }
        ctx->idx_of_id[s->id[w]] = (int64_t)w;
        w++;
    }
    s->n = w;
}

void dem_store_pack(const dem_ctx *ctx, size_t k, double *o)
{
    const dem_store *s = &ctx->p;
    o[0] = s->x[k], o[1] = s->y[k], o[2] = s->z[k];
    o[3] = s->vx[k], o[4] = s->vy[k], o[5] = s->vz[k];
    o[6] = s->wx[k], o[7] = s->wy[k], o[8] = s->wz[k];
    o[9] = s->r[k], o[10] = s->m[k], o[11] = s->inv_m[k], o[12] = s->inv_I[k];
    o[13] = s->mass[k], o[14] = (double)s->mat[k], o[15] = (double)s->id[k];
}

void dem_store_unpack(dem_ctx *ctx, size_t k, const double *in)
{
    dem_store *s = &ctx->p;
    s->x[k] = s->x0[k] = in[0], s->y[k] = s->y0[k] = in[1], s->z[k] = s->z0[k] = in[2];
    s->vx[k] = in[3], s->vy[k] = in[4], s->vz[k] = in[5];
    s->wx[k] = in[6], s->wy[k] = in[7], s->wz[k] = in[8];
    s->r[k] = in[9], s->m[k] = in[10], s->inv_m[k] = in[11], s->inv_I[k] = in[12];
    s->mass[k] = in[13], s->mat[k] = (int)in[14], s->id[k] = (int64_t)in[15];
    s->fx[k] = s->fy[k] = s->fz[k] = s->tx[k] = s->ty[k] = s->tz[k] = 0.0;
    s->clump[k] = -1;
    ctx->idx_of_id[s->id[k]] = (int64_t)k;
}

long dem_store_append(dem_ctx *ctx, const dem_particle *p)
{
    dem_store *s = &ctx->p;
    if (dem_store_reserve(ctx, s->n + 1)) return -1;
    if (ensure_id_map(ctx, ctx->next_id)) return -1;
    size_t k = s->n;
    const dem_material_rec *mr = &ctx->mat[p->material];
    const double r = p->radius_m;
    const double m = mr->rho * 4.0 / 3.0 * M_PI * r * r * r;
    s->x[k] = s->x0[k] = p->x_m[0];
    s->y[k] = s->y0[k] = p->x_m[1];
    s->z[k] = s->z0[k] = p->x_m[2];
    s->vx[k] = p->v_m_s[0];
    s->vy[k] = p->v_m_s[1];
    s->vz[k] = p->v_m_s[2];
    s->wx[k] = p->w_rad_s[0];
    s->wy[k] = p->w_rad_s[1];
    s->wz[k] = p->w_rad_s[2];
    s->fx[k] = s->fy[k] = s->fz[k] = s->tx[k] = s->ty[k] = s->tz[k] = 0.0;
    s->r[k] = r;
    s->m[k] = s->mass[k] = m;
    s->inv_m[k] = 1.0 / m;
    s->inv_I[k] = 1.0 / (0.4 * m * r * r); /* solid sphere */
    s->mat[k] = p->material;
    s->clump[k] = -1; /* a free sphere; dem_clump_add sets its members */
    s->id[k] = ctx->next_id;
    ctx->idx_of_id[ctx->next_id] = (int64_t)k;
    ctx->next_id++;
    s->n++;
    return (long)k;
}

double dem_store_energy(const dem_ctx *ctx, size_t k)
{
    const dem_store *s = &ctx->p;
    return 0.5 * s->m[k] * (s->vx[k] * s->vx[k] + s->vy[k] * s->vy[k] + s->vz[k] * s->vz[k]) +
           0.5 / s->inv_I[k] * (s->wx[k] * s->wx[k] + s->wy[k] * s->wy[k] + s->wz[k] * s->wz[k]) -
           s->m[k] * (ctx->g[0] * s->x[k] + ctx->g[1] * s->y[k] + ctx->g[2] * s->z[k]);
}

void dem_store_remove(dem_ctx *ctx, size_t k)
{
    dem_store *s = &ctx->p;
    size_t last = s->n - 1;
    ctx->idx_of_id[s->id[k]] = -1;
    if (k != last) {
        double **arrs[] = {DOUBLE_ARRAYS(s)};
        for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) (*arrs[i])[k] = (*arrs[i])[last];
        s->mat[k] = s->mat[last];
        s->clump[k] = s->clump[last];
        s->id[k] = s->id[last];
        ctx->idx_of_id[s->id[k]] = (int64_t)k;
    }
    s->n--;
}

int dem_store_index_ids(dem_ctx *ctx)
{
    for (size_t k = 0; k < ctx->p.n; k++) ctx->idx_of_id[ctx->p.id[k]] = (int64_t)k;
    return DEM_OK;
}

int dem_store_permute(dem_ctx *ctx, const size_t *perm)
{
    dem_store *s = &ctx->p;
    size_t n = s->n;
    double *tmp = malloc((n ? n : 1) * sizeof *tmp);
    if (!tmp) return DEM_E_NOMEM;
    double **arrs[] = {DOUBLE_ARRAYS(s)};
    for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) {
        double *a = *arrs[i];
        for (size_t k = 0; k < n; k++) tmp[k] = a[perm[k]];
        memcpy(a, tmp, n * sizeof *a);
    }
    int *ti = (int *)tmp; /* n ints fit in n doubles */
    for (size_t k = 0; k < n; k++) ti[k] = s->mat[perm[k]];
    memcpy(s->mat, ti, n * sizeof *ti);
    if (ctx->cl) { /* without clump types every entry is -1: nothing to move */
        int32_t *tc = (int32_t *)tmp;
        for (size_t k = 0; k < n; k++) tc[k] = s->clump[perm[k]];
        memcpy(s->clump, tc, n * sizeof *tc);
    }
    int64_t *tl = (int64_t *)tmp;
    for (size_t k = 0; k < n; k++) tl[k] = s->id[perm[k]];
    memcpy(s->id, tl, n * sizeof *tl);
    free(tmp);
    return dem_store_index_ids(ctx);
}

/* Smallest and largest radius the run has or will have: the particles present, the declared
 * range (dem_ctx_set_radius_range), and what the inserters and clump types can add. */
void dem_radius_range(const dem_ctx *ctx, double *rmin, double *rmax)
{
    double lo = INFINITY, hi = 0;
    for (size_t i = 0; i < ctx->p.n; i++) {
        if (ctx->p.r[i] < lo) lo = ctx->p.r[i];
        if (ctx->p.r[i] > hi) hi = ctx->p.r[i];
    }
    if (ctx->r_min_decl > 0) {
        if (ctx->r_min_decl < lo) lo = ctx->r_min_decl;
        if (ctx->r_max_decl > hi) hi = ctx->r_max_decl;
    }
    double a = INFINITY, b = 0;
    dem_inserts_radius_range(ctx, &a, &b);
    dem_clumps_radius_range(ctx, &a, &b);
    if (a < lo) lo = a;
    if (b > hi) hi = b;
    *rmin = lo;
    *rmax = hi;
}
