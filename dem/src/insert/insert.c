/* Inserters: schedules, non-overlapping random placement, stats, restart state.
 *
 * Placement is random sequential addition: a trial centre is drawn uniformly in the region and
 * kept if the sphere overlaps no particle and no part, else redrawn, up to max_attempts. Its
 * jamming limit is a solid fraction of about 0.38 in 3D (Torquato & Stillinger 2006,
 * Rev. Mod. Phys. 82, 2633 -- RSA of equal spheres, phi_J = 0.3841) and 0.547 in 2D, so a
 * region filled all at once should be sized for ~0.3; init refuses a count that no packing
 * could hold (solid fraction > 0.6, near random close packing 0.64; covered area > 0.9, near
 * hexagonal 0.907) and otherwise reports a shortfall through the stats.
 *
 * Overlap tests use the insertion grid (grid.c) over the region's bounding box, grown by the
 * largest possible contact distance, built from the store when an insertion is due (O(n), only
 * on steps that insert) and extended by each particle placed. */
#include <dem/insert.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grid.h"
#include "insert_impl.h"
#include "insert_query.h"
#include "insert_state.h"

/* ---- type registries ---- */

static const dem_region_type *const region_types[] = {
#define DEM_REGION(name) &dem_region_##name,
#include "region_list.h"
#undef DEM_REGION
    NULL};
static const dem_size_type *const size_types[] = {
#define DEM_SIZE(name) &dem_size_##name,
#include "size_list.h"
#undef DEM_SIZE
    NULL};
static const char *const region_names[] = {
#define DEM_REGION(name) #name,
#include "region_list.h"
#undef DEM_REGION
    NULL};
static const char *const size_names[] = {
#define DEM_SIZE(name) #name,
#include "size_list.h"
#undef DEM_SIZE
    NULL};

const char *const *dem_region_types(void) { return region_names; }
const char *const *dem_size_types(void) { return size_names; }

const dem_region_type *dem_region_type_find(const char *name)
{
    for (size_t i = 0; name && region_types[i]; i++)
        if (!strcmp(region_types[i]->name, name)) return region_types[i];
    return NULL;
}

const dem_size_type *dem_size_type_find(const char *name)
{
    for (size_t i = 0; name && size_types[i]; i++)
        if (!strcmp(size_types[i]->name, name)) return size_types[i];
    return NULL;
}

static void list_names(const char *const *names, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = '\0';
    for (size_t i = 0; names[i] && k < len; i++)
        k += (size_t)snprintf(buf + k, len - k, "%s%s", i ? ", " : "", names[i]);
}

/* ---- records ---- */

typedef struct {
    char name[64];
    const dem_region_type *rt;
    dem_region_geo geo;
    const dem_size_type *st;
    dem_size_state size;
    dem_insert_spec spec; /* copy; its string and table pointers are not kept */
    double rho;           /* material density, at init */
    /* run state (packed for restarts) */
    long placed, failed;
    double mass;
    int done;
    int have_next;
    double r_next;        /* radius of the next particle, drawn once and kept across trials */
} insert_rec;


struct dem_inserts {
    insert_rec *rec;
    int n, cap;
    dem_insert_grid grid;
    /* a distributed run: the particles of every rank near the region (gathered when one is due)
     * and those placed since, x y z r only; what the overlap test sees instead of the store */
    dem_store obst;
};

/* restart state, one per inserter */
typedef struct {
    int32_t region, size, done, have_next;
    int64_t placed, failed;
    double mass, r_next;
} packed_rec;
#define STATE_MAGIC 0x534e4944u /* "DINS" */
#define STATE_VERSION 1u

static struct dem_inserts *ins_of(dem_ctx *ctx)
{
    if (!ctx->ins) ctx->ins = calloc(1, sizeof *ctx->ins);
    return ctx->ins;
}

dem_insert_spec dem_insert_spec_default(void)
{
    dem_insert_spec s;
    memset(&s, 0, sizeof s);
    s.region.type = "box";
    s.size.type = "constant";
    s.duration_s = INFINITY;
    s.max_attempts = 1000;
    return s;
}

int dem_insert_count(const dem_ctx *ctx) { return ctx->ins ? ctx->ins->n : 0; }

