/* Hertz–Mindlin no-slip contact with Tsuji-type damping, Coulomb limit and rolling resistance.
 *
 * Model (Gelnar & Zegzulka 2019, eqs 2.1–2.15, after the EDEM manual):
 *   F_n  = 4/3 E* sqrt(R*) d^(3/2)                      Hertz (1882), elastic spheres
 *   F_nd = -2 sqrt(5/6) beta sqrt(S_n m*) v_n,  S_n = 2 E* sqrt(R* d)     Tsuji et al. (1992)
 *   F_t  = -S_t xi_t,  S_t = 8 G* sqrt(R* d);  F_td = -2 sqrt(5/6) beta sqrt(S_t m*) v_t
 *   |F_t| <= mu_s F_n                                    Coulomb; Mindlin (1949) no-slip form
 *   rolling resistance: the pair's rolling model on the load F_n (rolling/: "cdt", EDEM type
 *     A, eq 2.15, the default; "epsd", type C, Ai et al. 2011; "none")
 * The book prints the damping as "2·5/6·β"; the EDEM manual and Tsuji et al. use sqrt(5/6):
 * the standard form is used. beta comes from the pair's restitution (material.c): either the
 * closed form ln e / sqrt(ln^2 e + pi^2) ("tsuji") or the value that makes this Hertzian law
 * restitute exactly e ("exact", the default: the book's e is a measured drop-test value).
 *
 * Tensile policy: the total normal force is clamped at zero. Near separation the damping term
 * can exceed the elastic one; that would pull the spheres together (an adhesion the model does
 * not contain), so the force is 0 until the overlap has closed. The exact-beta solve uses the
 * same clamp, so the restitution a contact delivers is e.
 *
 * The tangential spring xi_t is the history of a contact. Before each increment it is rotated
 * into the current tangent plane keeping its length (the contact frame turns with the pair);
 * in gross sliding the force is scaled to the Coulomb limit and the spring reset to carry that
 * force alone (xi = -F_t / S_t), so |F_t| = mu_s F_n holds exactly while sliding. Resetting it
 * to -(F_t + damping)/S_t instead (as LAMMPS' granular styles do) leaves a spring pointing along
 * the slip when damping dominates at first touch: as S_t grows with the overlap the next trial
 * force reverses, and friction acts the wrong way early in the contact (Chung & Ooi tests 6-8
 * at e = 0.5 caught it: impulse ratio 0.79-0.88 mu instead of mu).
 * Valid for elastic, small-strain contacts of spheres (d << R). */
#ifndef ELEVSIM_DEM_CONTACT_HERTZ_MINDLIN_H
#define ELEVSIM_DEM_CONTACT_HERTZ_MINDLIN_H

#include <math.h>

#include "law.h"
#include "rolling/rolling.h"

static const double DEM_SQRT_5_6 = 0.91287092917527685576;

static inline void dem_hm_coef_of(const dem_pair_rec *pp, dem_hm_coef *c)
{
    c->kn = 2.0 * pp->E_star;
    c->kt = 8.0 * pp->G_star;
    c->cn = -2.0 * DEM_SQRT_5_6 * pp->beta * sqrt(c->kn);
    c->ct = -2.0 * DEM_SQRT_5_6 * pp->beta * sqrt(c->kt);
    c->mu_s = pp->mu_s;
    c->mu_r = pp->mu_r;
    c->eta_r = pp->eta_r;
    c->roll = pp->mu_r > 0.0 && pp->roll && pp->roll->torque ? pp->roll : NULL;
}

/* Elastic energy stored in a contact [J]: normal Hertz potential (8/15) E* sqrt(R*) d^(5/2) =
 * (4/15) kn sqrt(R* d) d^2, the tangential spring 1/2 S_t |xi|^2 and the EPSD rolling spring
 * 1/2 |M_r|^2 / k_r. (With S_t growing with the overlap the tangential term is not a true
 * potential; the energy account books the difference as dissipation, which is what the
 * no-slip model does to the bodies.) */
static inline double dem_hm_elastic_energy(const dem_hm_coef *c, double R_star, double d,
                                           const double *h)
{
    const double sRd = sqrt(R_star * d);
    const double *xi = h + DEM_H_XI;
    double U = (4.0 / 15.0) * c->kn * sRd * d * d +
               0.5 * c->kt * sRd * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
    if (c->roll && c->roll->energy) U += c->roll->energy(c, sRd, R_star, h);
    return U;
}

/* Evaluate one contact over a step dt with precomputed constants c, updating its history h
 * (DEM_HIST doubles). The hot path of the particle loop (force.c) calls this directly.
 * Written with named scalars and no loops or pointers into g/out: after inlining, the compiler
 * then keeps everything in registers instead of building g and out on the stack. */
