/* Particle-particle forces over the half neighbour list.
 *
 * The loop runs in two passes over chunks of the list. Pass 1 tests every listed pair for
 * overlap and compacts the pairs in contact into a small stack array without a branch on the
 * outcome (in a settled bed about half the listed pairs touch, so a branch per pair would be
 * mispredicted about every other time). Pass 2 evaluates the contact law on the compacted
 * pairs only: straight-line work that the CPU can overlap from one contact to the next.
 *
 * Material-pair constants (dem_contact_coef) are derived once per call for the nmat^2 pairs, so
 * a contact pays no square root of a material constant. Each pair has its contact law
 * (contact/law.h); the Hertz–Mindlin law is evaluated inline here, in SSE2 lanes when every
 * pair uses it with the cdt rolling model or none, and any other law or rolling model through its
 * table. A law that acts
 * beyond touching (a reach > 0, e.g. an adhesive neck) widens the overlap test of pass 1.
 *
 * Threads: thread t owns a static block [b_t, b_{t+1}) of i, chosen so that each block holds
 * an equal share of the work (listed pairs, contacts, part candidates: own_blocks), fixed
 * between rebuilds and used by the part contacts too (the kicks, integrate.c, split by
 * count). Since the list is a half list (j > i), thread t writes forces only to particles
 * >= b_t. Those inside its own block go straight into the store
 * (no other thread writes there); those beyond it (j >= b_{t+1}, the "spill") go into the
 * thread's buffer, of which only the touched range is zeroed. After a barrier every thread adds
 * the spills of lower threads to its own block, in thread order. The result is bit-identical
 * run to run for a given thread count (docs/style.md §6: no atomic adds on doubles). */
#include <math.h>
#include <string.h>

#include <omp.h>

#include "contact/hertz_mindlin.h"
#include "dem_impl.h"

/* Pairs per chunk of pass 1 (stack arrays; a row longer than this is split). */
#define CHUNK 128

typedef struct {
    double dx[CHUNK], dy[CHUNK], dz[CHUNK], d2[CHUNK];
    int32_t i[CHUNK], j[CHUNK];
    size_t e[CHUNK];
} contact_chunk;

/* What one thread's block needs: the store and list (read), constants, and where to write. */
typedef struct {
    const dem_store *s;
    dem_nlist *nl;
    const dem_contact_coef *coef; /* [nmat * nmat] */
    int nmat;
    int lanes;      /* every pair is Hertz–Mindlin with cdt or no rolling: the SIMD kernels */
    int simd;       /* the kernel's instruction set (DEM_SIMD_*, dem_ctx_set_simd) */
    double reach;   /* largest reach of the pairs' laws [m] (0: overlap only) */
    const dem_contact_coef *cf_one; /* the material pair of every contact, or NULL (mixed) */
    double dt;
    size_t own_hi;  /* particles < own_hi are written into the store, the rest into spill */
    double *spill;  /* 6 per particle (fx fy fz tx ty tz), valid on [own_hi, spill_hi) */
    size_t spill_hi;
} block_ctx;

/* Add force F and torque T to particle k: in the store if it is owned, else into the spill. */
static inline void add_ft(const block_ctx *b, double *restrict fx, double *restrict fy,
                          double *restrict fz, double *restrict tx, double *restrict ty,
                          double *restrict tz, size_t k, double sf, const double F[3],
                          const double T[3])
{
    if (k < b->own_hi) {
        fx[k] += sf * F[0];
        fy[k] += sf * F[1];
        fz[k] += sf * F[2];
        tx[k] += T[0];
        ty[k] += T[1];
        tz[k] += T[2];
    } else {
        double *q = b->spill + 6 * (k - b->own_hi);
        q[0] += sf * F[0];
        q[1] += sf * F[1];
        q[2] += sf * F[2];
        q[3] += T[0];
        q[4] += T[1];
        q[5] += T[2];
    }
}

