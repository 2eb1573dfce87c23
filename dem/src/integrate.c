/* Velocity Verlet (Swope et al. 1982) for translation and rotation of spheres:
 *   v(t+dt/2) = v(t) + dt/2 a(t);  x(t+dt) = x(t) + dt v(t+dt/2);  v(t+dt) = v(t+dt/2) + dt/2 a(t+dt)
 * with a = F/m + g and dw/dt = T/I (a sphere's inertia is isotropic, so no gyroscopic term).
 * Contact damping sees the half-step velocities, as in LAMMPS' nve/sphere. */
#include <omp.h>

#include "dem_impl.h"

/* Threads for the integration loops: blocks of at least 128 particles, at most 256 threads. */
static int kick_threads(const dem_ctx *ctx, long n)
{
    int nt = ctx->n_threads;
    if (nt > 256) nt = 256;
    return nt > 1 && n >= 256 ? nt : 1;
}

/* One half-kick of particles [i0, i1) by their forces and gravity, and (drift) the position
 * update with the new velocity. Returns sum F . (v_before + v_after) + T . (w_before + w_after):
 * the kick's work on the block is that times dt/4 (see dem_integrate_second).
 *
 * With `twice`, the closing half-kick of a step and the first half-kick (+ drift) of the next
 * one are made in this one pass: both use the same forces (nothing runs between them in
 * dem_ctx_step), so each is exactly the operations of a pass of its own, in the same order
 * (bit-identical), and their work sums are kept apart (*w_next) to be booked in order. One
 * read and write of v, w, F, T and 1/m, 1/I per step less: the kick is memory-bound. */
static inline double kick_scalar(dem_store *s, long i0, long i1, double dt, const double g[3],
                                 int drift, int twice, double *disp2, double *w_next)
{
    const double h = 0.5 * dt, gx = g[0] * h, gy = g[1] * h, gz = g[2] * h;
    double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict fx = s->fx, *restrict fy = s->fy, *restrict fz = s->fz;
    const double *restrict tx = s->tx, *restrict ty = s->ty, *restrict tz = s->tz;
    const double *restrict im = s->inv_m, *restrict iI = s->inv_I;
    const double *restrict x0 = s->x0, *restrict y0 = s->y0, *restrict z0 = s->z0;
    double w = 0.0, w1 = 0.0, m2 = 0.0;
    for (long i = i0; i < i1; i++) {
        const double a = h * im[i], b = h * iI[i];
        const double Fx = fx[i], Fy = fy[i], Fz = fz[i], Tx = tx[i], Ty = ty[i], Tz = tz[i];
        const double dvx = a * Fx + gx, dvy = a * Fy + gy, dvz = a * Fz + gz;
        const double dox = b * Tx, doy = b * Ty, doz = b * Tz;
        const double px = vx[i], py = vy[i], pz = vz[i], qx = wx[i], qy = wy[i], qz = wz[i];
        double ux = px + dvx, uy = py + dvy, uz = pz + dvz;
        double ox = qx + dox, oy = qy + doy, oz = qz + doz;
        w += Fx * (px + ux) + Fy * (py + uy) + Fz * (pz + uz) + Tx * (qx + ox) +
             Ty * (qy + oy) + Tz * (qz + oz);
        if (twice) {
            const double ux2 = ux + dvx, uy2 = uy + dvy, uz2 = uz + dvz;
            const double ox2 = ox + dox, oy2 = oy + doy, oz2 = oz + doz;
            w1 += Fx * (ux + ux2) + Fy * (uy + uy2) + Fz * (uz + uz2) + Tx * (ox + ox2) +
                  Ty * (oy + oy2) + Tz * (oz + oz2);
            ux = ux2, uy = uy2, uz = uz2, ox = ox2, oy = oy2, oz = oz2;
        }
        vx[i] = ux;
        vy[i] = uy;
        vz[i] = uz;
        wx[i] = ox;
        wy[i] = oy;
        wz[i] = oz;
        if (drift) {
            x[i] += dt * ux;
            y[i] += dt * uy;
            z[i] += dt * uz;
            /* displacement since the list build, for dem_nlist_needs_rebuild (same pass) */
            const double dx = x[i] - x0[i], dy = y[i] - y0[i], dz = z[i] - z0[i];
            const double d2 = dx * dx + dy * dy + dz * dz;
            m2 = d2 > m2 ? d2 : m2;
        }
    }
    if (drift) *disp2 = m2;
    *w_next = w1;
    return w;
}

#if defined(__SSE2__) && !defined(DEM_NO_SIMD)
/* kick_scalar two particles at a time in SSE2 lanes (x86-64 baseline). Each lane performs the
 * scalar operations in the same order (IEEE packed arithmetic is bitwise the scalar one), the
 * work sums take lane 0 then lane 1 as the scalar loop takes i then i + 1, and a max is exact:
 * the result is bit-identical to kick_scalar (the dem tests' state hashes do not move). */
#include <emmintrin.h>