int dem_insert_get_mass_rate(const dem_ctx *ctx, int id, double *kg_s)
{
    if (!ctx->ins || id < 0 || id >= ctx->ins->n) return DEM_E_INPUT;
    *kg_s = ctx->ins->rec[id].spec.mass_rate_kg_s;
    return DEM_OK;
}

int dem_insert_set_mass_rate(dem_ctx *ctx, int id, double kg_s)
{
    if (!ctx->ins || id < 0 || id >= ctx->ins->n)
        return DEM_FAIL(ctx, DEM_E_INPUT, "inserter %d does not exist (%d defined)", id,
                        dem_insert_count(ctx));
    insert_rec *r = &ctx->ins->rec[id];
    if (ctx->initialised)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: its mass rate is set before dem_ctx_init", r->name);
    if (!(r->spec.mass_rate_kg_s > 0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: a count schedule has no mass rate to set", r->name);
    if (!(kg_s > 0) || !isfinite(kg_s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: mass_rate_kg_s = %g: must be > 0", r->name, kg_s);
    r->spec.mass_rate_kg_s = kg_s;
    return DEM_OK;
}

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

int dem_size_dist_get_range(dem_ctx *ctx, const dem_size_dist *d, double *r_min, double *r_max,
                            double *r_mean)
{
    const dem_size_type *st = dem_size_type_find(d->type);
    if (!st) {
        char known[128];
        list_names(size_names, known, sizeof known);
        return DEM_FAIL(ctx, DEM_E_INPUT, "size distribution '%s' unknown (known: %s)",
                        d->type ? d->type : "(null)", known);
    }
    dem_size_state s;
    memset(&s, 0, sizeof s);
    char err[256];
    if (st->init(&s, d, err, sizeof err)) return DEM_FAIL(ctx, DEM_E_INPUT, "%s", err);
    if (r_min) *r_min = s.r_min;
    if (r_max) *r_max = s.r_max;
    if (r_mean) *r_mean = s.mean_r;
    return DEM_OK;
}

int dem_insert_add(dem_ctx *ctx, const dem_insert_spec *sp, int *id)
{
    char nm[64];
    struct dem_inserts *I = ctx->ins;
    const int index = I ? I->n : 0;
    if (sp->name && *sp->name) snprintf(nm, sizeof nm, "%s", sp->name);
    else snprintf(nm, sizeof nm, "insert %d", index);
    if (ctx->initialised)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: inserters must be added before dem_ctx_init", nm);
    const dem_region_type *rt = dem_region_type_find(sp->region.type);
    if (!rt) {
        char known[128];
        list_names(region_names, known, sizeof known);
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: region type '%s' unknown (known: %s)", nm,
                        sp->region.type ? sp->region.type : "(null)", known);
    }
    const dem_size_type *st = dem_size_type_find(sp->size.type);
    if (!st) {
        char known[128];
        list_names(size_names, known, sizeof known);
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: size distribution '%s' unknown (known: %s)", nm,
                        sp->size.type ? sp->size.type : "(null)", known);
    }
    insert_rec r;
    memset(&r, 0, sizeof r);
    snprintf(r.name, sizeof r.name, "%s", nm);
    r.rt = rt;
    r.st = st;
    char err[256];
    r.geo.in = sp->region;
    r.geo.in.type = NULL;
    if (rt->init(&r.geo, &sp->region, err, sizeof err))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %s", nm, err);
    if (st->init(&r.size, &sp->size, err, sizeof err))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: size %s", nm, err);
    if (r.size.r_max > rt->max_radius(&r.geo))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: largest radius %g m does not fit in the %s "
                        "(at most %g m)", nm, r.size.r_max, rt->name, rt->max_radius(&r.geo));
    if (sp->material < 0 || sp->material >= ctx->nmat)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: material %d does not exist (%d defined)", nm,
                        sp->material, ctx->nmat);
    const int mass_sched = sp->mass_rate_kg_s != 0.0;
    if (mass_sched) {
        if (!(sp->mass_rate_kg_s > 0) || !isfinite(sp->mass_rate_kg_s))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: mass_rate_kg_s = %g: must be > 0", nm,
                            sp->mass_rate_kg_s);
        if (sp->count != 0 || sp->count_per_s != 0.0)
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: give either count (+ count_per_s) or "
                            "mass_rate_kg_s, not both", nm);
        if (!(sp->duration_s > 0))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: duration_s = %g: must be > 0", nm,
                            sp->duration_s);
    } else {
        if (sp->count <= 0)
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: count = %ld: must be > 0 (or give "
                            "mass_rate_kg_s)", nm, sp->count);
        if (!(sp->count_per_s >= 0) || !isfinite(sp->count_per_s))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: count_per_s = %g: must be >= 0 (0: all at "
                            "once)", nm, sp->count_per_s);
    }
    if (!(sp->start_s >= 0) || !isfinite(sp->start_s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: start_s = %g: must be >= 0", nm, sp->start_s);
    if (!finite3(sp->v_m_s) || !finite3(sp->w_rad_s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: velocity_m_s and spin_rad_s must be finite", nm);
    if (!(sp->v_spread_m_s >= 0) || !isfinite(sp->v_spread_m_s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: velocity_spread_m_s = %g: must be >= 0", nm,
                        sp->v_spread_m_s);
    if (sp->max_attempts < 1)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: max_attempts = %d: must be >= 1", nm,
                        sp->max_attempts);
    r.spec = *sp;
    r.spec.name = NULL;
    r.spec.region.type = NULL;
    r.spec.size.type = NULL;
    r.spec.size.radii_m = r.spec.size.mass_fraction = NULL;
    if (!(I = ins_of(ctx))) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", nm);
    if (I->n == I->cap) {
        int nc = I->cap ? 2 * I->cap : 4;
        insert_rec *p = realloc(I->rec, (size_t)nc * sizeof *p);
        if (!p) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", nm);
        I->rec = p;
        I->cap = nc;
    }
    I->rec[I->n] = r;
    if (id) *id = I->n;
    I->n++;
    return DEM_OK;
}

int dem_insert_get_stats(const dem_ctx *ctx, int id, dem_insert_stats *out)
{
    if (!ctx->ins || id < 0 || id >= ctx->ins->n) return DEM_E_INPUT;
    const insert_rec *r = &ctx->ins->rec[id];
    const dem_insert_spec *sp = &r->spec;
    memset(out, 0, sizeof *out);
    out->placed = r->placed;
    out->mass_kg = r->mass;
    out->failed = r->failed;
    out->done = r->done;
    const double el = ctx->t - sp->start_s;
    if (sp->mass_rate_kg_s > 0) {
        out->due_mass_kg = el < 0 ? 0.0 : sp->mass_rate_kg_s * fmin(el, sp->duration_s);
    } else if (sp->count_per_s > 0) {
        double d = el < 0 ? 0.0 : floor(el * sp->count_per_s + 1e-9) + 1.0;
        out->due = d > (double)sp->count ? sp->count : (long)d;
    } else {
        out->due = (el >= 0 && (r->done || r->placed)) ? sp->count : 0;
    }
    return DEM_OK;
}

long dem_insert_get_warnings(const dem_ctx *ctx)
{
    long w = 0;
    for (int i = 0; ctx->ins && i < ctx->ins->n; i++) w += ctx->ins->rec[i].failed;
    return w;
}

void dem_inserts_radius_range(const dem_ctx *ctx, double *r_min, double *r_max)
{
    double lo = INFINITY, hi = 0.0;
    for (int i = 0; ctx->ins && i < ctx->ins->n; i++) {
        lo = fmin(lo, ctx->ins->rec[i].size.r_min);
        hi = fmax(hi, ctx->ins->rec[i].size.r_max);
    }
    *r_min = lo;
    *r_max = hi;
}

void dem_inserts_materials(const dem_ctx *ctx, unsigned char used[DEM_MAX_MATERIALS])
{
    for (int i = 0; ctx->ins && i < ctx->ins->n; i++) {
        const int m = ctx->ins->rec[i].spec.material;
        if (m >= 0 && m < DEM_MAX_MATERIALS) used[m] = 1;
    }
}

void dem_inserts_free(dem_ctx *ctx)
{
    struct dem_inserts *I = ctx->ins;
    if (!I) return;
    free(I->rec);
    dem_insert_grid_free(&I->grid);
    free(I->obst.x), free(I->obst.y), free(I->obst.z), free(I->obst.r);
    free(I);
    ctx->ins = NULL;
}

/* ---- the placement grid (grid.c) ---- */

/* Grid over the region's box grown by the largest contact distance r_new + r_any, holding every
 * particle of the store inside it. */
/* What the overlap test sees: the store, or in a distributed run the obstacles. */
static dem_store *obstacles(dem_ctx *ctx) { return ctx->xp ? &ctx->ins->obst : &ctx->p; }

static int obst_reserve(dem_store *o, size_t n)
{
    if (n <= o->cap) return DEM_OK;
    size_t nc = o->cap ? 2 * o->cap : 1024;
    while (nc < n) nc *= 2;
    double **a[4] = {&o->x, &o->y, &o->z, &o->r};
    for (int k = 0; k < 4; k++) {
        double *p = realloc(*a[k], nc * sizeof *p);
        if (!p) return DEM_E_NOMEM;
        *a[k] = p;
    }
    o->cap = nc;
    return DEM_OK;
}

/* A distributed run: every rank's particles within reach of the region, the same set on every
 * rank (collective), so that every rank takes the decisions one process would take, draws the
 * same random numbers and issues the same ids; each then keeps what falls in its slab. */
static int gather_obstacles(dem_ctx *ctx, const double lo[3], const double hi[3], double reach,
                            size_t n_extra)
{
    dem_store *o = &ctx->ins->obst;
    double *buf = NULL;
    size_t n = 0;
    const double l[3] = {lo[0] - reach, lo[1] - reach, lo[2] - reach};
    const double h[3] = {hi[0] + reach, hi[1] + reach, hi[2] + reach};
    int rc = dem_xport_gather_box(ctx, l, h, &buf, &n);
    if (!rc) rc = obst_reserve(o, n + n_extra + 1);
    for (size_t k = 0; !rc && k < n; k++)
        o->x[k] = buf[4 * k], o->y[k] = buf[4 * k + 1], o->z[k] = buf[4 * k + 2],
        o->r[k] = buf[4 * k + 3];
    o->n = rc ? 0 : n;
    free(buf);
    return rc;
}

static int grid_build(dem_ctx *ctx, insert_rec *r, size_t n_extra)
{
    double rmin, rmax, lo[3], hi[3];
    dem_radius_range(ctx, &rmin, &rmax);
    r->rt->bbox(&r->geo, lo, hi);
    const double reach = r->size.r_max + fmax(rmax, r->size.r_max);
    if (ctx->xp) {
        const int rc = gather_obstacles(ctx, lo, hi, reach, n_extra);
        if (rc) return rc;
    }
    return dem_insert_grid_build(&ctx->ins->grid, obstacles(ctx), lo, hi, reach, n_extra);
}

/* ---- placing particles ---- */

static double next_radius(dem_ctx *ctx, insert_rec *r)
{
    if (!r->have_next) {
        r->r_next = r->st->sample(&r->size, ctx->rng);
        r->have_next = 1;
    }
    return r->r_next;
}

static double sphere_mass(double rho, double rad) { return rho * 4.0 / 3.0 * M_PI * rad * rad * rad; }

/* A particle placed in a distributed run: an obstacle on every rank, in the store of its slab's
 * rank only; its id is used up on every rank (the ids stay those of one process). */
static int place_distributed(dem_ctx *ctx, insert_rec *r, const dem_particle *p)
{
    dem_store *o = &ctx->ins->obst;
    dem_insert_grid *g = &ctx->ins->grid;
    if (obst_reserve(o, o->n + 1) || dem_insert_grid_reserve(g, o->n + 1))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory inserting particle %ld", r->name,
                        r->placed + 1);
    const size_t k = o->n++;
    o->x[k] = p->x_m[0], o->y[k] = p->x_m[1], o->z[k] = p->x_m[2], o->r[k] = p->radius_m;
    dem_insert_grid_add(g, o, k);
    if (dem_xport_owns(ctx, p->x_m[2])) {
        if (dem_store_append(ctx, p) < 0)
            return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory inserting particle %ld",
                            r->name, r->placed + 1);
    } else {
        ctx->next_id++;
    }
    r->placed++;
    r->mass += sphere_mass(r->rho, p->radius_m); /* the store's m, bit for bit */
    r->have_next = 0;
    return 1;
}

/* Try to place one particle (radius already drawn). 1 placed, 0 no room, <0 error. */
static int place_one(dem_ctx *ctx, insert_rec *r)
{
    dem_insert_grid *g = &ctx->ins->grid;
    const double rad = next_radius(ctx, r);
    for (int att = 0; att < r->spec.max_attempts; att++) {
        double x[3];
        r->rt->sample(&r->geo, rad, ctx->rng, x);
        if (dem_insert_grid_overlaps(g, obstacles(ctx), x, rad)) continue;
        if (dem_parts_overlap(ctx, x, rad)) continue;
        dem_particle p;
        memset(&p, 0, sizeof p);
        memcpy(p.x_m, x, sizeof p.x_m);
        const double s = r->spec.v_spread_m_s;
        for (int a = 0; a < 3; a++) {
            p.v_m_s[a] = r->spec.v_m_s[a];
            if (s > 0) p.v_m_s[a] += s * (2.0 * gsl_rng_uniform(ctx->rng) - 1.0);
            p.w_rad_s[a] = r->spec.w_rad_s[a];
        }
        p.radius_m = rad;
        p.material = r->spec.material;
        if (ctx->xp) return place_distributed(ctx, r, &p);
        long k = dem_store_append(ctx, &p);
        if (k < 0 || dem_insert_grid_reserve(g, (size_t)k + 1))
            return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory inserting particle %ld",
                            r->name, r->placed + 1);
        dem_insert_grid_add(g, &ctx->p, (size_t)k);
        r->placed++;
        r->mass += ctx->p.m[k];
        r->have_next = 0;
        return 1;
    }
    r->failed++;
    return 0;
}

