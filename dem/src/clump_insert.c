/* Clump inserters: random, non-overlapping placement of clump bodies in a box or cylinder,
 * all at once at dem_ctx_init or at a count or mass rate during the steps (the schedules of
 * the sphere inserters, insert/insert.c).
 *
 * The region is an inserter region type that holds bodies (insert/region.h: box, cylinder) and
 * the overlap test uses the insertion grid of the sphere inserters (insert/grid.h).
 * A trial pose is a centre of mass uniform in the region and an orientation uniform on SO(3)
 * (Shoemake 1992, "Uniform random rotations", Graphics Gems III, 124-132: from three uniform
 * numbers u1..u3, q = (sqrt(1-u1) sin 2 pi u2, sqrt(1-u1) cos 2 pi u2, sqrt(u1) sin 2 pi u3,
 * sqrt(u1) cos 2 pi u3)), all from the context's RNG stream, so a run is a function of its
 * seed. The pose is kept when every member lies wholly inside the region and overlaps no
 * particle (the grid of the particles near the region, updated as members are placed) and no
 * part. */
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "dem_impl.h"
#include "insert/grid.h"

/* The names of the region types that hold bodies (volumes), for messages. */
static const char *volume_names(char *buf, size_t len)
{
    buf[0] = '\0';
    const char *const *names = dem_region_types();
    size_t n = 0;
    for (int k = 0; names[k]; k++) {
        const dem_region_type *t = dem_region_type_find(names[k]);
        if (t && t->contains && n < len)
            n += (size_t)snprintf(buf + n, len - n, "%s%s", n ? ", " : "", names[k]);
    }
    return buf;
}

/* The body type or the type distribution of sp. */
static int check_types(dem_ctx *ctx, const dem_clump_insert_spec *sp, const char *name)
{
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
    return DEM_OK;
}

/* The schedule, velocity and spin of sp. */
static int check_schedule(dem_ctx *ctx, const dem_clump_insert_spec *sp, const char *name)
{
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
    for (int a = 0; a < 3; a++)
        if (!isfinite(sp->v_m_s[a]) || !isfinite(sp->w_rad_s[a]))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: velocity and spin must be finite", name);
    return DEM_OK;
}

/* The region of sp: a registered region type that holds bodies, with its geometry. */
static int region_of(dem_ctx *ctx, const dem_clump_insert_spec *sp, const char *name,
                     const dem_region_type **out, dem_region_geo *geo)
{
    const char *t = sp->region.type ? sp->region.type : "";
    const dem_region_type *rt = dem_region_type_find(t);
    char known[256];
    if (!rt || !rt->contains)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: region type '%s' unknown for clumps (known: %s)",
                        name, t, volume_names(known, sizeof known));
    memset(geo, 0, sizeof *geo);
    geo->in = sp->region;
    char why[256] = "";
    if (rt->init(geo, &sp->region, why, sizeof why))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %s", name, why);
    geo->in.type = rt->name; /* static strings: not the caller's */
    *out = rt;
    return DEM_OK;
}

int dem_clump_insert_add(dem_ctx *ctx, const dem_clump_insert_spec *sp, int *id)
{
    if (ctx->initialised)
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump inserters must be added before dem_ctx_init");
    const int k = ctx->cl ? ctx->cl->nins : 0;
    char name[64];
    snprintf(name, sizeof name, "%s", sp->name ? sp->name : "");
    if (!*name) snprintf(name, sizeof name, "clump insert %d", k);
    const size_t nt = sp->n_types;
    const dem_region_type *rt = NULL;
    dem_region_geo geo;
    int rc = check_types(ctx, sp, name);
    if (!rc) rc = check_schedule(ctx, sp, name);
    if (!rc) rc = region_of(ctx, sp, name, &rt, &geo);
    if (rc) return rc;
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
    I->rt = rt;
    I->geo = geo;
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

static void sample_rotation(gsl_rng *rng, double q[4])
{
    const double u1 = gsl_rng_uniform(rng), u2 = gsl_rng_uniform(rng), u3 = gsl_rng_uniform(rng);
    const double a = sqrt(1.0 - u1), b = sqrt(u1);
    q[0] = a * sin(2.0 * M_PI * u2);
    q[1] = a * cos(2.0 * M_PI * u2);
    q[2] = b * sin(2.0 * M_PI * u3);
    q[3] = b * cos(2.0 * M_PI * u3);
}

/* The insertion grid over the inserter's region of the store's particles now (reach: twice
 * the largest radius of the store and of the inserter's types). */
static int grid_make(dem_ctx *ctx, const dem_clump_ins *I, dem_insert_grid *G)
{
    const dem_store *s = &ctx->p;
    double lo[3], hi[3], rmax = 0;
    I->rt->bbox(&I->geo, lo, hi);
    for (size_t i = 0; i < s->n; i++) rmax = fmax(rmax, s->r[i]);
    const int nty = I->ntypes ? I->ntypes : 1;
    for (int q = 0; q < nty; q++) {
        const dem_clump_type_rec *Tq = &ctx->cl->types[I->ntypes ? I->types[q] : I->type];
        for (int k = 0; k < Tq->n; k++) rmax = fmax(rmax, Tq->r[k]);
    }
    memset(G, 0, sizeof *G);
    if (dem_insert_grid_build(G, s, lo, hi, 2.0 * rmax, 0)) {
        dem_insert_grid_free(G);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory for the grid", I->name);
    }
    return DEM_OK;
}

/* Try to place one body of `type`: 1 placed (and added to the grid), 0 no room within
 * max_attempts, < 0 an error status. */
static int place_one(dem_ctx *ctx, dem_clump_ins *I, dem_insert_grid *G, int type)
{
    const dem_store *s = &ctx->p;
    int ok = 0;
    const dem_clump_type_rec *T = &ctx->cl->types[type];
    dem_clump c = {.type = type};
    memcpy(c.v_m_s, I->v, sizeof c.v_m_s);
    memcpy(c.w_rad_s, I->w, sizeof c.w_rad_s);
    for (int att = 0; att < I->max_attempts && !ok; att++) {
        I->rt->sample(&I->geo, 0.0, ctx->rng, c.x_m); /* the centre of mass, anywhere inside */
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
            ok = I->rt->contains(&I->geo, x, T->r[k]) &&
                 !dem_insert_grid_overlaps(G, s, x, T->r[k]) &&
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
    if (dem_insert_grid_reserve(G, s->n))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory for the grid", I->name);
    for (size_t i = n0; i < s->n; i++) dem_insert_grid_add(G, s, i);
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
    dem_insert_grid G;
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
    dem_insert_grid_free(&G);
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
    dem_insert_grid G;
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
    if (built) dem_insert_grid_free(&G);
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
