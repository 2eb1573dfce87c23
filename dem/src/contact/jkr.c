/* JKR adhesive contact: Johnson, Kendall & Roberts, Proc. R. Soc. Lond. A 324 (1971) 301-313,
 * with the Hertz–Mindlin tangential spring, damping and Coulomb limit of hertz_mindlin.h.
 *
 * With w the work of adhesion (the "surface energy" gamma of the pair, J/m^2) and the contact
 * radius a as parameter (Johnson, Contact Mechanics, 1985, eqs 5.129-5.131):
 *   delta(a) = a^2/R* - sqrt(2 pi w a / E*)
 *   F(a)     = 4 E* a^3 / (3 R*) - sqrt(8 pi w E* a^3)            (repulsion > 0)
 * Writing x = sqrt(a) and c = sqrt(2 pi w / E*), delta fixes a by the quartic
 * x^4 - R* c x - R* delta = 0, of which the contact takes the largest root (Newton from above:
 * the quartic is convex for x > 0, so the iterates fall monotonically onto the root).
 * Under load control the spheres part at the pull-off force F_c = 3/2 pi w R* (contact radius
 * a_c = (9 pi w R*^2 / (8 E*))^(1/3), delta_c = -a_c^2 / (3 R*)); under displacement control
 * the neck holds on to delta_f = -3/4 c x_f, x_f^3 = R* c / 4 (where d delta / d a = 0), at a
 * force of -5/9 F_c. Hysteresis (Thornton & Yin, Powder Technol. 65 (1991) 153-166): a
 * contact forms when the spheres touch (delta >= 0), jumping to F(delta = 0) = -8/9 F_c, and
 * ends when delta < delta_f; the bond flag is kept in the rolling history slot (DEM_H_MR), so
 * this law takes a rolling model without history (cdt or none).
 * The normal and tangential stiffnesses are those of the contact circle, S_n = 2 E* a and
 * S_t = 8 G* a (= Hertz-Mindlin's with a = sqrt(R* delta)); the damping of hertz_mindlin.h
 * with them; the Coulomb limit and the rolling model's torque act on the adhesion-shifted load
 * F + 2 F_c (Thornton & Yin 1991), which is >= F_c > 0 in quasi-static contact.
 * On parts (walls) the same, with R* = R_i: the part contacts test the sphere's radius plus
 * this law's reach (part_contact.c). */
#include <math.h>
#include <stdio.h>

#include "law.h"
#include "rolling/rolling.h"

#define H_BOND DEM_H_MR /* 1 while the contact (the neck) exists */

static void coef(const dem_pair_rec *pp, dem_contact_coef *c)
{
    dem_contact_law_hertz_mindlin.coef(pp, c);
    c->p[0] = pp->law_par[0];
    c->law = &dem_contact_law_jkr;
}

/* c = sqrt(2 pi w / E*) [m^(1/2)], with E* = kn / 2 */
static double c_of(const dem_contact_coef *c) { return sqrt(4.0 * M_PI * c->p[0] / c->hm.kn); }

/* Separation at which the neck breaks, -delta_f = 3/4 c x_f [m] */
static double reach(const dem_contact_coef *c, double R)
{
    const double cc = c_of(c);
    return 0.75 * cc * cbrt(0.25 * R * cc);
}

/* Contact radius a at overlap d >= delta_f: the largest root x^2 of x^4 - R c x - R d = 0.
 * Start at max((2 R |d|)^(1/4), (2 R c)^(1/3)), where x^4 >= R |d| + R c x, i.e. above it. */
static double radius_of(double R, double cc, double d)
{
    double x = fmax(sqrt(sqrt(2.0 * R * fabs(d))), cbrt(2.0 * R * cc));
    for (int it = 0; it < 60; it++) {
        const double x3 = x * x * x, f = x3 * x - R * cc * x - R * d, fp = 4.0 * x3 - R * cc;
        const double dx = f / fp;
        x -= dx;
        if (!(dx > 1e-15 * x)) break;
    }
    return x * x;
}

static void no_contact(double *h, dem_cforce *out)
{
    for (int k = 0; k < DEM_HIST; k++) h[k] = 0.0;
    *out = (dem_cforce){{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.0, 0.0, 0.0};
}

/* Tangential spring of contact radius a: rotate into the tangent plane keeping its length,
 * increment, limit to mu_s L (L the adhesion-shifted load); returns the power dissipated, of
 * which the Coulomb sliding power in *slide (0 in stick). */
static double tangential(const dem_contact_coef *c, const dem_cgeom *g, double a, double s,
                         const double vt[3], double L, double *xi, double dt, double ft[3],
                         double *slide)
{
    const double *n = g->n;
    const double xn = xi[0] * n[0] + xi[1] * n[1] + xi[2] * n[2];
    const double l0 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    for (int k = 0; k < 3; k++) xi[k] -= xn * n[k];
    const double l1 = xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2];
    const double q = l1 > 0.0 ? sqrt(l0 / l1) : 1.0;
    const double St = c->hm.kt * a, gt = c->hm.ct * s;
    for (int k = 0; k < 3; k++) {
        xi[k] = xi[k] * q + vt[k] * dt;
        ft[k] = -St * xi[k] - gt * vt[k];
    }
    const double f2 = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2], fmax = c->hm.mu_s * L;
    *slide = 0.0;
    if (f2 <= fmax * fmax) return gt * (vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    const double r = fmax / sqrt(f2); /* gross sliding: the spring carries mu_s L alone */
    for (int k = 0; k < 3; k++) {
        ft[k] *= r;
        xi[k] = -ft[k] / St;
    }
    *slide = -(ft[0] * vt[0] + ft[1] * vt[1] + ft[2] * vt[2]);
    return *slide;
}