/* How many particles are due (count schedules) or whether one more is (mass schedules). */
static long due_count(const dem_ctx *ctx, const insert_rec *r)
{
    const dem_insert_spec *sp = &r->spec;
    const double el = ctx->t - sp->start_s;
    /* half a step of slack: t is a sum of dt and may fall just short of start_s */
    if (el < -0.5 * ctx->dt) return 0;
    if (sp->count_per_s <= 0) return sp->count;
    double d = floor(fmax(el, 0.0) * sp->count_per_s + 1e-9) + 1.0;
    return d > (double)sp->count ? sp->count : (long)d;
}

static int cmp_desc(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

/* All at once: draw every radius first and place the largest first. Small spheres fill the
 * gaps left between large ones, while a large sphere drawn late finds no hole big enough:
 * largest-first lets a polydisperse fill reach a higher solid fraction within max_attempts.
 * A particle that finds no room is given up (counted in failed); the rest are still tried. */
static int place_all(dem_ctx *ctx, insert_rec *r)
{
    const long n = r->spec.count;
    double *radii = malloc((size_t)n * sizeof *radii);
    if (!radii) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", r->name);
    for (long i = 0; i < n; i++) radii[i] = r->st->sample(&r->size, ctx->rng);
    qsort(radii, (size_t)n, sizeof *radii, cmp_desc);
    int rc = grid_build(ctx, r, (size_t)n);
    if (rc) {
        free(radii);
        return DEM_FAIL(ctx, rc, "%s: out of memory", r->name);
    }
    for (long i = 0; i < n; i++) {
        r->r_next = radii[i];
        r->have_next = 1;
        if ((rc = place_one(ctx, r)) < 0) break;
        rc = 0;
    }
    r->have_next = 0;
    free(radii);
    return rc;
}

/* Insert what is due now. Rate schedules stop at the first particle that finds no room: a full
 * region is retried at the next step instead of burning max_attempts for every particle due. */
static int run_one(dem_ctx *ctx, insert_rec *r)
{
    const dem_insert_spec *sp = &r->spec;
    int rc, built = 0, added = 0;
    if (sp->mass_rate_kg_s > 0) {
        const double el = ctx->t - sp->start_s;
        if (el < -0.5 * ctx->dt) return DEM_OK;
        const double due = sp->mass_rate_kg_s * fmin(fmax(el, 0.0), sp->duration_s);
        /* a particle is due once the schedule has reached its half mass: delivered mass then
         * stays within half a particle of rate * time instead of lagging a whole one */
        for (;;) {
            const double m = sphere_mass(r->rho, next_radius(ctx, r));
            if (r->mass + 0.5 * m > due) break;
            if (!built) {
                if ((rc = grid_build(ctx, r, 16))) return DEM_FAIL(ctx, rc, "%s: out of memory",
                                                                     r->name);
                built = 1;
            }
            if ((rc = place_one(ctx, r)) < 0) return rc;
            if (rc == 0) break;
            added++;
        }
        if (el >= sp->duration_s) r->done = 1;
    } else if (sp->count_per_s <= 0) {
        if (due_count(ctx, r) == 0) return DEM_OK;
        if ((rc = place_all(ctx, r))) return rc;
        r->done = 1;
        added = r->placed > 0;
    } else {
        const long due = due_count(ctx, r);
        while (r->placed < due) {
            if (!built) {
                if ((rc = grid_build(ctx, r, (size_t)(due - r->placed))))
                    return DEM_FAIL(ctx, rc, "%s: out of memory", r->name);
                built = 1;
            }
            if ((rc = place_one(ctx, r)) < 0) return rc;
            if (rc == 0) break;
            added++;
        }
        if (r->placed >= sp->count) r->done = 1;
    }
    if (added) dem_nlist_invalidate(ctx);
    return DEM_OK;
}

int dem_inserts_init(dem_ctx *ctx)
{
    struct dem_inserts *I = ctx->ins;
    if (!I) return DEM_OK;
    for (int i = 0; i < I->n; i++) {
        insert_rec *r = &I->rec[i];
        const dem_insert_spec *sp = &r->spec;
        r->rho = ctx->mat[sp->material].rho;
        if (ctx->have_domain) {
            double lo[3], hi[3];
            r->rt->bbox(&r->geo, lo, hi);
            for (int a = 0; a < 3; a++)
                if (lo[a] < ctx->dom_lo[a] || hi[a] > ctx->dom_hi[a])
                    return DEM_FAIL(ctx, DEM_E_INPUT, "%s: the %s [%g, %g] m on axis %c lies "
                                    "outside the domain [%g, %g] m", r->name, r->rt->name, lo[a],
                                    hi[a], "xyz"[a], ctx->dom_lo[a], ctx->dom_hi[a]);
        }
        if (sp->mass_rate_kg_s <= 0 && sp->count_per_s <= 0) {
            /* can the region hold the count at all? */
            if (r->rt->dim == 3) {
                const double solid = (double)sp->count * 4.0 / 3.0 * M_PI * r->size.mean_r3;
                const double frac = solid / r->geo.measure;
                if (frac > 0.6)
                    return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %ld particles (solid volume %g m^3) "
                                    "cannot fit in the %s of %g m^3: solid fraction %.3g > 0.6 "
                                    "(random placement reaches ~0.35); enlarge the region or "
                                    "insert at a rate", r->name, sp->count, solid, r->rt->name,
                                    r->geo.measure, frac);
            } else {
                const double cover = (double)sp->count * M_PI * r->size.mean_r2;
                const double frac = cover / r->geo.measure;
                if (frac > 0.9)
                    return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %ld particles (cross-section %g m^2) "
                                    "cannot fit on the %s of %g m^2: covered fraction %.3g > 0.9",
                                    r->name, sp->count, cover, r->rt->name, r->geo.measure,
                                    frac);
            }
        }
    }
    /* Reserve the store once for what the all-at-once inserters will add (and a little for rate
     * inserters, so that the store exists even when the run starts empty). */
    size_t want = ctx->p.n + 64;
    for (int i = 0; i < I->n; i++)
        if (I->rec[i].spec.mass_rate_kg_s <= 0 && I->rec[i].spec.count_per_s <= 0)
            want += (size_t)I->rec[i].spec.count;
    if (dem_store_reserve(ctx, want))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory for %zu particles", want);
    /* all-at-once inserters due at t = 0 place their particles now, in inserter order */
    for (int i = 0; i < I->n; i++) {
        insert_rec *r = &I->rec[i];
        if (r->done) continue; /* restored from a restart */
        if (r->spec.mass_rate_kg_s <= 0 && r->spec.count_per_s <= 0 && r->spec.start_s <= 0) {
            int rc = run_one(ctx, r);
            if (rc) return rc;
        }
    }
    return DEM_OK;
}

