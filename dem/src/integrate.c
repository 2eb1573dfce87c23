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
 * the kick's work on the block is that times dt/4 (see dem_integrate_second). */
static inline double kick_block(dem_store *s, long i0, long i1, double dt, const double g[3],
                                int drift, double *disp2)
{
    const double h = 0.5 * dt, gx = g[0] * h, gy = g[1] * h, gz = g[2] * h;
    double *restrict x = s->x, *restrict y = s->y, *restrict z = s->z;
    double *restrict vx = s->vx, *restrict vy = s->vy, *restrict vz = s->vz;
    double *restrict wx = s->wx, *restrict wy = s->wy, *restrict wz = s->wz;
    const double *restrict fx = s->fx, *restrict fy = s->fy, *restrict fz = s->fz;
    const double *restrict tx = s->tx, *restrict ty = s->ty, *restrict tz = s->tz;
    const double *restrict im = s->inv_m, *restrict iI = s->inv_I;
    const double *restrict x0 = s->x0, *restrict y0 = s->y0, *restrict z0 = s->z0;
    double w = 0.0, m2 = 0.0;
    for (long i = i0; i < i1; i++) {
        const double a = h * im[i], b = h * iI[i];
        const double ux = vx[i] + (a * fx[i] + gx), uy = vy[i] + (a * fy[i] + gy),
                     uz = vz[i] + (a * fz[i] + gz);
        const double ox = wx[i] + b * tx[i], oy = wy[i] + b * ty[i], oz = wz[i] + b * tz[i];
        w += fx[i] * (vx[i] + ux) + fy[i] * (vy[i] + uy) + fz[i] * (vz[i] + uz) +
             tx[i] * (wx[i] + ox) + ty[i] * (wy[i] + oy) + tz[i] * (wz[i] + oz);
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
    return w;
}

/* A half-kick over the store on the context's threads (fixed blocks, partial work sums added
 * in thread order: deterministic for a given thread count), booking the work. */
static void kick(dem_ctx *ctx, int drift)
{
    dem_store *s = &ctx->p;
    const long n = (long)s->n;
    const int nt = kick_threads(ctx, n);
    double part[256], m2[256];
#pragma omp parallel num_threads(nt) if (nt > 1)
    {
        const int t = nt > 1 ? omp_get_thread_num() : 0;
        part[t] = kick_block(s, n * t / nt, n * (t + 1) / nt, ctx->dt, ctx->g, drift, &m2[t]);
    }
    double w = 0.0;
    for (int t = 0; t < nt; t++) w += part[t];
    ctx->work_contacts += 0.25 * ctx->dt * w;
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
    kick(ctx, 1);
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
    kick(ctx, 0);
}
