/* Analytic material load (drive/load.h). Filling drag: Gelnar & Zegzulka (2019), eq. 4.11-4.12,
 * F_s = V_k k_phi rho_v (v_1 + v) v / t_k with v_1 = sqrt(2 g h_1): the momentum the belt gives
 * the fed material per unit time. The side push is the horizontal momentum flux of the feed
 * stream, m' v_1 cos(alpha) with m' = V_k k_phi rho_v v / t_k (our estimate; the book gives none).
 * Both act on the buckets passing the chute (weights linear within one pitch, summing to one),
 * so that the drag loads the up leg and the drive drum's traction as it does on the rig. */
#include <drive/load.h>

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

double drive_load_bucket_mass(const drive_analytic_load *l)
{
    return l->bucket_volume_m3 * l->filling_factor * l->bulk_density_kg_m3;
}

double drive_load_filling_drag(const drive_analytic_load *l, const drive_params *p, double v)
{
    double tk = p->belt_length_m / p->n_buckets;
    double v1 = sqrt(2 * p->gravity_m_s2 * l->drop_height_m);
    return drive_load_bucket_mass(l) * (v1 + v) * v / tk;
}

int drive_load_apply(drive_ctx *ctx, const drive_analytic_load *l)
{
    const drive_params *p = drive_get_params(ctx);
    double m = drive_load_bucket_mass(l), tk = p->belt_length_m / p->n_buckets;
    drive_outputs o;
    int rc = drive_get_outputs(ctx, &o);
    if (rc) return rc;
    double v = o.belt_speed_m_s > 0 ? o.belt_speed_m_s : 0;
    double v1 = sqrt(2 * p->gravity_m_s2 * l->drop_height_m);
    double side = l->direct_flow ? m * v / tk * v1 * cos(l->chute_angle_deg * M_PI / 180) : 0;
    for (int k = 0; k < p->n_buckets; k++) {
        double pos[3];
        drive_get_bucket_pose(ctx, k, pos, NULL, NULL, NULL);
        double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
        int up = pos[0] < -1e-6;
        if (up && pos[2] > l->feed_height_m) {
            F[2] = -m * p->gravity_m_s2;
            double ang;
            drive_get_bucket_pose(ctx, k, NULL, &ang, NULL, NULL);
            /* the outward normal of the clockwise loop is the tangent turned by +90 deg in x-z:
             * n = (-sin a, cos a); the weight at e n about the attachment: (e n) x (0, 0, -m g) */
            M[1] = l->content_offset_m * -sin(ang) * m * p->gravity_m_s2;
        }
        if (up && pos[2] <= p->head_height_m) {
            double w = 1 - fabs(pos[2] - l->feed_height_m) / tk;
            if (w > 0) {
                F[0] = side * w;
                if (l->direct_flow) F[2] -= drive_load_filling_drag(l, p, v) * w;
            }
        }
        rc = drive_set_bucket_load(ctx, k, F, M);
        if (rc) return rc;
    }
    return DRIVE_OK;
}
