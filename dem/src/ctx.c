/* dem_ctx: creation, settings, getters and the step loop (errors: err.c). */
#include <dem/ctx.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#include "contact/hertz_mindlin.h"
#include "dem_impl.h"

int dem_ctx_create(dem_ctx **out)
{
    *out = NULL;
    /* dReal may be float in other ODE builds; all our geometry must be double. */
    if (!dCheckConfiguration("ODE_double_precision")) return DEM_E_INTERNAL;
    dem_ctx *ctx = calloc(1, sizeof *ctx);
    if (!ctx) return DEM_E_NOMEM;
    ctx->g[2] = -DEM_GRAVITY_EARTH_M_S2;
    ctx->dt_fraction = 0.2;
    ctx->v_impact_max = 5.0;
    ctx->n_threads = 1;
    ctx->seed = 1;
    ctx->sort_every = 1;
    ctx->simd = dem_simd_best();
    ctx->next_id = 1;
    ctx->rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (!ctx->rng) {
        free(ctx);
        return DEM_E_NOMEM;
    }
    gsl_rng_set(ctx->rng, ctx->seed);
    *out = ctx;
    return DEM_OK;
}

static void tbuf_free(dem_tbuf *tb)
{
    for (int i = 0; i < tb->n; i++) free(tb->f[i]);
    free(tb->f);
    free(tb->dissip);
    free(tb->contacts);
    memset(tb, 0, sizeof *tb);
}

void dem_ctx_free(dem_ctx **pctx)
{
    if (!pctx || !*pctx) return;
    dem_ctx *ctx = *pctx;
    dem_parts_free(ctx);
    dem_inserts_free(ctx);
    dem_clumps_free(ctx);
    dem_xport_free(ctx);
    dem_nlist_free(&ctx->nl);
    tbuf_free(&ctx->tb);
    dem_store *s = &ctx->p;
    double **arrs[] = {&s->x, &s->y, &s->z, &s->vx, &s->vy, &s->vz, &s->wx, &s->wy, &s->wz,
                       &s->fx, &s->fy, &s->fz, &s->tx, &s->ty, &s->tz, &s->r, &s->m,
                       &s->inv_m, &s->inv_I, &s->x0, &s->y0, &s->z0, &s->mass};
    for (size_t i = 0; i < sizeof arrs / sizeof arrs[0]; i++) free(*arrs[i]);
    free(s->mat);
    free(s->id);
    free(s->clump);
    free(ctx->idx_of_id);
    gsl_rng_free(ctx->rng);
    free(ctx);
    *pctx = NULL;
}


static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

int dem_ctx_set_gravity(dem_ctx *ctx, const double g[3])
{
    if (!finite3(g)) return DEM_FAIL(ctx, DEM_E_INPUT, "gravity_m_s2: must be finite");
    memcpy(ctx->g, g, sizeof ctx->g);
    return DEM_OK;
}

int dem_ctx_get_gravity(const dem_ctx *ctx, double g[3])
{
    memcpy(g, ctx->g, sizeof ctx->g);
    return DEM_OK;
}

int dem_ctx_set_gravity_preset(dem_ctx *ctx, const char *name)
{
    static const struct { const char *name; double g; } presets[] = {
        {"earth", DEM_GRAVITY_EARTH_M_S2}, {"mars", DEM_GRAVITY_MARS_M_S2},
        {"moon", DEM_GRAVITY_MOON_M_S2}};
    for (size_t i = 0; i < 3; i++)
        if (!strcmp(name, presets[i].name)) {
            double g[3] = {0, 0, -presets[i].g};
            return dem_ctx_set_gravity(ctx, g);
        }
    return DEM_FAIL(ctx, DEM_E_INPUT, "gravity preset '%s' unknown (known: earth, mars, moon)",
                    name);
}

int dem_ctx_set_dt(dem_ctx *ctx, double dt)
{
    if (!(dt >= 0.0) || !isfinite(dt))
        return DEM_FAIL(ctx, DEM_E_INPUT, "dt_s = %g: must be >= 0 (0 = automatic)", dt);
    ctx->dt_user = dt;
    return DEM_OK;
}