/* Contacts of pass 2: evaluate the law for the compacted pairs [k0, m) of chunk c. */
static double eval_scalar(const block_ctx *b, const contact_chunk *restrict c, int k0, int m)
{
    const dem_store *s = b->s;
    const double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    const double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict r = s->r, *restrict inv_m = s->inv_m;
    const int *restrict mat = s->mat;
    double *fx = s->fx, *fy = s->fy, *fz = s->fz, *tx = s->tx, *ty = s->ty, *tz = s->tz;
    double *restrict hist = b->nl->hist;
    unsigned char *restrict touch = b->nl->touch;
    const double dt = b->dt;
    double diss = 0.0;
    for (int k = k0; k < m; k++) {
        const size_t i = (size_t)c->i[k], j = (size_t)c->j[k], e = c->e[k];
        const double ri = r[i], rj = r[j], rs = ri + rj;
        const double d = sqrt(c->d2[k]), inv_d = 1.0 / d;
        dem_cgeom g;
        g.n[0] = c->dx[k] * inv_d;
        g.n[1] = c->dy[k] * inv_d;
        g.n[2] = c->dz[k] * inv_d;
        g.delta = rs - d;
        /* R* = ri rj / (ri + rj) and m* = 1 / (1/mi + 1/mj) with one division */
        const double sim = inv_m[i] + inv_m[j], q = 1.0 / (rs * sim);
        g.R_star = ri * rj * sim * q;
        g.m_star = rs * q;
        g.li = ri - 0.5 * g.delta;
        g.lj = rj - 0.5 * g.delta;
        g.Ri = ri;
        g.Rj = rj;
        const dem_contact_coef *cf = b->coef + mat[i] * b->nmat + mat[j];
        g.I_roll = 0.0;
        if (cf->hm.roll && cf->hm.roll->inertia) {
            const double *restrict m_ = s->m, *restrict inv_I = s->inv_I;
            double Ii = 1.0 / inv_I[i] + m_[i] * ri * ri, Ij = 1.0 / inv_I[j] + m_[j] * rj * rj;
            g.I_roll = Ii * Ij / (Ii + Ij);
        }
        /* contact-point velocities: v + w x (lever), lever +li n for i, -lj n for j */
        const double n0 = g.n[0], n1 = g.n[1], n2 = g.n[2];
        const double wi0 = wx[i], wi1 = wy[i], wi2 = wz[i];
        const double wj0 = wx[j], wj1 = wy[j], wj2 = wz[j];
        const double li = g.li, lj = g.lj;
        g.vrel[0] = vx[i] - vx[j] + li * (wi1 * n2 - wi2 * n1) + lj * (wj1 * n2 - wj2 * n1);
        g.vrel[1] = vy[i] - vy[j] + li * (wi2 * n0 - wi0 * n2) + lj * (wj2 * n0 - wj0 * n2);
        g.vrel[2] = vz[i] - vz[j] + li * (wi0 * n1 - wi1 * n0) + lj * (wj0 * n1 - wj1 * n0);
        g.wrel[0] = wi0 - wj0;
        g.wrel[1] = wi1 - wj1;
        g.wrel[2] = wi2 - wj2;
        dem_cforce o;
        touch[e] = 1;
        if (cf->law == &dem_contact_law_hertz_mindlin && g.delta >= 0.0)
            dem_hm_eval_coef(&cf->hm, &g, hist + e * DEM_HIST, dt, &o);
        else
            cf->law->eval(cf, &g, hist + e * DEM_HIST, dt, &o);
        diss += o.Pdiss * dt;
        add_ft(b, fx, fy, fz, tx, ty, tz, i, 1.0, o.F, o.Ti);
        add_ft(b, fx, fy, fz, tx, ty, tz, j, -1.0, o.F, o.Tj);
    }
    return diss;
}