int dem_inserts_step(dem_ctx *ctx)
{
    struct dem_inserts *I = ctx->ins;
    if (!I) return DEM_OK;
    for (int i = 0; i < I->n; i++) {
        insert_rec *r = &I->rec[i];
        if (r->done) continue;
        int rc = run_one(ctx, r);
        if (rc) return rc;
    }
    return DEM_OK;
}

/* ---- restart state ---- */

static int32_t region_index(const dem_region_type *t)
{
    for (int32_t i = 0; region_types[i]; i++)
        if (region_types[i] == t) return i;
    return -1;
}

static int32_t size_index(const dem_size_type *t)
{
    for (int32_t i = 0; size_types[i]; i++)
        if (size_types[i] == t) return i;
    return -1;
}

size_t dem_inserts_state_pack(const dem_ctx *ctx, void *buf, size_t cap)
{
    const int n = ctx->ins ? ctx->ins->n : 0;
    const size_t need = 3 * sizeof(uint32_t) + (size_t)n * sizeof(packed_rec);
    if (!buf || cap < need) return need;
    unsigned char *b = buf;
    const uint32_t head[3] = {STATE_MAGIC, STATE_VERSION, (uint32_t)n};
    memcpy(b, head, sizeof head);
    b += sizeof head;
    for (int i = 0; i < n; i++) {
        const insert_rec *r = &ctx->ins->rec[i];
        packed_rec p;
        memset(&p, 0, sizeof p);
        p.region = region_index(r->rt);
        p.size = size_index(r->st);
        p.done = r->done;
        p.have_next = r->have_next;
        p.placed = r->placed;
        p.failed = r->failed;
        p.mass = r->mass;
        p.r_next = r->r_next;
        memcpy(b, &p, sizeof p);
        b += sizeof p;
    }
    return need;
}