int dem_ctx_set_dt_fraction(dem_ctx *ctx, double f)
{
    if (!(f > 0.0) || !isfinite(f))
        return DEM_FAIL(ctx, DEM_E_INPUT, "dt_fraction = %g: must be > 0", f);
    ctx->dt_fraction = f;
    return DEM_OK;
}

int dem_ctx_set_max_impact_speed(dem_ctx *ctx, double v)
{
    if (!(v > 0.0) || !isfinite(v))
        return DEM_FAIL(ctx, DEM_E_INPUT, "max_impact_speed_m_s = %g: must be > 0", v);
    ctx->v_impact_max = v;
    return DEM_OK;
}

int dem_ctx_set_skin(dem_ctx *ctx, double skin)
{
    if (!(skin >= 0.0) || !isfinite(skin))
        return DEM_FAIL(ctx, DEM_E_INPUT, "skin_m = %g: must be >= 0", skin);
    ctx->skin_user = skin;
    return DEM_OK;
}

int dem_ctx_set_radius_range(dem_ctx *ctx, double rmin, double rmax)
{
    if (!(rmin > 0.0) || !(rmax >= rmin) || !isfinite(rmax))
        return DEM_FAIL(ctx, DEM_E_INPUT, "radius range [%g, %g] m: need 0 < min <= max", rmin,
                        rmax);
    ctx->r_min_decl = rmin;
    ctx->r_max_decl = rmax;
    return DEM_OK;
}

/* Also between steps after dem_ctx_init: the pair loop's per-thread buffers grow at the next
 * step (force.c, ensure_tbuf), the part contacts' scratch at the next rebuild (until then
 * dem_parts_forces evaluates them on the threads it has scratch for). */
int dem_ctx_set_threads(dem_ctx *ctx, int n)
{
    if (n < 1 || n > 256) return DEM_FAIL(ctx, DEM_E_INPUT, "threads = %d: must be 1..256", n);
    ctx->n_threads = n;
    return DEM_OK;
}

static const char *const simd_names[] = {"scalar", "sse2", "avx2", "avx512"};

int dem_simd_best(void)
{
#if defined(__x86_64__) && !defined(DEM_NO_SIMD)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) return DEM_SIMD_AVX512;
    if (__builtin_cpu_supports("avx2")) return DEM_SIMD_AVX2;
    return DEM_SIMD_SSE2;
#else
    return DEM_SIMD_SCALAR;
#endif
}

int dem_ctx_set_simd(dem_ctx *ctx, const char *name)
{
    const int best = dem_simd_best();
    if (name && !strcmp(name, "auto")) return ctx->simd = best, DEM_OK;
    for (int k = 0; name && k < 4; k++)
        if (!strcmp(name, simd_names[k])) {
            if (k > best)
                return DEM_FAIL(ctx, DEM_E_INPUT, "simd '%s': this CPU (or build) runs at most "
                                "'%s'", name, simd_names[best]);
            ctx->simd = k;
            return DEM_OK;
        }
    return DEM_FAIL(ctx, DEM_E_INPUT, "simd '%s': expected auto, avx512, avx2, sse2 or scalar",
                    name ? name : "(null)");
}

const char *dem_ctx_get_simd(const dem_ctx *ctx) { return simd_names[ctx->simd]; }

int dem_ctx_set_seed(dem_ctx *ctx, unsigned long seed)
{
    ctx->seed = seed;
    gsl_rng_set(ctx->rng, seed);
    return DEM_OK;
}

int dem_ctx_set_domain(dem_ctx *ctx, const double lo[3], const double hi[3])
{
    if (!finite3(lo) || !finite3(hi) || !(lo[0] < hi[0] && lo[1] < hi[1] && lo[2] < hi[2]))
        return DEM_FAIL(ctx, DEM_E_INPUT, "domain: need finite lo < hi on every axis");
    memcpy(ctx->dom_lo, lo, sizeof ctx->dom_lo);
    memcpy(ctx->dom_hi, hi, sizeof ctx->dom_hi);
    ctx->have_domain = 1;
    return DEM_OK;
}