#if defined(__x86_64__) && !defined(DEM_NO_SIMD)
/* The same contacts W at a time in SIMD lanes (force_lanes.h): SSE2 (part of the x86-64
 * baseline), AVX2 and AVX-512F (compiled for their sets by target attributes, used where the
 * CPU has them: dem_ctx_set_simd). Used when every pair has the Hertz–Mindlin law with cdt or no
 * rolling (block_ctx.lanes). */
#include <immintrin.h>

#define W 2
#define SFX sse2
#define TGT
#define VT __m128d
#define MT __m128d
#define VSET1 _mm_set1_pd
#define VZERO _mm_setzero_pd
#define VSETR(...) _mm_setr_pd(__VA_ARGS__)
#define VLOADU _mm_loadu_pd
#define VSTOREU _mm_storeu_pd
#define VADD _mm_add_pd
#define VSUB _mm_sub_pd
#define VMUL _mm_mul_pd
#define VDIV _mm_div_pd
#define VSQRT _mm_sqrt_pd
#define VNEG(a) _mm_xor_pd((a), _mm_set1_pd(-0.0))
#define VLT _mm_cmplt_pd
#define VGT _mm_cmpgt_pd
#define VNEQ _mm_cmpneq_pd
#define VSEL(m, a, b) _mm_or_pd(_mm_and_pd((m), (a)), _mm_andnot_pd((m), (b)))
#define MAND _mm_and_pd
#define MANDNOT _mm_andnot_pd
#define MANY _mm_movemask_pd
#define MBITS(k) _mm_castsi128_pd(_mm_set_epi64x((k) & 2 ? -1 : 0, (k) & 1 ? -1 : 0))
#define LANES(X, a, b) X(0, a, b), X(1, a, b)
#include "force_lanes.h"

#define W 4
#define SFX avx2
#define TGT __attribute__((target("avx2")))
#define VT __m256d
#define MT __m256d
#define VSET1 _mm256_set1_pd
#define VZERO _mm256_setzero_pd
#define VSETR(...) _mm256_setr_pd(__VA_ARGS__)
#define VLOADU _mm256_loadu_pd
#define VSTOREU _mm256_storeu_pd
#define VADD _mm256_add_pd
#define VSUB _mm256_sub_pd
#define VMUL _mm256_mul_pd
#define VDIV _mm256_div_pd
#define VSQRT _mm256_sqrt_pd
#define VNEG(a) _mm256_xor_pd((a), _mm256_set1_pd(-0.0))
/* the predicates of SSE2's cmplt, cmpgt and cmpneq */
#define VLT(a, b) _mm256_cmp_pd((a), (b), _CMP_LT_OS)
#define VGT(a, b) _mm256_cmp_pd((a), (b), _CMP_GT_OS)
#define VNEQ(a, b) _mm256_cmp_pd((a), (b), _CMP_NEQ_UQ)
#define VSEL(m, a, b) _mm256_blendv_pd((b), (a), (m))
#define MAND _mm256_and_pd
#define MANDNOT _mm256_andnot_pd
#define MANY _mm256_movemask_pd
#define MBITS(k)                                                                                  \
    _mm256_castsi256_pd(_mm256_setr_epi64x((k) & 1 ? -1 : 0, (k) & 2 ? -1 : 0, (k) & 4 ? -1 : 0, \
                                           (k) & 8 ? -1 : 0))
#define LANES(X, a, b) X(0, a, b), X(1, a, b), X(2, a, b), X(3, a, b)
#include "force_lanes.h"

#define W 8
#define SFX avx512
#define TGT __attribute__((target("avx512f")))
#define VT __m512d
#define MT __mmask8
#define VSET1 _mm512_set1_pd
#define VZERO _mm512_setzero_pd
#define VSETR(...) _mm512_setr_pd(__VA_ARGS__)
#define VLOADU _mm512_loadu_pd
#define VSTOREU _mm512_storeu_pd
#define VADD _mm512_add_pd
#define VSUB _mm512_sub_pd
#define VMUL _mm512_mul_pd
#define VDIV _mm512_div_pd
#define VSQRT _mm512_sqrt_pd
/* AVX-512F has no _mm512_xor_pd (that is AVX512DQ): the sign flip on the integer view */
#define VNEG(a)                                                                                   \
    _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(a),                                  \
                                         _mm512_set1_epi64((long long)0x8000000000000000ull)))
