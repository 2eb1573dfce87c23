/* Explicit particles: add, look up by id, views of the store. */
#include <dem/particle.h>

#include <math.h>

#include "dem_impl.h"

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* Overlap of a new sphere with the existing ones: O(n), used for explicit particles only
 * (inserters test against their own cell grid). */
long dem_particle_overlap_index(const dem_ctx *ctx, const double x[3], double r)
{
    const dem_store *s = &ctx->p;
    for (size_t k = 0; k < s->n; k++) {
        double dx = s->x[k] - x[0], dy = s->y[k] - x[1], dz = s->z[k] - x[2];
        double rr = s->r[k] + r;
        if (dx * dx + dy * dy + dz * dz < rr * rr) return (long)k;
    }
    return -1;
}

int dem_particle_add(dem_ctx *ctx, const dem_particle *p, int check_overlap, int64_t *id)
{
    if (!finite3(p->x_m) || !finite3(p->v_m_s) || !finite3(p->w_rad_s) || !isfinite(p->radius_m))
        return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld: position, velocity, spin and radius "
                        "must be finite", (long long)ctx->next_id);
    if (!(p->radius_m > 0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld: radius_m = %g: must be > 0",
                        (long long)ctx->next_id, p->radius_m);
    if (p->material < 0 || p->material >= ctx->nmat)
        return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld: material %d does not exist",
                        (long long)ctx->next_id, p->material);
    if (check_overlap) {
        long k = dem_particle_overlap_index(ctx, p->x_m, p->radius_m);
        if (k >= 0)
            return DEM_FAIL(ctx, DEM_E_INPUT,
                            "particle %lld at (%g, %g, %g) m overlaps particle %lld",
                            (long long)ctx->next_id, p->x_m[0], p->x_m[1], p->x_m[2],
                            (long long)ctx->p.id[k]);
        if (dem_parts_overlap(ctx, p->x_m, p->radius_m))
            return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld at (%g, %g, %g) m overlaps a part",
                            (long long)ctx->next_id, p->x_m[0], p->x_m[1], p->x_m[2]);
    }
    long k = dem_store_append(ctx, p);
    if (k < 0) return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory adding a particle");
    if (id) *id = ctx->p.id[k];
    if (ctx->initialised) dem_nlist_invalidate(ctx);
    return DEM_OK;
}

size_t dem_particle_count(const dem_ctx *ctx) { return ctx->p.n; }

int64_t dem_particle_max_id(const dem_ctx *ctx) { return ctx->next_id - 1; }

int dem_particle_get_view(const dem_ctx *ctx, dem_particle_view *v)
{
    const dem_store *s = &ctx->p;
    *v = (dem_particle_view){.n = s->n, .x = s->x, .y = s->y, .z = s->z, .vx = s->vx,
                             .vy = s->vy, .vz = s->vz, .wx = s->wx, .wy = s->wy, .wz = s->wz,
                             .fx = s->fx, .fy = s->fy, .fz = s->fz, .r = s->r, .m = s->mass,
                             .mat = s->mat, .id = s->id, .clump = s->clump};
    return DEM_OK;
}

static long index_of(const dem_ctx *ctx, int64_t id)
{
    if (id <= 0 || (size_t)id >= ctx->id_cap) return -1;
    const long k = (long)ctx->idx_of_id[id];
    return k < (long)ctx->p.n ? k : -1; /* a ghost (transport.c) is another rank's particle */
}

int dem_particle_get(const dem_ctx *ctx, int64_t id, dem_particle *out)
{
    long k = index_of(ctx, id);
    if (k < 0) return DEM_E_INPUT;
    const dem_store *s = &ctx->p;
    *out = (dem_particle){.x_m = {s->x[k], s->y[k], s->z[k]},
                          .v_m_s = {s->vx[k], s->vy[k], s->vz[k]},
                          .w_rad_s = {s->wx[k], s->wy[k], s->wz[k]},
                          .radius_m = s->r[k],
                          .material = s->mat[k]};
    return DEM_OK;
}

int dem_particle_remove(dem_ctx *ctx, int64_t id)
{
    long k = index_of(ctx, id);
    if (k < 0) return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld does not exist", (long long)id);
    dem_store *s = &ctx->p;
    if (s->clump[k] >= 0)
        return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld is a clump member: remove its body",
                        (long long)id);
    if (dem_nlist_stash_history(ctx)) return DEM_FAIL(ctx, DEM_E_NOMEM, "removing particles");
    ctx->taken++;
    ctx->taken_mass += s->m[k];
    ctx->lost_energy += dem_store_energy(ctx, (size_t)k);
    dem_store_remove(ctx, (size_t)k);
    dem_nlist_invalidate(ctx);
    return DEM_OK;
}

int dem_particle_set_velocity(dem_ctx *ctx, int64_t id, const double v[3], const double w[3])
{
    long k = index_of(ctx, id);
    if (k < 0) return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld does not exist", (long long)id);
    if (!finite3(v) || !finite3(w))
        return DEM_FAIL(ctx, DEM_E_INPUT, "particle %lld: velocity must be finite", (long long)id);
    dem_store *s = &ctx->p;
    s->vx[k] = v[0];
    s->vy[k] = v[1];
    s->vz[k] = v[2];
    s->wx[k] = w[0];
    s->wy[k] = w[1];
    s->wz[k] = w[2];
    return DEM_OK;
}