int dem_ctx_set_sort_every(dem_ctx *ctx, int n)
{
    if (n < 0) return DEM_FAIL(ctx, DEM_E_INPUT, "sort_every = %d: must be >= 0", n);
    ctx->sort_every = n;
    return DEM_OK;
}

double dem_ctx_get_time(const dem_ctx *ctx) { return ctx->t; }
double dem_ctx_get_dt(const dem_ctx *ctx) { return ctx->dt; }
double dem_ctx_get_rayleigh_dt(const dem_ctx *ctx) { return ctx->t_rayleigh; }
int64_t dem_ctx_get_step(const dem_ctx *ctx) { return ctx->step; }
long dem_ctx_get_rebuilds(const dem_ctx *ctx) { return ctx->rebuilds; }
long dem_ctx_get_contacts(const dem_ctx *ctx)
{
    double c = (double)ctx->contacts; /* a count below 2^53: exact as a double */
    dem_xport_sum(ctx, &c, 1);
    return (long)c;
}

long dem_ctx_get_lost(const dem_ctx *ctx, double *mass)
{
    double v[2] = {(double)ctx->lost, ctx->lost_mass};
    dem_xport_sum(ctx, v, 2);
    if (mass) *mass = v[1];
    return (long)v[0];
}

long dem_ctx_get_taken(const dem_ctx *ctx, double *mass)
{
    if (mass) *mass = ctx->taken_mass;
    return ctx->taken;
}

int dem_ctx_get_energy(const dem_ctx *ctx, dem_energy *e)
{
    const dem_store *s = &ctx->p;
    double k = 0, r = 0, u = 0;
    if (!dem_has_clumps(ctx)) {
        for (size_t i = 0; i < s->n; i++) {
            k += 0.5 * s->m[i] * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i]);
            r += 0.5 / s->inv_I[i] * (s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i]);
            u -= s->m[i] * (ctx->g[0] * s->x[i] + ctx->g[1] * s->y[i] + ctx->g[2] * s->z[i]);
        }
    } else {
        /* a clump's energy is its body's (translation + rotation about the principal axes),
         * not the sum over its members */
        for (size_t i = 0; i < s->n; i++) {
            if (s->clump[i] >= 0) continue;
            k += 0.5 * s->m[i] * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i]);
            r += 0.5 / s->inv_I[i] * (s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i]);
            u -= s->m[i] * (ctx->g[0] * s->x[i] + ctx->g[1] * s->y[i] + ctx->g[2] * s->z[i]);
        }
        double bk, br, bu, bp[3];
        dem_clumps_energy(ctx, &bk, &br, &bu, bp);
        k += bk;
        r += br;
        u += bu;
    }
    /* over the ranks of a distributed run: each books its own particles and its own pairs */
    double v[9] = {k, r, u, dem_elastic_energy(ctx), ctx->work_parts_in, ctx->work_contacts,
                   ctx->U0, ctx->lost_energy, ctx->dissipated};
    dem_xport_sum(ctx, v, 9);
    e->kinetic_J = v[0];
    e->rotational_J = v[1];
    e->potential_J = v[2];
    /* The contacts take energy from the bodies (minus the work of contact forces on the
     * particles, plus the work moving parts put in) and either store it elastically or lose
     * it: dissipated = W_parts_in - W_contacts - (U - U0). Exact to round-off with respect
     * to the integrator (integrate.c), unlike summing damping power per step, which is only
     * first order in dt (the force at t+dt meets the half-step velocity). */
    const double U = v[3];
    e->elastic_J = U;
    e->dissipated_J = v[4] - v[5] - (U - v[6]);
    e->removed_J = v[7];
    e->contact_loss_J = v[8];
    return DEM_OK;
}