#define VLT(a, b) _mm512_cmp_pd_mask((a), (b), _CMP_LT_OS)
#define VGT(a, b) _mm512_cmp_pd_mask((a), (b), _CMP_GT_OS)
#define VNEQ(a, b) _mm512_cmp_pd_mask((a), (b), _CMP_NEQ_UQ)
#define VSEL(m, a, b) _mm512_mask_blend_pd((m), (b), (a))
#define MAND(a, b) ((__mmask8)((a) & (b)))
#define MANDNOT(a, b) ((__mmask8)(~(a) & (b)))
#define MANY(m) ((m) != 0)
#define MBITS(k) ((__mmask8)(k))
#define LANES(X, a, b)                                                                            \
    X(0, a, b), X(1, a, b), X(2, a, b), X(3, a, b), X(4, a, b), X(5, a, b), X(6, a, b), X(7, a, b)
#include "force_lanes.h"
#endif

static double eval_chunk(const block_ctx *b, const contact_chunk *restrict c, int m)
{
#if defined(__x86_64__) && !defined(DEM_NO_SIMD)
    if (b->lanes) {
        const int one = b->cf_one != NULL;
        switch (b->simd) {
        case DEM_SIMD_AVX512: return one ? eval_lanes_one_avx512(b, c, m) : eval_lanes_avx512(b, c, m);
        case DEM_SIMD_AVX2: return one ? eval_lanes_one_avx2(b, c, m) : eval_lanes_avx2(b, c, m);
        case DEM_SIMD_SSE2: return one ? eval_lanes_one_sse2(b, c, m) : eval_lanes_sse2(b, c, m);
        default: break;
        }
    }
#endif
    return eval_scalar(b, c, 0, m);
}

/* One block of i: [i0, i1). Returns the dissipated energy of the block over dt. */
static double pair_block(const block_ctx *b, size_t i0, size_t i1, long *ncont)
{
    const dem_store *s = b->s;
    dem_nlist *nl = b->nl;
    const double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    const double *restrict r = s->r;
    const double reach = b->reach;
    const size_t *restrict start = nl->start;
    const int32_t *restrict jl = nl->j;
    unsigned char *restrict touch = nl->touch;
    contact_chunk c;
    double diss = 0.0;
    long nc = 0;
    int m = 0;
    for (size_t i = i0; i < i1; i++) {
        const double xi = x[i], yi = y[i], zi = z[i], ri = r[i];
        for (size_t e = start[i]; e < start[i + 1]; e++) {
            const size_t j = (size_t)jl[e];
            const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
            const double rs = ri + r[j] + reach; /* reach = 0: exactly ri + rj */
            const double d2 = dx * dx + dy * dy + dz * dz;
            const int in = d2 < rs * rs;
            /* written always, kept only when in contact (m advances by `in`) */
            c.dx[m] = dx;
            c.dy[m] = dy;
            c.dz[m] = dz;
            c.d2[m] = d2;
            c.i[m] = (int32_t)i;
            c.j[m] = (int32_t)j;
            c.e[m] = e;
            m += in;
            /* separated since the last step: history ends. One test of touch > in (true only
             * for touch = 1, in = 0) rather than a mispredictable branch on `in`. */
            if (touch[e] > in) {
                memset(nl->hist + e * DEM_HIST, 0, DEM_HIST * sizeof *nl->hist);
                touch[e] = 0;
            }
            if (m == CHUNK) {
                diss += eval_chunk(b, &c, m);
                nc += m;
                m = 0;
            }
        }
    }
    diss += eval_chunk(b, &c, m);
    nc += m;
    *ncont = nc;
    return diss;
}