static double kick_sse2(dem_store *s, long i0, long i1, double dt, const double g[3], int drift,
                        int twice, double *disp2, double *w_next)
{
    typedef __m128d v2;
    const double h = 0.5 * dt;
    const v2 vh = _mm_set1_pd(h), vdt = _mm_set1_pd(dt);
    const v2 gx = _mm_set1_pd(g[0] * h), gy = _mm_set1_pd(g[1] * h), gz = _mm_set1_pd(g[2] * h);
    double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict fx = s->fx, *restrict fy = s->fy, *restrict fz = s->fz;
    const double *restrict tx = s->tx, *restrict ty = s->ty, *restrict tz = s->tz;
    const double *restrict im = s->inv_m, *restrict iI = s->inv_I;
    const double *restrict x0 = s->x0, *restrict y0 = s->y0, *restrict z0 = s->z0;
    double w = 0.0, w1 = 0.0;
    v2 m2 = _mm_setzero_pd();
    long i = i0;
#define LD(p) _mm_loadu_pd((p) + i)
#define ST(p, v) _mm_storeu_pd((p) + i, (v))
#define ADD _mm_add_pd
#define MUL _mm_mul_pd
    for (; i + 1 < i1; i += 2) {
        const v2 a = MUL(vh, LD(im)), b = MUL(vh, LD(iI));
        const v2 Fx = LD(fx), Fy = LD(fy), Fz = LD(fz), Tx = LD(tx), Ty = LD(ty), Tz = LD(tz);
        const v2 dvx = ADD(MUL(a, Fx), gx), dvy = ADD(MUL(a, Fy), gy), dvz = ADD(MUL(a, Fz), gz);
        const v2 dox = MUL(b, Tx), doy = MUL(b, Ty), doz = MUL(b, Tz);
        const v2 px = LD(vx), py = LD(vy), pz = LD(vz), qx = LD(wx), qy = LD(wy), qz = LD(wz);
        v2 ux = ADD(px, dvx), uy = ADD(py, dvy), uz = ADD(pz, dvz);
        v2 ox = ADD(qx, dox), oy = ADD(qy, doy), oz = ADD(qz, doz);
        v2 e = ADD(ADD(ADD(ADD(ADD(MUL(Fx, ADD(px, ux)), MUL(Fy, ADD(py, uy))),
                               MUL(Fz, ADD(pz, uz))), MUL(Tx, ADD(qx, ox))),
                       MUL(Ty, ADD(qy, oy))), MUL(Tz, ADD(qz, oz)));
        w += _mm_cvtsd_f64(e);
        w += _mm_cvtsd_f64(_mm_unpackhi_pd(e, e));
        if (twice) {
            const v2 ux2 = ADD(ux, dvx), uy2 = ADD(uy, dvy), uz2 = ADD(uz, dvz);
            const v2 ox2 = ADD(ox, dox), oy2 = ADD(oy, doy), oz2 = ADD(oz, doz);
            e = ADD(ADD(ADD(ADD(ADD(MUL(Fx, ADD(ux, ux2)), MUL(Fy, ADD(uy, uy2))),
                                MUL(Fz, ADD(uz, uz2))), MUL(Tx, ADD(ox, ox2))),
                        MUL(Ty, ADD(oy, oy2))), MUL(Tz, ADD(oz, oz2)));
            w1 += _mm_cvtsd_f64(e);
            w1 += _mm_cvtsd_f64(_mm_unpackhi_pd(e, e));
            ux = ux2, uy = uy2, uz = uz2, ox = ox2, oy = oy2, oz = oz2;
        }
        ST(vx, ux);
        ST(vy, uy);
        ST(vz, uz);
        ST(wx, ox);
        ST(wy, oy);
        ST(wz, oz);
        if (drift) {
            const v2 nx = ADD(LD(x), MUL(vdt, ux)), ny = ADD(LD(y), MUL(vdt, uy));
            const v2 nz = ADD(LD(z), MUL(vdt, uz));
            ST(x, nx);
            ST(y, ny);
            ST(z, nz);
            const v2 dx = _mm_sub_pd(nx, LD(x0)), dy = _mm_sub_pd(ny, LD(y0));
            const v2 dz = _mm_sub_pd(nz, LD(z0));
            const v2 d2 = ADD(ADD(MUL(dx, dx), MUL(dy, dy)), MUL(dz, dz));
            const v2 gt = _mm_cmpgt_pd(d2, m2); /* m2 = d2 > m2 ? d2 : m2, per lane */
            m2 = _mm_or_pd(_mm_and_pd(gt, d2), _mm_andnot_pd(gt, m2));
        }
    }
#undef LD
#undef ST
#undef ADD
#undef MUL
    const double ma = _mm_cvtsd_f64(m2), mb = _mm_cvtsd_f64(_mm_unpackhi_pd(m2, m2));
    double mt = 0.0, wt1 = 0.0;
    /* the odd one: the scalar loop continues the same sums (w then the tail) */
    const double wt = kick_scalar(s, i, i1, dt, g, drift, twice, &mt, &wt1);
    w += wt; /* kick_scalar starts its sums at 0: with one particle, 0 + e = e exactly */
    w1 += wt1;
    if (drift) {
        double m = ma > mb ? ma : mb;
        *disp2 = mt > m ? mt : m;
    }
    *w_next = w1;
    return w;
}
#endif