int dem_ctx_get_energy_above_id(const dem_ctx *ctx, int64_t id_after, dem_energy *e)
{
    const dem_store *s = &ctx->p;
    const int cl = dem_has_clumps(ctx);
    double k = 0, r = 0, u = 0;
    for (size_t i = 0; i < s->n; i++) {
        if (s->id[i] <= id_after || (cl && s->clump[i] >= 0)) continue; /* bodies: below */
        k += 0.5 * s->m[i] * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i] + s->vz[i] * s->vz[i]);
        r += 0.5 / s->inv_I[i] * (s->wx[i] * s->wx[i] + s->wy[i] * s->wy[i] + s->wz[i] * s->wz[i]);
        u -= s->m[i] * (ctx->g[0] * s->x[i] + ctx->g[1] * s->y[i] + ctx->g[2] * s->z[i]);
    }
    if (cl) {
        double bk, br, bu;
        dem_clumps_energy_above(ctx, id_after, &bk, &br, &bu);
        k += bk;
        r += br;
        u += bu;
    }
    *e = (dem_energy){.kinetic_J = k, .rotational_J = r, .potential_J = u};
    return DEM_OK;
}

int dem_ctx_get_momentum(const dem_ctx *ctx, double p[3])
{
    const dem_store *s = &ctx->p;
    const int cl = dem_has_clumps(ctx);
    p[0] = p[1] = p[2] = 0;
    for (size_t i = 0; i < s->n; i++) {
        if (cl && s->clump[i] >= 0) continue; /* counted with its body */
        p[0] += s->m[i] * s->vx[i];
        p[1] += s->m[i] * s->vy[i];
        p[2] += s->m[i] * s->vz[i];
    }
    if (cl) {
        double k, r, u, bp[3];
        dem_clumps_energy(ctx, &k, &r, &u, bp);
        for (int a = 0; a < 3; a++) p[a] += bp[a];
    }
    dem_xport_sum(ctx, p, 3);
    return DEM_OK;
}

static int tbuf_init(dem_ctx *ctx)
{
    dem_tbuf *tb = &ctx->tb;
    if (ctx->n_threads <= 1) return DEM_OK;
    if (tb->n != ctx->n_threads) {
        tbuf_free(tb);
        tb->f = calloc((size_t)ctx->n_threads, sizeof *tb->f);
        tb->dissip = calloc((size_t)ctx->n_threads, sizeof *tb->dissip);
        tb->contacts = calloc((size_t)ctx->n_threads, sizeof *tb->contacts);
        if (!tb->f || !tb->dissip || !tb->contacts) return DEM_E_NOMEM;
        tb->n = ctx->n_threads;
    }
    return DEM_OK;
}

/* The step check of timestep.c takes a sphere's mass at the smallest radius; a clump member
 * carries only its share of the body mass (less than its sphere's where members overlap), so
 * its contacts are shorter: check >= 10 steps per Hertz contact with the members' own masses,
 * member on part of any material (m* = m, R* = r) and on a member of its own material
 * (m* = m/2, R* = r/2). */
static int clump_contact_time_check(dem_ctx *ctx)
{
    const struct dem_clumps *C = ctx->cl;
    for (int t = 0; t < C->ntypes; t++) {
        const dem_clump_type_rec *T = &C->types[t];
        for (int k = 0; k < T->n; k++)
            for (int b = 0; b < ctx->nmat; b++) {
                const dem_pair_rec *pp = dem_pair_of(ctx, T->material, b);
                if (!pp->set) continue;
                const double ms[2] = {T->m[k], 0.5 * T->m[k]}, rs[2] = {T->r[k], 0.5 * T->r[k]};
                for (int q = 0; q < (b == T->material ? 2 : 1); q++) {
                    const double tc = dem_pair_law(pp)->contact_time(pp, ms[q], rs[q],
                                                                     ctx->v_impact_max);
                    if (tc < 10.0 * ctx->dt)
                        return DEM_FAIL(ctx, DEM_E_UNSTABLE,
                                        "dt_s = %g gives %.1f steps per Hertz contact (t_c = %g "
                                        "s, member %d of clump type '%s' (mass share %g kg) %s "
                                        "'%s', impact %g m/s): need >= 10", ctx->dt,
                                        tc / ctx->dt, tc, k, T->name, T->m[k],
                                        q ? "on a member of" : "on a part of",
                                        ctx->mat[b].name, ctx->v_impact_max);
                }
            }
    }
    return DEM_OK;
}