/* The material pair of every contact among particles [i0, i1) if they all have one material,
 * else NULL. A pass over the materials per call (an OR of differences, no branch): the pair
 * loop then broadcasts that pair's constants (eval_sse2_one). Kept out of the list state, so
 * that no path which changes particles (insertion, removal, a restart) can leave it stale. */
static const dem_contact_coef *one_pair(const block_ctx *b, size_t i0, size_t i1)
{
    const int *restrict mat = b->s->mat;
    if (i1 <= i0) return NULL;
    const int m0 = mat[i0];
    int d = 0;
    for (size_t i = i0 + 1; i < i1; i++) d |= mat[i] ^ m0;
    return d || m0 < 0 || m0 >= b->nmat ? NULL : b->coef + m0 * b->nmat + m0;
}

/* Spill buffers of nt threads for the store's n particles. dem_ctx_init sizes the per-thread
 * arrays for the thread count of then; dem_ctx_set_threads may raise it afterwards, so they
 * grow here (new threads' buffers are NULL with cap 0 until the loop below gives them all
 * the same capacity). A failure leaves a consistent state (tb->n counts every pointer). */
static int ensure_tbuf(dem_ctx *ctx, int nt)
{
    dem_tbuf *tb = &ctx->tb;
    size_t n = ctx->p.n + ctx->ng; /* a thread's spill may reach into the ghosts */
    if (tb->n < nt) {
        double **f = realloc(tb->f, (size_t)nt * sizeof *f);
        if (!f) return DEM_E_NOMEM;
        tb->f = f;
        double *d = realloc(tb->dissip, (size_t)nt * sizeof *d);
        if (!d) return DEM_E_NOMEM;
        tb->dissip = d;
        long *c = realloc(tb->contacts, (size_t)nt * sizeof *c);
        if (!c) return DEM_E_NOMEM;
        tb->contacts = c;
        for (int t = tb->n; t < nt; t++) f[t] = NULL;
        tb->n = nt;
        tb->cap = 0; /* every buffer is (re)allocated to one capacity below */
    }
    if (n <= tb->cap) return DEM_OK;
    size_t nc = tb->cap ? tb->cap : 1024;
    while (nc < n) nc *= 2;
    for (int t = 0; t < tb->n; t++) {
        double *p = realloc(tb->f[t], 6 * nc * sizeof *p);
        if (!p) return DEM_E_NOMEM;
        tb->f[t] = p;
    }
    tb->cap = nc;
    return DEM_OK;
}

/* Largest j listed under the particles [i0, i1) (+1), i.e. the end of the range they touch. */
static size_t touched_hi(const dem_nlist *nl, size_t i0, size_t i1)
{
    size_t hi = i1;
    for (size_t e = nl->start[i0]; e < nl->start[i1]; e++)
        if ((size_t)nl->j[e] + 1 > hi) hi = (size_t)nl->j[e] + 1;
    return hi;
}

/* Cost model of the thread blocks, in units of one listed pair's overlap test (pass 1 of
 * pair_block): a pair in contact adds the law (pass 2), about 8.5 of those; a part-contact
 * candidate costs about 18 (geometry, load triangle, the law, outputs); a particle about 1
 * (zeroing its force, the spill sums). Measured with perf on the boot-fill bench, 1 thread
 * (bench/README.md). Only the balance depends on these, never the results' determinism. */
#define W_CONTACT 8.5
#define W_CAND 18.0
#define W_PART 1.0

/* Work of particle i: its listed pairs, those of them overlapping now, its part candidates
 * (ci: candidates' particle indices, sorted, *e the first one not below i). */
