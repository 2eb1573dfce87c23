/* drive/load.h: an analytic material load for stand-alone drive runs (no particles): bucket
 * content lifted on the up leg, direct-flow filling drag by eq. 4.11 of the source book
 * (book ch. 4) and the sideways push of the feed stream on the up leg. */
#ifndef ELEVSIM_DRIVE_LOAD_H
#define ELEVSIM_DRIVE_LOAD_H

#include <drive/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double filling_factor;      /* k_phi, dimensionless (0: empty run) */
    double bucket_volume_m3;    /* V_k, water volume of a bucket */
    double bulk_density_kg_m3;  /* rho_v of the material */
    double feed_height_m;       /* height of the feed chute outlet (buckets above carry content) */
    double drop_height_m;       /* h_1: fall height of the feed into the bucket, v_1 = sqrt(2 g h_1) */
    double chute_angle_deg;     /* chute inclination; horizontal part of v_1 pushes the belt */
    int direct_flow;            /* 1: add the filling drag and the side push */
    double content_offset_m;    /* outward distance of the content's centre of mass from the
                                   pitch line: its weight's moment on the belt (0: none) */
} drive_analytic_load;

/* Content mass per bucket, m = V_k k_phi rho_v (kg). */
double drive_load_bucket_mass(const drive_analytic_load *l);
/* Direct-flow filling drag at belt speed v_m_s: F_s = V_k k_phi rho_v (v_1 + v) v / t_k (N),
 * t_k = bucket pitch. */
double drive_load_filling_drag(const drive_analytic_load *l, const drive_params *p, double v_m_s);
/* Set the bucket loads for the next interval from the current poses: content weight on buckets
 * of the up leg above the feed height and on the rising half of the head wrap, with its moment
 * about the attachment point (the content sits content_offset_m out from the belt along the
 * bucket's outward normal, so its weight m g pulls the belt over: M_y = e n_x m g); the filling drag
 * (against the running direction) and the feed stream's horizontal momentum flux
 * m' v_1 cos(angle) on the buckets passing the chute (weights linear within one pitch, so the
 * load moves smoothly).
 * Call before each advance. DRIVE_OK or DRIVE_E_INPUT. */
int drive_load_apply(drive_ctx *ctx, const drive_analytic_load *l);

#ifdef __cplusplus
}
#endif
#endif