int dem_ctx_init(dem_ctx *ctx)
{
    if (ctx->nmat == 0) return DEM_FAIL(ctx, DEM_E_INPUT, "no material defined");
    /* every pair a particle can take part in must be defined; part-part pairs never touch */
    unsigned char used[DEM_MAX_MATERIALS];
    /* clump inserters place their members below: their materials are particle materials
     * (and when nothing else is known yet, the only ones) */
    if (!dem_particle_materials(ctx, used) && dem_clump_type_count(ctx))
        memset(used, 0, sizeof used);
    dem_clumps_materials(ctx, used);
    for (int a = 0; a < ctx->nmat; a++)
        for (int b = 0; b < ctx->nmat; b++)
            if ((used[a] || used[b]) && !dem_pair_of(ctx, a, b)->set)
                return DEM_FAIL(ctx, DEM_E_INPUT,
                                "interaction of materials '%s' and '%s' is not defined",
                                ctx->mat[a].name, ctx->mat[b].name);
    int rc = dem_timestep_check(ctx);
    if (rc) return rc;
    if ((rc = tbuf_init(ctx))) return DEM_FAIL(ctx, rc, "out of memory for thread buffers");
    if ((rc = dem_parts_init(ctx))) return rc;
    long placed = dem_clumps_insert_init(ctx);
    if (placed < 0) return (int)placed;
    /* the clumps' materials are particle materials now: check the step with them */
    if ((placed > 0 || (ctx->cl && ctx->cl->nins)) && (rc = dem_timestep_check(ctx)))
        return rc;
    if (dem_clump_type_count(ctx) && (rc = clump_contact_time_check(ctx))) return rc;
    if ((rc = dem_inserts_init(ctx))) return rc;
    /* a distributed run: each rank keeps its slab's particles (transport.c) */
    if ((rc = dem_xport_init(ctx))) return rc;
    ctx->initialised = 1;
    dem_nlist_invalidate(ctx);
    if ((rc = dem_nlist_build(ctx, ctx->sort_every > 0))) return rc;
    if (dem_has_clumps(ctx)) dem_clumps_filter_list(ctx);
    if ((rc = dem_parts_rebuild(ctx))) return rc;
    /* forces at t so that the first half-kick of velocity Verlet has them */
    rc = dem_forces_pairs(ctx);
    if ((rc = dem_xport_sync(ctx, rc, NULL)) || (rc = dem_xport_reverse(ctx))) return rc;
    if ((rc = dem_parts_forces(ctx))) return rc;
    if (dem_has_clumps(ctx)) {
        dem_clumps_gather(ctx);
        dem_clumps_show_forces(ctx); /* the view shows member forces between steps */
    }
    /* energy reference: whatever the contacts hold at the start is not dissipation */
    ctx->work_contacts = ctx->work_parts_in = 0.0;
    ctx->U0 = dem_elastic_energy(ctx);
    return DEM_OK;
}

double dem_elastic_energy(const dem_ctx *ctx)
{
    const dem_store *s = &ctx->p;
    const dem_nlist *nl = &ctx->nl;
    double U = ctx->U_parts;
    for (size_t i = 0; i < nl->n_listed && i < s->n; i++)
        for (size_t e = nl->start[i]; e < nl->start[i + 1]; e++) {
            if (!nl->touch[e]) continue;
            const size_t j = (size_t)nl->j[e];
            const double dx = s->x[j] - s->x[i], dy = s->y[j] - s->y[i], dz = s->z[j] - s->z[i];
            const double d = s->r[i] + s->r[j] - sqrt(dx * dx + dy * dy + dz * dz);
            if (d <= -ctx->contact_reach) continue;
            U += dem_contact_energy(&ctx->pair[s->mat[i] * DEM_MAX_MATERIALS + s->mat[j]],
                                    s->r[i] * s->r[j] / (s->r[i] + s->r[j]), d,
                                    nl->hist + e * DEM_HIST);
        }
    return U;
}