static double work_of(const dem_ctx *ctx, size_t i, const int32_t *ci, size_t nci, size_t *e)
{
    const dem_store *s = &ctx->p;
    const dem_nlist *nl = &ctx->nl;
    const double xi = s->x[i], yi = s->y[i], zi = s->z[i], ri = s->r[i];
    size_t in = 0;
    for (size_t q = nl->start[i]; q < nl->start[i + 1]; q++) {
        const size_t j = (size_t)nl->j[q];
        const double dx = s->x[j] - xi, dy = s->y[j] - yi, dz = s->z[j] - zi, rs = ri + s->r[j];
        in += dx * dx + dy * dy + dz * dz < rs * rs;
    }
    size_t nc = 0;
    while (*e < nci && (size_t)ci[*e] == i) {
        nc++;
        (*e)++;
    }
    return (double)(nl->start[i + 1] - nl->start[i]) + W_CONTACT * (double)in +
           W_CAND * (double)nc + W_PART;
}

void dem_forces_costs(const dem_ctx *ctx, double *cost)
{
    const size_t n = ctx->p.n;
    if (ctx->nl.n_listed != n) { /* no list to count from: one each */
        for (size_t i = 0; i < n; i++) cost[i] = W_PART;
        return;
    }
    size_t nci, e = 0;
    const int32_t *ci = dem_parts_cand_index(ctx, &nci);
    for (size_t i = 0; i < n; i++) cost[i] = work_of(ctx, i, ci, nci, &e);
}

/* Cut [0, n) into nt blocks of equal work (work_of): block t starts at the first particle
 * where the work below reaches t/nt of the total. The cuts depend only on the state, so they
 * are the same in every run with this thread count; they hold until the next list or
 * candidate rebuild (which reset dem_nlist.own_nt). Three passes over the list per rebuild. */
static void own_blocks(dem_ctx *ctx, int nt)
{
    dem_nlist *nl = &ctx->nl;
    const size_t n = ctx->p.n;
    size_t nci, e = 0;
    const int32_t *ci = dem_parts_cand_index(ctx, &nci);
    double total = 0.0;
    for (size_t i = 0; i < n; i++) total += work_of(ctx, i, ci, nci, &e);
    nl->own[0] = 0;
    int t = 1;
    double acc = 0.0;
    e = 0;
    for (size_t i = 0; i < n && t < nt; i++) {
        while (t < nt && acc >= total * t / nt) nl->own[t++] = i;
        acc += work_of(ctx, i, ci, nci, &e);
    }
    while (t < nt) nl->own[t++] = n;
    nl->own[nt] = n;
    /* the spill range of each block: a scan of its list, so once per cut, not every step */
    for (t = 0; t < nt; t++) nl->own_touch[t] = touched_hi(nl, nl->own[t], nl->own[t + 1]);
    nl->own_nt = nt;
    nl->own_n = n;
}

/* Add a thread's spill buffer fq (which starts at particle base) to particles [a0, a1). */
static inline void add_spill(dem_store *s, const double *fq, size_t base, size_t a0, size_t a1)
{
    for (size_t i = a0; i < a1; i++) {
        const double *p = fq + 6 * (i - base);
        s->fx[i] += p[0];
        s->fy[i] += p[1];
        s->fz[i] += p[2];
        s->tx[i] += p[3];
        s->ty[i] += p[4];
        s->tz[i] += p[5];
    }
}

/* The ghosts' forces from the threads' spills (no block owns the ghosts): zeroed, then every
 * thread's share added in thread order. */
static void ghost_spills(dem_ctx *ctx, const size_t *bounds, const size_t *spill_hi, int nt)
{
    dem_store *s = &ctx->p;
    const size_t n = s->n, ntot = n + ctx->ng;
    memset(s->fx + n, 0, ctx->ng * sizeof *s->fx);
    memset(s->fy + n, 0, ctx->ng * sizeof *s->fy);
    memset(s->fz + n, 0, ctx->ng * sizeof *s->fz);
    memset(s->tx + n, 0, ctx->ng * sizeof *s->tx);
    memset(s->ty + n, 0, ctx->ng * sizeof *s->ty);
    memset(s->tz + n, 0, ctx->ng * sizeof *s->tz);
    for (int q = 0; q < nt; q++)
        add_spill(s, ctx->tb.f[q], bounds[q + 1], bounds[q + 1] > n ? bounds[q + 1] : n,
                  spill_hi[q] < ntot ? spill_hi[q] : ntot);
}