static void eval(const dem_contact_coef *c, const dem_cgeom *g, double *h, double dt,
                 dem_cforce *out)
{
    const double R = g->R_star, d = g->delta, w = c->p[0], cc = c_of(c);
    if ((h[H_BOND] == 0.0 && d < 0.0) || -d > reach(c, R)) {
        no_contact(h, out);
        return;
    }
    h[H_BOND] = 1.0;
    const double a = radius_of(R, cc, d), Es = 0.5 * c->hm.kn, Fc = 1.5 * M_PI * w * R;
    const double fe = 4.0 * Es * a * a * a / (3.0 * R) - 2.0 * Es * cc * a * sqrt(a);
    const double *n = g->n, *vr = g->vrel;
    const double vn = vr[0] * n[0] + vr[1] * n[1] + vr[2] * n[2];
    const double vt[3] = {vr[0] - vn * n[0], vr[1] - vn * n[1], vr[2] - vn * n[2]};
    const double s = sqrt(g->m_star * a); /* damping as hertz_mindlin.h with sqrt(R* d) = a */
    const double fn = fe + c->hm.cn * s * vn, L = fmax(0.0, fn + 2.0 * Fc);
    double ft[3], Ps;
    double P = (fn - fe) * vn + tangential(c, g, a, s, vt, L, h + DEM_H_XI, dt, ft, &Ps);
    const double cr[3] = {n[1] * ft[2] - n[2] * ft[1], n[2] * ft[0] - n[0] * ft[2],
                          n[0] * ft[1] - n[1] * ft[0]};
    for (int k = 0; k < 3; k++) {
        out->F[k] = -fn * n[k] + ft[k];
        out->Ti[k] = g->li * cr[k];
        out->Tj[k] = g->lj * cr[k];
    }
    if (c->hm.roll) P += c->hm.roll->torque(&c->hm, g, a, L, h, dt, out->Ti, out->Tj);
    out->fn = fn;
    out->Pdiss = P;
    out->Pslide = Ps;
}

/* Work of F along the JKR curve from the contact's formation (delta = 0, a_0^3 = c^2 R*^2):
 * with k = 2 E* c, U = Phi(a) - Phi(a_0), Phi(a) = 8 E* a^5/(15 R*^2) - 2k a^(7/2)/(3 R*) +
 * pi w a^2 (the integral of F d delta/da da), plus the tangential spring 1/2 S_t |xi|^2. */
static double energy(const dem_contact_coef *c, double R, double d, const double *h)
{
    if (h[H_BOND] == 0.0 || -d > reach(c, R)) return 0.0;
    const double cc = c_of(c), Es = 0.5 * c->hm.kn, w = c->p[0], k = 2.0 * Es * cc;
    const double a = radius_of(R, cc, d), a0 = cbrt(cc * cc * R * R);
#define PHI(x) (8.0 * Es * pow(x, 5) / (15.0 * R * R) - 2.0 * k * pow(x, 3.5) / (3.0 * R) + \
                M_PI * w * (x) * (x))
    const double U = PHI(a) - PHI(a0);
#undef PHI
    const double *xi = h + DEM_H_XI;
    return U + 0.5 * c->hm.kt * a * (xi[0] * xi[0] + xi[1] * xi[1] + xi[2] * xi[2]);
}

static int check(const dem_pair_rec *pp, char *err, size_t errlen)
{
    if (!pp->roll || !pp->roll->history || !(pp->mu_r > 0.0)) return 0;
    snprintf(err, errlen, "rolling model '%s' keeps a history where this law keeps its bond "
             "(take one without: cdt or none)", pp->roll->name);
    return DEM_E_INPUT;
}

/* The Hertz contact time of the same E*: the adhesion only lengthens a contact. */
static double contact_time(const dem_pair_rec *pp, double m_star, double R_star, double v)
{
    return dem_hertz_contact_time(m_star, R_star, pp->E_star, v);
}

const dem_contact_law dem_contact_law_jkr = {
    "jkr",
    "Johnson-Kendall-Roberts adhesion (pull-off 3/2 pi w R*) on Hertz-Mindlin",
    "Johnson, Kendall & Roberts (1971); Thornton & Yin (1991)",
    1,
    {{"surface_energy_J_m2", 0.0, 0.0, 10.0,
      "work of adhesion w of the pair [J/m^2]: pull-off force 3/2 pi w R*"}},
    check, coef, reach, eval, energy, contact_time};