/* One half-kick (or two: kick_scalar) of particles [i0, i1). */
static inline double kick_block(dem_store *s, long i0, long i1, double dt, const double g[3],
                                int drift, int twice, double *disp2, double *w_next)
{
#if defined(__SSE2__) && !defined(DEM_NO_SIMD)
    return kick_sse2(s, i0, i1, dt, g, drift, twice, disp2, w_next);
#else
    return kick_scalar(s, i0, i1, dt, g, drift, twice, disp2, w_next);
#endif
}

/* Particles of thread t of nt: equal shares. Not the force loop's blocks (force.c), which are
 * cut by the pair and wall work: on the boot-fill bed they give thread 1 15 % more particles
 * than thread 0, and a kick costs the same per particle, so thread 0 waited at the region's end
 * (phase timers, bench/README.md, "Phase timers": 0.1-0.24 ms of a 1.5 ms step). Equal shares
 * read some forces the other core summed, but measured faster (2-4 %, A/B, 3000 steps). */
static void block_of(long n, int t, int nt, long *i0, long *i1)
{
    *i0 = n * t / nt;
    *i1 = n * (t + 1) / nt;
}

/* A half-kick over the store on the context's threads (fixed blocks, partial work sums added
 * in thread order: deterministic for a given thread count), booking the work. `twice`: also
 * the first half-kick of the next step (kick_block). */
static void kick(dem_ctx *ctx, int drift, int twice)
{
    dem_store *s = &ctx->p;
    const long n = (long)s->n;
    const int nt = kick_threads(ctx, n);
    double part[256], part1[256], m2[256];
#ifdef DEM_PHASE_TIMERS
    dem_tbuf *tb = &ctx->tb;
    const double ph_k0 = dem_ph_now();
    if (tb->ph_mark > 0) tb->ph[0][DEM_PH_GAP_A] += ph_k0 - tb->ph_mark;
    double ph_done[256];
#endif
    if (nt == 1) { /* no region at all: libgomp would allocate a team of one per call */
#ifdef DEM_PHASE_TIMERS
        double ph_t = ph_k0;
#endif
        part[0] = kick_block(s, 0, n, ctx->dt, ctx->g, drift, twice, &m2[0], &part1[0]);
        DEM_PH_ADD(tb, 0, DEM_PH_KICK, ph_t);
        DEM_PH_SET(ph_done[0], ph_t);
    } else {
#pragma omp parallel num_threads(nt)
        {
            const int t = omp_get_thread_num();
#ifdef DEM_PHASE_TIMERS
            double ph_t = dem_ph_now();
#endif
            long i0, i1;
            block_of(n, t, nt, &i0, &i1);
            part[t] = kick_block(s, i0, i1, ctx->dt, ctx->g, drift, twice, &m2[t], &part1[t]);
            DEM_PH_ADD(tb, t, DEM_PH_KICK, ph_t);
            DEM_PH_SET(ph_done[t], ph_t);
        }
    }
#ifdef DEM_PHASE_TIMERS
    {
        const double ph_after = dem_ph_now();
        for (int t = 0; t < nt && t < DEM_PH_MAXT; t++) {
            tb->ph[t][DEM_PH_KEND] += ph_after - ph_done[t];
        }
        tb->ph_mark = ph_after;
    }
#endif
    double w = 0.0;
    for (int t = 0; t < nt; t++) w += part[t];
    ctx->work_contacts += 0.25 * ctx->dt * w;
    if (twice) {
        w = 0.0;
        for (int t = 0; t < nt; t++) w += part1[t];
        ctx->work_contacts += 0.25 * ctx->dt * w;
    }
    if (drift) { /* a max is exact: the same at any thread count */
        double m = 0.0;
        for (int t = 0; t < nt; t++) m = m2[t] > m ? m2[t] : m;
        ctx->disp2_max = m;
        ctx->disp_n = s->n;
        ctx->disp_step = ctx->step + 1; /* for the step being made (dem_ctx_step) */
    }
}

/* Half-kick and drift in one pass over the store (one parallel region, one read of v). */
void dem_integrate_first(dem_ctx *ctx)
{
    kick(ctx, 1, 0);
}

/* Closing half-kick.
 *
 * Both half-kicks also book the work of the contact forces on the particles: a half-kick by F
 * over dt/2 adds exactly F . (v_before + v_after)/2 dt/2 of kinetic energy (and likewise
 * T . w), so the sum over particles is the work of all contact forces (particle-particle and
 * parts), consistent with the integrator to round-off at any step. The energy account
 * (dem_ctx_get_energy) builds the dissipation from it. */
void dem_integrate_second(dem_ctx *ctx)
{
    kick(ctx, 0, 0);
}

/* Closing half-kick of this step and first half-kick + drift of the next one, in one pass:
 * exactly dem_integrate_second then dem_integrate_first (kick_block). */
void dem_integrate_second_first(dem_ctx *ctx)
{
    kick(ctx, 1, 1);
}