int dem_forces_pairs(dem_ctx *ctx)
{
#ifdef DEM_PHASE_TIMERS
    double ph_f0 = dem_ph_now();
    if (ctx->tb.ph_mark > 0) ctx->tb.ph[0][DEM_PH_GAP_B] += ph_f0 - ctx->tb.ph_mark;
#endif
    dem_store *s = &ctx->p;
    const size_t n = s->n;
    if (ctx->nl.n_listed != n)
        return DEM_FAIL(ctx, DEM_E_INTERNAL, "neighbour list covers %zu of %zu particles",
                        ctx->nl.n_listed, n);
    if (n == 0) { /* an empty run: the store may not even be allocated yet */
        ctx->contacts = 0;
        return DEM_OK;
    }
    const int nmat = ctx->nmat;
    dem_contact_coef coef[DEM_MAX_MATERIALS * DEM_MAX_MATERIALS];
    int lanes = ctx->contact_reach == 0.0;
    for (int a = 0; a < nmat; a++)
        for (int q = 0; q < nmat; q++) {
            dem_contact_coef *c = &coef[a * nmat + q];
            dem_contact_coef_of(dem_pair_of(ctx, a, q), c);
            /* the SSE2 kernel carries Hertz–Mindlin with the cdt rolling model or none */
            lanes &= c->law == &dem_contact_law_hertz_mindlin &&
                     (!c->hm.roll || c->hm.roll == &dem_rolling_cdt);
        }
    /* the ghosts of a distributed run (transport.c) take forces too: sent back to their owners */
    const size_t ntot = n + ctx->ng;
    block_ctx base = {.s = s, .nl = &ctx->nl, .coef = coef, .nmat = nmat, .lanes = lanes,
                      .simd = ctx->simd,
                      .reach = ctx->contact_reach, .dt = ctx->dt, .own_hi = ntot, .spill = NULL,
                      .spill_hi = ntot, .cf_one = NULL};
    const int nt = ctx->n_threads > 256 ? 256 : ctx->n_threads;
    if (nt <= 1 || n < 256) {
        memset(s->fx, 0, ntot * sizeof *s->fx);
        memset(s->fy, 0, ntot * sizeof *s->fy);
        memset(s->fz, 0, ntot * sizeof *s->fz);
        memset(s->tx, 0, ntot * sizeof *s->tx);
        memset(s->ty, 0, ntot * sizeof *s->ty);
        memset(s->tz, 0, ntot * sizeof *s->tz);
        long nc;
        base.cf_one = one_pair(&base, 0, n);
        ctx->dissipated += pair_block(&base, 0, n, &nc);
        ctx->contacts = nc;
#ifdef DEM_PHASE_TIMERS
        {
            dem_tbuf *tb = &ctx->tb;
            const double ph_after = dem_ph_now();
            tb->ph[0][DEM_PH_PAIR] += ph_after - ph_f0;
            tb->ph[0][DEM_PH_FWALL] += ph_after - ph_f0;
            tb->ph_mark = ph_after;
            if (++tb->ph_calls % DEM_PH_EVERY == 0)
                dem_ph_print((const double(*)[DEM_PH_N])tb->ph, 1, tb->ph_calls);
        }
#endif
        return DEM_OK;
    }
    if (ensure_tbuf(ctx, nt))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "thread force buffers (%d threads, %zu particles)", nt,
                        n);
    dem_tbuf *tb = &ctx->tb;
    if (ctx->nl.own_nt != nt || ctx->nl.own_n != n) own_blocks(ctx, nt);
    const size_t *bounds = ctx->nl.own;
    /* The part contacts run in this region too, each thread for the particles of its block
     * (their forces go straight into the store), so that one cut balances both and each
     * particle's force is summed by one thread: own pairs, its part contacts, then the spills
     * of lower threads. Each thread sums the part loads of its block's contacts (in
     * dem_parts_eval_range), thread 0 adds those sums after the barrier; dem_parts_forces
     * books their energy terms afterwards. */
    const int with_parts = dem_parts_begin_on_threads(ctx, nt);
    int parts_rc = DEM_OK;
    size_t spill_hi[256];
