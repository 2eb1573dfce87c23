/* The belt's path (drive_impl.h, drive_path): the reference loop of two legs and two half
 * wraps, the take-up's extra length 2u entered through the smooth step Phi across the boot wrap
 * (drive_path_eval_u), and which span a point lies on. Geometry only: no state, no forces. */
#include "drive_impl.h"

#include <math.h>

#ifndef PHI_WIN
#define PHI_WIN 1.0
#endif

void drive_path_setup(drive_path *pa, double r, double H)
{
    pa->r = r;
    pa->H = H;
    pa->a1 = 0.5 * M_PI * r;
    pa->a2 = pa->a1 + H;
    pa->a3 = pa->a2 + M_PI * r;
    pa->a4 = pa->a3 + H;
    pa->L = pa->a4 + pa->a1;
}

void drive_path_eval(const drive_path *pa, double p, drive_path_pt *o)
{
    double r = pa->r, H = pa->H;
    p = drive_path_reduce(pa, p);
    if (p < pa->a1 || p >= pa->a4) { /* head wrap, angle a from the top towards +x */
        double a = (p < pa->a1 ? p : p - pa->L) / r;
        double s = sin(a), c = cos(a);
        *o = (drive_path_pt){r * s, H + r * c, c, -s, s, c, 0, -s, 0};
    } else if (p < pa->a2) { /* down leg, x = +r, running down */
        double z = H - (p - pa->a1);
        *o = (drive_path_pt){r, z, 0, -1, 1, 0, 1, -1, 0};
    } else if (p < pa->a3) { /* boot wrap, angle b from the +x tangent point */
        double b = (p - pa->a2) / r;
        double s = sin(b), c = cos(b);
        *o = (drive_path_pt){r * c, -r * s, -s, -c, c, -s, 2, -c, 0};
    } else { /* up leg, x = -r, running up */
        double z = p - pa->a3;
        *o = (drive_path_pt){-r, z, 0, 1, 1, 0, 3, 1, 0};
    }
}

void drive_path_eval_u(const drive_path *pa, double s, double u, drive_path_pt *o)
{
    double p = drive_path_reduce(pa, s);
    if (p <= pa->a2 || p >= pa->a3) {
        drive_path_eval(pa, p, o); /* head wrap and legs above the boot region do not move */
        return;
    }
    double Phi, dPhi, r = pa->r;
    drive_phi_eval(pa, p, &Phi, &dPhi);
    double q = p + 2 * u * Phi - pa->a2; /* real arc length from the down-leg end of the reference */
    double J = 1 + 2 * u * dPhi;          /* dq/ds */
    if (q < u) { /* the down leg's extension below z = 0 */
        *o = (drive_path_pt){r, -q, 0, -1, 1, 0, 1, -J, -2 * Phi};
    } else if (q <= u + M_PI * r) { /* the lowered boot wrap */
        double b = (q - u) / r, sb = sin(b), cb = cos(b);
        *o = (drive_path_pt){r * cb, -u - r * sb, -sb, -cb, cb, -sb, 2, -cb * J, -1 - cb * (2 * Phi - 1)};
    } else { /* the up leg's extension */
        *o = (drive_path_pt){-r, q - M_PI * r - 2 * u, 0, 1, 1, 0, 3, J, 2 * Phi - 2};
    }
}

int drive_node_leg(const drive_path *pa, double s)
{
    const double p = drive_path_reduce(pa, s);
    return p >= pa->a1 && p < pa->a2 ? 1 : p >= pa->a3 && p < pa->a4 ? 0 : -1;
}

int drive_path_leg_at(const drive_path *pa, double s, double u, double *z)
{
    drive_path_pt p;
    drive_path_eval_u(pa, s, u, &p);
    if (p.region != 1 && p.region != 3) return -1;
    *z = p.z;
    return p.region == 3 ? 0 : 1;
}

/* Share of a node's length l (centred at p) on the head (which 0) or boot (1) wrap. */
double drive_wrap_share(const drive_path *pa, double p, double l, int which)
{
    p = drive_path_reduce(pa, p);
    double q = which == 0 ? (p < 0.5 * pa->L ? p : p - pa->L) : p - 0.5 * pa->L;
    double hw = pa->a1; /* half the wrap length (180 deg wraps) */
    double ov = fmin(q + 0.5 * l, hw) - fmax(q - 0.5 * l, -hw);
    return ov <= 0 ? 0 : (ov >= l ? 1 : ov / l);
}

/* Phi: smooth step over the boot wrap, unwrapped so that Phi(s + L) = Phi(s) + 1. */
void drive_phi_eval(const drive_path *pa, double s, double *Phi, double *dPhi)
{
    /* The window is the middle PHI_WIN of the boot wrap. The whole wrap (1.0) spreads the
     * extra length 2u over ~20 elements: nodes travelling through the window then shift slowly,
     * which keeps the integrator's steps long (a window of 0.25 cost 3x the run time). The
     * static tensions are the same within 1e-5 either way. */
    double k = floor(s / pa->L), p = s - k * pa->L;
    double w = PHI_WIN * (pa->a3 - pa->a2), b0 = 0.5 * (pa->a2 + pa->a3) - 0.5 * w;
    if (p <= b0) {
        *Phi = k;
        *dPhi = 0;
    } else if (p >= b0 + w) {
        *Phi = k + 1;
        *dPhi = 0;
    } else {
        double x = (p - b0) / w; /* smootherstep: Phi' continuous, so strains are C2 */
        *Phi = k + x * x * x * (x * (6 * x - 15) + 10);
        *dPhi = 30 * x * x * (1 - x) * (1 - x) / w;
    }
}

/* The material point (reference arc length s) that sits at real arc length q with take-up
 * travel u: the root of s + 2u Phi(s) = q (drive_path_eval_u's map). The map is monotone while
 * 1 + 2u Phi' > 0 everywhere (Phi' <= drive_phi_slope_max);
 * then the root lies in [q - 2u, q] for u >= 0 ([q, q - 2u] for u < 0; Phi in [0, 1] on a lap
 * starting at s = 0) and Newton, kept inside that bracket by bisection, finds it to round-off. */
double drive_phi_slope_max(const drive_path *pa)
{
    return 1.875 / (PHI_WIN * (pa->a3 - pa->a2)); /* 30 x^2 (1 - x)^2 / w at x = 1/2 */
}

int drive_path_material_at(const drive_path *pa, double q, double u, double *s_out)
{
    if (!(1 - 2 * fabs(u) * drive_phi_slope_max(pa) > 0)) return 1;
    double lo = fmin(q, q - 2 * u), hi = fmax(q, q - 2 * u), s = q - u;
    for (int it = 0; it < 100; it++) {
        double Phi, dPhi;
        drive_phi_eval(pa, s, &Phi, &dPhi);
        const double f = s + 2 * u * Phi - q;
        if (f == 0) break;
        if (f < 0) lo = s;
        else hi = s;
        double sn = s - f / (1 + 2 * u * dPhi);
        if (!(sn > lo && sn < hi)) sn = 0.5 * (lo + hi);
        const int done = fabs(sn - s) <= 4e-16 * (1 + fabs(q));
        s = sn;
        if (done) break;
    }
    *s_out = s;
    return 0;
}