static inline int outside(const dem_ctx *ctx, const dem_store *s, size_t k)
{
    return s->x[k] < ctx->dom_lo[0] || s->x[k] > ctx->dom_hi[0] || s->y[k] < ctx->dom_lo[1] ||
           s->y[k] > ctx->dom_hi[1] || s->z[k] < ctx->dom_lo[2] || s->z[k] > ctx->dom_hi[2];
}

/* Remove particles outside the domain box (swap-remove; forces a list rebuild). A clump with a
 * member outside leaves as a whole (dem_clumps_escape books its body's energy). */
static int remove_escaped(dem_ctx *ctx) /* 1 if some removed, -1 out of memory */
{
    if (!ctx->have_domain) return 0;
    dem_store *s = &ctx->p;
    const int cl = dem_has_clumps(ctx);
    long dead = 0;
    if (cl) {
        int any = 0;
        for (size_t k = 0; k < s->n && !any; k++) any = s->clump[k] >= 0 && outside(ctx, s, k);
        if (any) dead = dem_clumps_escape(ctx);
    }
    int removed = 0;
    for (size_t k = s->n; k-- > 0;) {
        int go;
        if (cl && s->clump[k] >= 0) go = dead && !ctx->cl->b[s->clump[k]].alive;
        else go = outside(ctx, s, k);
        if (!go) continue;
        if (!removed && dem_nlist_stash_history(ctx)) return -1;
        if (!cl || s->clump[k] < 0) {
            ctx->lost++;
            ctx->lost_mass += s->m[k];
            ctx->lost_energy += dem_store_energy(ctx, k);
        }
        dem_store_remove(ctx, k);
        removed = 1;
    }
    if (removed) dem_nlist_invalidate(ctx);
    return removed;
}

int dem_ctx_step(dem_ctx *ctx, long n_steps)
{
    if (!ctx->initialised) return DEM_FAIL(ctx, DEM_E_INPUT, "dem_ctx_step before dem_ctx_init");
    int fused = 0; /* this step's first half-kick and drift are made already */
    for (long s = 0; s < n_steps; s++) {
        int rc;
        int cl = dem_has_clumps(ctx);
        if (cl) dem_clumps_hide_forces(ctx);
        if (!fused) dem_integrate_first(ctx); /* else made by the last dem_integrate_second_first */
        if (cl && (rc = dem_clumps_first(ctx))) return rc;
        ctx->t += ctx->dt;
        ctx->step++;
        if ((rc = dem_inserts_step(ctx))) return rc;
        if (ctx->cl && ctx->cl->nins) {
            /* bodies inserted now are gathered and kicked with the others from here on */
            if ((rc = dem_clumps_insert_step(ctx))) return rc;
            cl = dem_has_clumps(ctx);
        }
        rc = remove_escaped(ctx) < 0 ? DEM_FAIL(ctx, DEM_E_NOMEM, "removing particles") : DEM_OK;
        int rebuild = dem_nlist_needs_rebuild(ctx, dem_parts_max_disp(ctx));
        /* a distributed run: one rank's failure stops all, one rank's rebuild is everyone's */
        if ((rc = dem_xport_sync(ctx, rc, &rebuild))) return rc;
        if (rebuild) {
            int resort = ctx->sort_every > 0 && (ctx->rebuilds % ctx->sort_every) == 0;
            if ((rc = dem_nlist_build(ctx, resort))) return rc;
            if (cl) dem_clumps_filter_list(ctx);
            if ((rc = dem_parts_rebuild(ctx))) return rc;
        } else if ((rc = dem_xport_forward(ctx))) {
            return rc;
        }
        rc = dem_forces_pairs(ctx);
        if ((rc = dem_xport_sync(ctx, rc, NULL)) || (rc = dem_xport_reverse(ctx))) return rc;
        if ((rc = dem_parts_forces(ctx))) return rc;
        if (cl) dem_clumps_gather(ctx);
        /* both half-kicks in one pass, unless the clumps' work comes between them */
        fused = !cl && s + 1 < n_steps;
        if (fused) dem_integrate_second_first(ctx);
        else dem_integrate_second(ctx);
        if (cl) dem_clumps_second(ctx);
    }
    return DEM_OK;
}