static inline void dem_hm_eval_coef(const dem_hm_coef *restrict c, const dem_cgeom *restrict g,
                                    double *restrict h, double dt, dem_cforce *restrict out)
{
    const double n0 = g->n[0], n1 = g->n[1], n2 = g->n[2];
    const double d = g->delta;
    const double sRd = sqrt(g->R_star * d);
    const double s = sqrt(g->m_star * sRd);
    const double vr0 = g->vrel[0], vr1 = g->vrel[1], vr2 = g->vrel[2];
    const double vn = vr0 * n0 + vr1 * n1 + vr2 * n2;
    const double vt0 = vr0 - vn * n0, vt1 = vr1 - vn * n1, vt2 = vr2 - vn * n2;

    /* normal: elastic + damping; vn > 0 is approach, so damping adds to the repulsion */
    const double Sn = c->kn * sRd;
    const double gn = c->cn * s;
    const double fe = (2.0 / 3.0) * Sn * d; /* = 4/3 E* sqrt(R*) d^1.5 */
    double fn = fe + gn * vn;
    if (fn < 0.0) fn = 0.0; /* tensile policy: see the file comment */
    double P = (fn - fe) * vn; /* damping power (fn - fe = gn vn unless clamped) */

    /* tangential spring: rotate into the tangent plane keeping its length, then increment.
     * The length-restoring factor is sqrt(l0/l1) = (1 - rho)^(-1/2) with rho = xn^2/l0 (l1 =
     * l0 - xn^2 is the length after the projection). The normal turns little per step, so
     * rho is small and its series 1 + rho/2 + 3/8 rho^2 + 5/16 rho^3 is used below rho = 1e-5
     * (the next term, 35/128 rho^4 < 3e-21, is far below double rounding); above it the exact
     * form with the projected length. */
    double x0 = h[DEM_H_XI], x1 = h[DEM_H_XI + 1], x2 = h[DEM_H_XI + 2];
    const double xn = x0 * n0 + x1 * n1 + x2 * n2;
    if (xn != 0.0) {
        const double l0 = x0 * x0 + x1 * x1 + x2 * x2;
        x0 -= xn * n0;
        x1 -= xn * n1;
        x2 -= xn * n2;
        const double xn2 = xn * xn;
        double q;
        if (xn2 < 1e-5 * l0) {
            const double rho = xn2 / l0;
            q = 1.0 + rho * (0.5 + rho * (0.375 + rho * 0.3125));
        } else {
            const double l1 = x0 * x0 + x1 * x1 + x2 * x2;
            q = l1 > 0.0 ? sqrt(l0 / l1) : 1.0;
        }
        x0 *= q;
        x1 *= q;
        x2 *= q;
    }
    x0 += vt0 * dt;
    x1 += vt1 * dt;
    x2 += vt2 * dt;
    const double St = c->kt * sRd;
    const double gt = c->ct * s;
    double ft0 = -St * x0 - gt * vt0, ft1 = -St * x1 - gt * vt1, ft2_ = -St * x2 - gt * vt2;
    const double ft2 = ft0 * ft0 + ft1 * ft1 + ft2_ * ft2_;
    const double fmax = c->mu_s * fn;
    double Ps = 0.0;
    if (ft2 > fmax * fmax) { /* gross sliding: |F_t| = mu_s F_n, carried by the spring */
        const double q = fmax / sqrt(ft2);
        const double iSt = 1.0 / St; /* St > 0: d > 0 */
        ft0 *= q;
        ft1 *= q;
        ft2_ *= q;
        x0 = -ft0 * iSt;
        x1 = -ft1 * iSt;
        x2 = -ft2_ * iSt;
        Ps = -(ft0 * vt0 + ft1 * vt1 + ft2_ * vt2); /* sliding work */
        P += Ps;
    } else {
        P += gt * (vt0 * vt0 + vt1 * vt1 + vt2 * vt2);
    }
    h[DEM_H_XI] = x0;
    h[DEM_H_XI + 1] = x1;
    h[DEM_H_XI + 2] = x2;

    out->F[0] = -fn * n0 + ft0;
    out->F[1] = -fn * n1 + ft1;
    out->F[2] = -fn * n2 + ft2_;
    /* torque of the tangential force about each centre: lever l*n from i, -l*n from j */
    const double c0 = n1 * ft2_ - n2 * ft1, c1 = n2 * ft0 - n0 * ft2_, c2 = n0 * ft1 - n1 * ft0;
    const double li = g->li, lj = g->lj;
    double ti0 = li * c0, ti1 = li * c1, ti2 = li * c2;
    double tj0 = lj * c0, tj1 = lj * c1, tj2 = lj * c2;

    /* rolling resistance: the pair's model (rolling/rolling.h) on the normal force */
    if (c->roll) {
        double ti[3] = {ti0, ti1, ti2}, tj[3] = {tj0, tj1, tj2};
        P += c->roll->torque(c, g, sRd, fn, h, dt, ti, tj);
        ti0 = ti[0], ti1 = ti[1], ti2 = ti[2];
        tj0 = tj[0], tj1 = tj[1], tj2 = tj[2];
    }
    out->Ti[0] = ti0;
    out->Ti[1] = ti1;
    out->Ti[2] = ti2;
    out->Tj[0] = tj0;
    out->Tj[1] = tj1;
    out->Tj[2] = tj2;
    out->fn = fn;
    out->Pdiss = P;
    out->Pslide = Ps;
}

/* Evaluate one contact over a step dt, updating its history h (DEM_HIST doubles). For many
 * contacts of one material pair, derive the constants once (dem_hm_coef_of) and call
 * dem_hm_eval_coef: this wrapper pays two square roots per call for them. */
static inline void dem_hm_eval(const dem_pair_rec *restrict pp, const dem_cgeom *restrict g,
                               double *restrict h, double dt, dem_cforce *restrict out)
{
    dem_hm_coef c;
    dem_hm_coef_of(pp, &c);
    dem_hm_eval_coef(&c, g, h, dt, out);
}

#endif
