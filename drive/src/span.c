/* The free spans (transverse, Eulerian grid of M interior points per leg, drive_impl.h): the
 * deflection between the grid points, a force spread onto the grid, the drums under the spans,
 * and the span getters of drive/ctx.h. */
#include "drive_impl.h"

#include <math.h>

#include <nvector/nvector_serial.h>

/* Deflection w, its rate w_t, slope w_z and w_tz (wtz may be NULL) of one leg's span at
 * height z, linear between the grid points; the fixed ends (grid 0 and M + 1) and anything
 * beyond them give 0. yw: the leg's (w, w_t) pairs of grid points 1..M. */
void drive_span_at(const double *yw, int M, double h, double z, double *w, double *wt,
                    double *wz, double *wtz)
{
    const double f = z / h;
    const int g0 = (int)floor(f);
    const double fr = f - g0;
    const int in0 = g0 >= 1 && g0 <= M, in1 = g0 + 1 >= 1 && g0 + 1 <= M;
    const double w0 = in0 ? yw[2 * (g0 - 1)] : 0, w1 = in1 ? yw[2 * g0] : 0;
    const double d0 = in0 ? yw[2 * (g0 - 1) + 1] : 0, d1 = in1 ? yw[2 * g0 + 1] : 0;
    *w = (1 - fr) * w0 + fr * w1;
    *wt = (1 - fr) * d0 + fr * d1;
    *wz = (w1 - w0) / h;
    if (wtz) *wtz = (d1 - d0) / h;
}

/* A transverse force f at height z of a span onto its interior grid points 1..M (fq[0..M-1],
 * spacing h) by hat functions; the fixed ends and beyond take nothing. */
void drive_span_spread(double *fq, int M, double h, double z, double f)
{
    const double g = z / h;
    const int g0 = (int)floor(g);
    const double fr = g - g0;
    if (g0 >= 1 && g0 <= M) fq[g0 - 1] += (1 - fr) * f;
    if (g0 + 1 >= 1 && g0 + 1 <= M) fq[g0] += fr * f;
}

int drive_span_drum_contact(const drive_ctx *ctx, int leg, int jj, double w, double u,
                            double *f_w, double *f_u, double *energy, double *dfw_dw)
{
    *f_w = *f_u = *energy = *dfw_dw = 0;
    const double k = ctx->p.span_drum_stiffness_N_m, r = ctx->path.r, H = ctx->path.H;
    const double h = H / (ctx->M + 1), z = (jj + 1) * h;
    if (!(k > 0) || (z >= r && z <= H - r)) return 0;
    const int boot = z < r;
    const double zc = boot ? -u : H, x = (leg == 0 ? -r : r) + w, dz = z - zc;
    const double d = sqrt(x * x + dz * dz), p = r - d;
    if (!(p > 0) || !(d > 0)) return 0;
    /* U = k p^2 / 2 with p = r - d(w, u): f_w = -dU/dw = k p x / d; the boot drum's centre
     * moves down with u, f_u = -dU/du = k p dz / d (pushes the carriage down) */
    *energy = 0.5 * k * p * p;
    *f_w = k * p * x / d;
    *f_u = boot ? k * p * dz / d : 0;
    *dfw_dw = k * (-(x * x) / (d * d) + p * dz * dz / (d * d * d));
    return 1;
}

int drive_get_deflection(const drive_ctx *ctx, int leg, double z_m, double *w_m)
{
    const drive_ctx *c = ctx;
    if (leg < 0 || leg > 1 || !(z_m >= 0 && z_m <= c->path.H))
        return drive_fail((drive_ctx *)c, DRIVE_E_INPUT, __func__,
                          "deflection of leg %d at z = %g m: leg 0 or 1, z in [0, %g]", leg, z_m, c->path.H);
    const double *yw = N_VGetArrayPointer(c->y) + c->off_w + 2 * leg * c->M;
    int M = c->M;
    double h = c->path.H / (M + 1), f = z_m / h;
    int g0 = (int)floor(f);
    double fr = f - g0;
    double w0 = g0 >= 1 && g0 <= M ? yw[2 * (g0 - 1)] : 0, w1 = g0 + 1 >= 1 && g0 + 1 <= M ? yw[2 * g0] : 0;
    *w_m = (1 - fr) * w0 + fr * w1;
    return DRIVE_OK;
}

int drive_get_span_state(const drive_ctx *ctx, int leg, double *z_m, double *w_m,
                         double *wd_m_s, double *v_along_m_s)
{
    if (!ctx->initialised)
        return drive_fail((drive_ctx *)ctx, DRIVE_E_INPUT, __func__, "span state before init");
    if (leg < 0 || leg > 1)
        return drive_fail((drive_ctx *)ctx, DRIVE_E_INPUT, __func__, "leg %d: 0 (up) or 1 (down)",
                          leg);
    const double *y = N_VGetArrayPointer(ctx->y);
    const int M = ctx->M, N = ctx->N;
    const double *yw = y + ctx->off_w + 2 * leg * M, h = ctx->path.H / (M + 1);
    for (int g = 0; g <= M + 1; g++) { /* the ends (g = 0, M + 1) are fixed: w = 0 */
        const int in = g >= 1 && g <= M;
        if (z_m) z_m[g] = g * h;
        if (w_m) w_m[g] = in ? yw[2 * (g - 1)] : 0;
        if (wd_m_s) wd_m_s[g] = in ? yw[2 * (g - 1) + 1] : 0;
    }
    if (v_along_m_s) { /* mean speed of the nodes on that leg (all nodes if none is) */
        const drive_path *pa = &ctx->path;
        const double X = y[ctx->off_s + S_X];
        double sum = 0, all = 0;
        int n = 0;
        for (int i = 0; i < N; i++) {
            const double v = y[2 * drive_slot(N, i) + 1];
            all += v;
            if (drive_node_leg(pa, X + i * ctx->l_ref + y[2 * drive_slot(N, i)]) == leg) sum += v, n++;
        }
        *v_along_m_s = n ? sum / n : all / N;
    }
    return DRIVE_OK;
}
