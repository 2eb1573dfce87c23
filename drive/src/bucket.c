/* The buckets on the belt: each bucket's pose (drive_get_bucket_pose, drive/ctx.h) and the
 * spreading of the bucket loads onto the belt (the two nodes around the attachment point, the
 * wrap normal force, the span grid), the two sides of one map so that the work of a load on
 * the bucket's motion is the work the belt receives. */
#include "drive_impl.h"

#include <math.h>

#include <nvector/nvector_serial.h>

int drive_get_bucket_pose(const drive_ctx *ctx, int k, double pos_m[3], double *angle_rad,
                          double vel_m_s[3], double *omega_rad_s)
{
    const drive_ctx *c = ctx;
    if (k < 0 || k >= c->p.n_buckets)
        return drive_fail((drive_ctx *)c, DRIVE_E_INPUT, __func__, "bucket %d: must be in [0, %d)",
                          k, c->p.n_buckets);
    const double *y = N_VGetArrayPointer(c->y);
    int N = c->N, j = c->bucket_j[k], j1 = (j + 1) % N;
    double a = c->bucket_a[k];
    const double *sc = y + c->off_s;
    double sb = sc[S_X] + (j + a) * c->l_ref + (1 - a) * y[2 * drive_slot(N, j)] +
                a * y[2 * drive_slot(N, j1)];
    double vb = (1 - a) * y[2 * drive_slot(N, j) + 1] + a * y[2 * drive_slot(N, j1) + 1];
    drive_path_pt pt;
    drive_path_eval_u(&c->path, sb, sc[S_U], &pt);
    double z = pt.z, x = pt.x, w = 0, wd = 0, slope = 0, sloped = 0, tilt = 0;
    double om = 0;
    if (pt.region == 1 || pt.region == 3) {
        const int leg = pt.region == 3 ? 0 : 1, M = c->M;
        const double h = c->path.H / (M + 1);
        const double *yw = y + c->off_w + 2 * leg * M;
        /* grid points 1..M are states, 0 and M + 1 the fixed ends; with take-up travel u the
         * legs reach below z = 0 (the extensions of drive_path_eval_u), where the span is
         * straight at its end: w = 0 (span_at; reading yw[-2] there made the bucket jump) */
        drive_span_at(yw, M, h, pt.z, &w, &wd, &slope, &sloped);
        if (c->p.bucket_height_m > 0) {
            /* the back plate follows the chord of the span between its ends z and z1 (one plate
             * length on in the running direction); the rates are material derivatives, the
             * attachment points moving along the span at zdot: D/Dt = d/dt + zdot d/dz */
            const double Lb = c->p.bucket_height_m, zdot = pt.dzds * vb;
            const double z1 = pt.z + (pt.tz > 0 ? Lb : -Lb);
            double wz1, wt1, wzz1;
            drive_span_at(yw, M, h, z1, &wz1, &wt1, &wzz1, NULL);
            const double wd_mat = wd + zdot * slope, wt1_mat = wt1 + zdot * wzz1;
            sloped = (wt1_mat - wd_mat) / (z1 - pt.z);
            slope = (wz1 - w) / (z1 - pt.z);
            wd = wd_mat;
        }
        om = sloped; /* tilt of the span rotates the bucket about +y */
    } else {
        om = vb / c->p.drum_radius_m; /* on a wrap the bucket turns with the belt (both drums +y) */
        /* The back plate's leading end (one plate length on) may already lie on the next
         * span: the plate then tilts with that span's deflection there, as it does on the leg
         * (chord from w = 0 at the attachment, which is on the drum), so the angle is
         * continuous where the bucket crosses the tangent point. */
        double z1;
        const int leg = c->p.bucket_height_m > 0
                            ? drive_path_leg_at(&c->path, sb + c->p.bucket_height_m, sc[S_U], &z1)
                            : -1;
        if (leg >= 0) {
            const int M = c->M;
            const double h = c->path.H / (M + 1), Lb = c->p.bucket_height_m;
            double w1, wt1, wz1;
            drive_span_at(y + c->off_w + 2 * leg * M, M, h, z1, &w1, &wt1, &wz1, NULL);
            const double zdot1 = leg == 0 ? vb : -vb; /* the leading end runs along its leg */
            const double del = w1 / Lb, deld = (wt1 + zdot1 * wz1) / Lb;
            /* direction (t_x + del, t_z), as on a leg, and its exact rate: the tangent turns
             * at om = vb / r, (t_x, t_z)' = om (t_z, -t_x) */
            tilt = del;
            om = (om * (1 + del * pt.tx) + pt.tz * deld) / (1 + 2 * del * pt.tx + del * del);
        }
    }
    if (pos_m) {
        pos_m[0] = x + w;
        pos_m[1] = 0;
        pos_m[2] = z;
    }
    /* on a leg the tangent (0, t_z) tilts to (w' t_z, t_z) with the span slope w' = dw/dz */
    if (angle_rad) *angle_rad = atan2(pt.tz, pt.tx + slope * pt.tz + tilt);
    if (vel_m_s) {
        vel_m_s[0] = pt.tx * vb + wd;
        vel_m_s[1] = 0;
        vel_m_s[2] = pt.dzds * vb + pt.dzdu * sc[S_UD];
    }
    if (omega_rad_s) *omega_rad_s = om;
    return DRIVE_OK;
}