#ifdef DEM_PHASE_TIMERS
    double ph_done[256];
    const double ph_fork = dem_ph_now();
#endif
#pragma omp parallel num_threads(nt)
    {
        const int t = omp_get_thread_num();
#ifdef DEM_PHASE_TIMERS
        double ph_t = ph_fork;
        DEM_PH_ADD(tb, t, DEM_PH_FORK, ph_t);
#endif
        const size_t lo = bounds[t], hi = bounds[t + 1];
        block_ctx b = base;
        b.own_hi = hi;
        b.spill = tb->f[t];
        b.spill_hi = ctx->nl.own_touch[t];
        spill_hi[t] = b.spill_hi;
        b.cf_one = one_pair(&b, lo, b.spill_hi);
        memset(b.spill, 0, 6 * (b.spill_hi - hi) * sizeof *b.spill);
        memset(s->fx + lo, 0, (hi - lo) * sizeof *s->fx);
        memset(s->fy + lo, 0, (hi - lo) * sizeof *s->fy);
        memset(s->fz + lo, 0, (hi - lo) * sizeof *s->fz);
        memset(s->tx + lo, 0, (hi - lo) * sizeof *s->tx);
        memset(s->ty + lo, 0, (hi - lo) * sizeof *s->ty);
        memset(s->tz + lo, 0, (hi - lo) * sizeof *s->tz);
        DEM_PH_ADD(tb, t, DEM_PH_ZERO, ph_t);
        tb->dissip[t] = pair_block(&b, lo, hi, &tb->contacts[t]);
        DEM_PH_ADD(tb, t, DEM_PH_PAIR, ph_t);
        if (with_parts) dem_parts_eval_range(ctx, lo, hi, t);
        DEM_PH_ADD(tb, t, DEM_PH_WALL, ph_t);
#pragma omp barrier
        DEM_PH_ADD(tb, t, DEM_PH_BAR, ph_t);
        /* thread 0, which has no lower threads' spills to add, adds the threads' part-load
         * sums meanwhile (in thread order; it writes only part records) */
        if (t == 0 && with_parts) parts_rc = dem_parts_sum_on_thread(ctx);
        /* add the spills of the lower threads into this block, in thread order */
        for (int q = 0; q < t; q++)
            add_spill(s, tb->f[q], bounds[q + 1], bounds[q + 1] > lo ? bounds[q + 1] : lo,
                      spill_hi[q] < hi ? spill_hi[q] : hi);
        DEM_PH_ADD(tb, t, DEM_PH_POST, ph_t);
        DEM_PH_SET(ph_done[t], ph_t);
    }
#ifdef DEM_PHASE_TIMERS
    {
        const double ph_after = dem_ph_now();
        for (int t = 0; t < nt && t < DEM_PH_MAXT; t++)
            tb->ph[t][DEM_PH_END] += ph_after - ph_done[t];
        tb->ph[0][DEM_PH_FWALL] += ph_after - ph_f0;
        tb->ph_mark = ph_after;
        if (++tb->ph_calls % DEM_PH_EVERY == 0)
        {
            dem_ph_print((const double(*)[DEM_PH_N])tb->ph, nt, tb->ph_calls);
            fprintf(stderr, "  blocks n=%zu own[1]=%zu spill_hi[0]=%zu\n", n, bounds[1], spill_hi[0]);
        }
    }
#endif
    if (ctx->ng) ghost_spills(ctx, bounds, spill_hi, nt);
    long nc = 0;
    for (int t = 0; t < nt; t++) {
        ctx->dissipated += tb->dissip[t];
        nc += tb->contacts[t];
    }
    ctx->contacts = nc;
    return parts_rc; /* a stale part candidate (dem_parts_forces then books nothing twice) */
}