int dem_inserts_state_unpack(dem_ctx *ctx, const void *buf, size_t len)
{
    const int n = ctx->ins ? ctx->ins->n : 0;
    uint32_t head[3];
    if (!buf || len < sizeof head)
        return DEM_FAIL(ctx, DEM_E_INPUT, "inserter restart state: truncated (%zu bytes)", len);
    memcpy(head, buf, sizeof head);
    if (head[0] != STATE_MAGIC || head[1] != STATE_VERSION)
        return DEM_FAIL(ctx, DEM_E_INPUT, "inserter restart state: bad magic/version (%#x, %u)",
                        head[0], head[1]);
    if (head[2] != (uint32_t)n)
        return DEM_FAIL(ctx, DEM_E_INPUT, "inserter restart state holds %u inserters, the case "
                        "has %d", head[2], n);
    if (len < sizeof head + (size_t)n * sizeof(packed_rec))
        return DEM_FAIL(ctx, DEM_E_INPUT, "inserter restart state: truncated (%zu bytes)", len);
    const unsigned char *b = (const unsigned char *)buf + sizeof head;
    for (int i = 0; i < n; i++) {
        packed_rec p;
        memcpy(&p, b + (size_t)i * sizeof p, sizeof p);
        const insert_rec *r = &ctx->ins->rec[i];
        if (p.region != region_index(r->rt) || p.size != size_index(r->st))
            return DEM_FAIL(ctx, DEM_E_INPUT, "inserter restart state: inserter %d (%s) has "
                            "another region or size type in the case", i, r->name);
        if (p.placed < 0 || p.failed < 0 || !(p.mass >= 0) ||
            (p.have_next && !(p.r_next >= r->size.r_min && p.r_next <= r->size.r_max)))
            return DEM_FAIL(ctx, DEM_E_INPUT, "inserter restart state: inserter %d (%s): "
                            "placed %lld, mass %g kg, next radius %g m: inconsistent with the "
                            "case (radii [%g, %g] m)", i, r->name, (long long)p.placed, p.mass,
                            p.r_next, r->size.r_min, r->size.r_max);
    }
    for (int i = 0; i < n; i++) {
        packed_rec p;
        memcpy(&p, b + (size_t)i * sizeof p, sizeof p);
        insert_rec *r = &ctx->ins->rec[i];
        r->done = p.done;
        r->have_next = p.have_next;
        r->placed = (long)p.placed;
        r->failed = (long)p.failed;
        r->mass = p.mass;
        r->r_next = p.r_next;
    }
    return DEM_OK;
}