void drive_bucket_loads_spread(const drive_ctx *ctx, const double *y, double X, double u,
                               double *fx, double *fz, double *fq)
{
    const drive_params *P = &ctx->p;
    const drive_path *pa = &ctx->path;
    const int N = ctx->N, M = ctx->M;
    const double r = pa->r, L = pa->L, H = pa->H, lr = ctx->l_ref;
    double h = H / (M + 1);
    for (int k = 0; k < P->n_buckets; k++) {
        const double *F = ctx->bucket_F[k], *Mm = ctx->bucket_M[k];
        if (F[0] == 0 && F[2] == 0 && Mm[1] == 0) continue;
        int j = ctx->bucket_j[k], j1 = (j + 1) % N;
        double a = ctx->bucket_a[k];
        double sb = X + (j + a) * lr + (1 - a) * SV(y, N, j) + a * SV(y, N, j1);
        drive_path_pt pt;
        drive_path_eval_u(pa, sb, u, &pt);
        /* share of the load taken by a wrap (smooth over one node length, so that a loaded
         * bucket rounding a tangent point gives no jump): along-belt + normal there, the rest
         * deflects the span */
        double wrap = drive_wrap_share(pa, sb, lr, 0) + drive_wrap_share(pa, sb, lr, 1);
        double Ft = F[0] * pt.tx + F[2] * pt.tz + wrap * Mm[1] / r;
        double Fn = F[0] * pt.nx + F[2] * pt.nz;
        fx[j] += (1 - a) * Ft; /* fx: along-belt force; fz: outward normal force */
        fx[j1] += a * Ft;
        fz[j] += wrap * (1 - a) * Fn;
        fz[j1] += wrap * a * Fn;
        int leg1 = -1;
        double z1;
        if (wrap > 0 && P->bucket_height_m > 0 && (pt.region == 0 || pt.region == 2))
            leg1 = drive_path_leg_at(pa, sb + P->bucket_height_m, u, &z1);
        if (leg1 >= 0) {
            /* the plate's leading end on the next span (drive_get_bucket_pose): the moment's
             * share that tilts the plate, t_z M / Lb, acts on the span there */
            drive_span_spread(fq + leg1 * M, M, h, z1, wrap * pt.tz * Mm[1] / P->bucket_height_m);
        }
        if (wrap < 1) {
            /* on a leg: the x force and the moment (as a couple of forces -+M/h at z -+ h/2)
             * onto the grid by hat functions, continuous as the bucket moves */
            double sp = 1 - wrap, p0 = fmod(sb, L);
            if (p0 < 0) p0 += L;
            int leg = p0 >= pa->a2 + 0.5 * (pa->a3 - pa->a2) ? 0 : 1;
            double zz = leg == 0 ? p0 - pa->a3 : H - (p0 - pa->a1);
            double zs[3] = {zz, zz - 0.5 * h, zz + 0.5 * h};
            double fs[3] = {sp * F[0], -sp * Mm[1] / h, sp * Mm[1] / h};
            const double Lb = P->bucket_height_m;
            if (Lb > 0) { /* the couple at the back plate's ends (drive_get_bucket_pose) */
                const double z1 = zz + (leg == 0 ? Lb : -Lb);
                zs[1] = fmin(zz, z1), zs[2] = fmax(zz, z1);
                fs[1] = -sp * Mm[1] / Lb, fs[2] = sp * Mm[1] / Lb;
            }
            for (int q = 0; q < 3; q++) drive_span_spread(fq + leg * M, M, h, zs[q], fs[q]);
        }
    }
}
