/* Constant directional torque (EDEM type A; LIGGGHTS rolling_friction cdt):
 *   M_r,i = -mu_r L R_i w_rel / |w_rel|,  M_r,j = +mu_r L R_j w_rel / |w_rel|
 * (Gelnar & Zegzulka 2019, eq 2.15; Ai et al., Powder Technol. 206 (2011) 269-282, model A).
 * Its power is (mu_r L / |w|)(R_i + R_j)|w|^2 = mu_r L (R_i + R_j)|w| >= 0. It stores no energy
 * and keeps no history; force.c's SSE2 kernel carries the same arithmetic in lanes. */
#include <math.h>

#include "rolling.h"

static double torque(const dem_hm_coef *c, const dem_cgeom *g, double a, double L, double *h,
                     double dt, double Ti[3], double Tj[3])
{
    (void)a, (void)h, (void)dt;
    const double w0 = g->wrel[0], w1 = g->wrel[1], w2 = g->wrel[2];
    const double ww = w0 * w0 + w1 * w1 + w2 * w2;
    if (!(ww > 0.0)) return 0.0;
    const double wm = sqrt(ww), f = c->mu_r * L / wm;
    const double ci = f * g->Ri, cj = f * g->Rj;
    Ti[0] -= ci * w0;
    Ti[1] -= ci * w1;
    Ti[2] -= ci * w2;
    Tj[0] += cj * w0;
    Tj[1] += cj * w1;
    Tj[2] += cj * w2;
    return (ci + cj) * ww;
}

const dem_rolling_model dem_rolling_cdt = {
    "cdt", "constant directional torque mu_r L R (EDEM type A)",
    "Gelnar & Zegzulka (2019), eq 2.15; Ai et al. (2011), model A", 0, 0, torque, NULL};
