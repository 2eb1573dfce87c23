/* Elastic-plastic spring-dashpot rolling resistance (EDEM type C; LIGGGHTS rolling_friction
 * epsd2), Ai et al., Powder Technol. 206 (2011) 269-282, eqs 13-20:
 *   spring  k_r = 2.25 S_n mu_r^2 R*^2 (S_n = kn a, the normal stiffness),
 *           M_r^k += -k_r w_r dt, |M_r^k| <= mu_r R* L
 *   dashpot M_r^d = -2 eta_r sqrt(I_r k_r) w_r while the spring is below its limit (off at full
 *           mobilisation, f = 0 of eq 19),
 * with w_r the relative rotation in the tangent plane (the component about the normal is
 * twisting, not rolling) and I_r the contact's effective rolling inertia (dem_cgeom.I_roll).
 * The spring torque is the contact's history (DEM_H_MR), turned into the tangent plane each
 * step; its energy 1/2 |M_r|^2 / k_r is part of the contact's elastic energy. */
#include <math.h>

#include "rolling.h"

static double torque(const dem_hm_coef *c, const dem_cgeom *g, double a, double L, double *h,
                     double dt, double Ti[3], double Tj[3])
{
    const double Sn = c->kn * a;
    const double n0 = g->n[0], n1 = g->n[1], n2 = g->n[2];
    const double w0 = g->wrel[0], w1 = g->wrel[1], w2 = g->wrel[2];
    double *mr = h + DEM_H_MR;
    const double wn = w0 * n0 + w1 * n1 + w2 * n2;
    const double wr[3] = {w0 - wn * n0, w1 - wn * n1, w2 - wn * n2};
    const double nv[3] = {n0, n1, n2};
    const double mn = mr[0] * n0 + mr[1] * n1 + mr[2] * n2;
    for (int k = 0; k < 3; k++) mr[k] -= mn * nv[k];
    const double Rr = g->R_star;
    const double kr = 2.25 * Sn * c->mu_r * c->mu_r * Rr * Rr;
    for (int k = 0; k < 3; k++) mr[k] -= kr * wr[k] * dt;
    const double mmax = c->mu_r * Rr * L;
    const double m2 = mr[0] * mr[0] + mr[1] * mr[1] + mr[2] * mr[2];
    double md[3] = {0, 0, 0}, P;
    if (m2 > mmax * mmax) {
        const double q = mmax / sqrt(m2);
        for (int k = 0; k < 3; k++) mr[k] *= q; /* full mobilisation: damping off (f = 0) */
        P = -(mr[0] * wr[0] + mr[1] * wr[1] + mr[2] * wr[2]);
    } else {
        const double cr = 2.0 * c->eta_r * sqrt(g->I_roll * kr);
        for (int k = 0; k < 3; k++) md[k] = -cr * wr[k];
        P = cr * (wr[0] * wr[0] + wr[1] * wr[1] + wr[2] * wr[2]);
    }
    for (int k = 0; k < 3; k++) {
        Ti[k] += mr[k] + md[k];
        Tj[k] -= mr[k] + md[k];
    }
    return P;
}

static double energy(const dem_hm_coef *c, double a, double R_star, const double *h)
{
    const double kr = 2.25 * c->kn * a * c->mu_r * c->mu_r * R_star * R_star;
    const double *m = h + DEM_H_MR;
    return kr > 0 ? 0.5 * (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]) / kr : 0.0;
}

const dem_rolling_model dem_rolling_epsd = {
    "epsd", "elastic-plastic spring-dashpot (EDEM type C)",
    "Ai et al. (2011), eqs 13-20", 1, 1, torque, energy};
