/* Virtual tilting-plane tests for sliding and rolling friction (Gelnar & Zegzulka 2019, §6.1:
 * the tangent of the angle at which a plate of glued spheres starts to slide, and at which a
 * plate loaded with 1.1 kg on loose spheres starts to roll).
 *
 * The plane is not turned: gravity is, g = g0 (sin a, 0, -cos a) in the plane's frame. For a
 * tilt raised slowly (over ramp_s >> the contacts' periods, ~0.1 ms) the two are the same test;
 * the inertial terms of a turning plane (w^2 r, dw/dt r ~ 1e-4 g here) are left out.
 *
 * Threshold: the tilt is raised smoothly (1 - cos profile) to a trial angle and held; the plate
 * "moves" when its displacement along the slope exceeds slip_m (default 1e-3 R: ~50 x the
 * elastic tangential deflection of a Hertz-Mindlin contact at the Coulomb limit under a sphere's
 * weight, so elastic creep is not read as sliding). Bisection on tan(a) between a holding and a
 * moving trial gives the threshold. Above it by d the plate accelerates at ~ g d, so a hold of
 * t_h detects d >= 2 slip_m / (g t_h^2) (slide: 3.8e-4, roll: 3.8e-5 for the defaults): that is the bias floor of
 * the result, well under the 2 % stated for the tests.
 *
 * Sliding plate. The DEM has no clumps, so the "plate of glued spheres" is a rigid group of
 * spheres kept so by a constraint: after every step each sphere of the group gets the group's
 * mean velocity (momentum-conserving projection: same masses) and zero spin. The group then
 * translates as one body and never rolls, which is what gluing spheres into a plate does in the
 * lab. (Rejected: a single sphere with rolling locked by a huge mu_r changes the pair under test
 * and, with the constant-torque law, chatters about w = 0; a part cannot be the plate because
 * parts do not collide with parts.) With Coulomb friction the threshold is tan a = mu_s for any
 * number of spheres and any load.
 *
 * Rolling plate. The loaded plate is a rigid part (an infinite plane facing down, of the wall
 * material, mass load_kg, translation only), integrated here by velocity Verlet from the DEM's
 * load on it, resting on loose spheres on a base plane of the wall material. Rolling without
 * slip, a sphere advancing dx turns by dx/R relative to base and plate, and the plate advances
 * 2 dx. With the type-A law (M_r = mu_r R F_n against the relative spin, eq 2.15) at both
 * contacts, virtual work gives M g sin a 2dx + m g sin a dx = mu_r (N_top + N_bottom) dx with
 * N_top = M g cos a, N_bottom = (M + m) g cos a, so the threshold is tan a = mu_r for any load
 * and number of spheres (provided mu_s > mu_r so that nothing slides). The spheres start at
 * their static Hertz compression under the load, and the plate's motion normal to the plane gets
 * a critical dashpot: the contact damping is scaled to the sphere's mass (a part is infinitely
 * massive to the contact law), which leaves the 1.1 kg plate's bounce on the spheres almost
 * undamped (damping ratio ~ sqrt(m/M) ~ 1 %), while the lab plate sits still. The measured
 * direction, along the slope, has no added damping. */
#include <mdl/labtest.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>

#include "labtest_impl.h"

#define MAX_GROUP 16

mdl_lab_tilt_opts mdl_lab_tilt_default(void)
{
    mdl_lab_tilt_opts o;
    memset(&o, 0, sizeof o);
    o.tan_lo = 0.0;
    o.tan_hi = 1.2;
    o.tol = 1e-3;
    o.ramp_s = 0.015;
    o.hold_s = 0.04;
    o.slip_m = 0.0; /* 0: 1e-3 R (slide), 1e-4 R (roll) */
    o.n_spheres = 3;
    o.load_kg = 0.0;
    return o;
}

enum { TILT_SLIDE, TILT_ROLL };

/* Position k of a group of n spheres spaced by `pitch` on a square grid. */
static void grid_xy(int k, int n, double pitch, double *x, double *y)
{
    int cols = (int)ceil(sqrt((double)n));
    *x = pitch * (k % cols);
    *y = pitch * (k / cols);
}

/* Hertz overlap of a sphere of radius R on a flat of the pair's E* under force F. */
static double hertz_overlap(const dem_material *a, const dem_material *b, double R, double F)
{
    double Ea = a->E_Pa > 0 ? a->E_Pa : 2.0 * a->G_Pa * (1.0 + a->nu);
    double Eb = b->E_Pa > 0 ? b->E_Pa : 2.0 * b->G_Pa * (1.0 + b->nu);
    double Es = 1.0 / ((1.0 - a->nu * a->nu) / Ea + (1.0 - b->nu * b->nu) / Eb);
    /* F = 4/3 E* sqrt(R) d^(3/2)  (eq 2.2)  =>  d = (3 F / (4 E* sqrt R))^(2/3) */
    return pow(3.0 * F / (4.0 * Es * sqrt(R)), 2.0 / 3.0);
}

/* One trial: tilt to atan(tan_a), report whether the plate moved and how far [m]. */
static int tilt_trial(mdl_ctx *m, const mdl_lab_setup *s, const mdl_lab_tilt_opts *o, int kind,
                      double tan_a, int *moved, double *disp_m)
{
    const char *test = kind == TILT_SLIDE ? "slide" : "roll";
    const double g0 = DEM_GRAVITY_EARTH_M_S2, R = s->radius_m;
    const double a_target = atan(tan_a);
    const int n = o->n_spheres;
    double slip = o->slip_m > 0 ? o->slip_m : (kind == TILT_SLIDE ? 1e-3 : 1e-4) * R;
    if (o->slip_m <= 0 && kind == TILT_SLIDE) {
        /* A soft sphere (G scaled down, as the machine cases run) deflects elastically by
         * delta_t = mu F_n / k_t at the Coulomb limit, k_t = 8 G* sqrt(R delta_n) (Mindlin),
         * delta_t ~ G^(-2/3): at G/100 more than 1e-3 R, and the plate was read as sliding
         * at three quarters of mu_s. The threshold is kept at >= 12 delta_t (measured: 2e-3 R
         * at G/100 reads mu_s = 0.40 as 0.40039, as at full G; 1e-2 R reads 0.40352). */
        const dem_material *a = &s->particle, *b = &s->wall;
        const double Ga = a->G_Pa > 0 ? a->G_Pa : a->E_Pa / (2.0 * (1.0 + a->nu));
        const double Gb = b->G_Pa > 0 ? b->G_Pa : b->E_Pa / (2.0 * (1.0 + b->nu));
        const double Gs = 1.0 / ((2.0 - a->nu) / Ga + (2.0 - b->nu) / Gb);
        const double mp = s->particle.density_kg_m3 * 4.0 / 3.0 * M_PI * R * R * R;
        const double Fn = mp * g0, dn = hertz_overlap(a, b, R, Fn);
        const double kt = 8.0 * Gs * sqrt(R * dn);
        slip = fmax(slip, 12.0 * o->tan_hi * Fn / kt);
    }
    dem_ctx *d = NULL;
    lab_mats mt;
    int rc = lab_ctx_create(m, s, 0.5, &d, &mt);
    if (rc) return rc;
    const double up[3] = {0, 0, 1}, down[3] = {0, 0, -1}, o3[3] = {0, 0, 0};
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    int base, plate = -1;
    int64_t ids[MAX_GROUP];
    double mass_p = s->particle.density_kg_m3 * 4.0 / 3.0 * M_PI * R * R * R;
    /* Static compression: slide -- the sphere's weight; roll -- the plate's share on top, plus
     * the sphere's weight at the bottom. */
    const int has_plate = kind == TILT_ROLL && o->load_kg > 0;
    double F_top = has_plate ? o->load_kg * g0 / n : 0.0;
    double d_bot = hertz_overlap(&s->particle, &s->wall, R, F_top + mass_p * g0);
    double d_top = F_top > 0 ? hertz_overlap(&s->particle, &s->wall, R, F_top) : 0.0;
    double zc = R - d_bot;
    double pitch = kind == TILT_SLIDE ? 2.5 * R : 4.0 * R;
    rc = dem_part_create_plane(d, o3, up, mt.mw, &base);
    for (int k = 0; k < n && !rc; k++) {
        dem_particle p = {.radius_m = R, .material = mt.mp};
        grid_xy(k, n, pitch, &p.x_m[0], &p.x_m[1]);
        p.x_m[2] = zc;
        rc = dem_particle_add(d, &p, 0, &ids[k]);
    }
    double xp[3] = {0, 0, zc + R - d_top}, vp[3] = {0, 0, 0}, ap[3] = {0, 0, 0};
    if (!rc && has_plate) {
        rc = dem_part_create_plane(d, o3, down, mt.mw, &plate);
        if (!rc) rc = dem_part_set_pose(d, plate, xp, I);
    }
    if (!rc) rc = dem_ctx_init(d);
    if (rc) {
        rc = lab_dem_fail(m, d, rc, test, "set-up");
        dem_ctx_free(&d);
        return rc;
    }
    const double dt = dem_ctx_get_dt(d);
    /* Critical dashpot on the plate's normal motion: the plate on n columns of two Hertz
     * contacts in series, each of tangent stiffness 3/2 F / d. */
    double c_z = 0.0;
    if (has_plate) {
        double k_col = 1.0 / (1.0 / (1.5 * F_top / d_top) + 1.0 / (1.5 * (F_top + mass_p * g0) / d_bot));
        c_z = 2.0 * sqrt(n * k_col * o->load_kg);
    }
    const double settle_s = has_plate ? 0.01 : 0.005;
    const long n_settle = (long)ceil(settle_s / dt);
    const long n_ramp = (long)ceil(o->ramp_s / dt), n_hold = (long)ceil(o->hold_s / dt);
    double x0 = 0.0; /* along-slope position at the start of the ramp */
    *moved = 0;
    *disp_m = 0.0;
    /* The plate starts at rest at its static equilibrium (ap = 0). */
    for (long k = 0; k < n_settle + n_ramp + n_hold; k++) {
        double a = 0.0;
        if (k >= n_settle + n_ramp)
            a = a_target;
        else if (k >= n_settle)
            a = a_target * 0.5 * (1.0 - cos(M_PI * (double)(k - n_settle) / (double)n_ramp));
        double g[3] = {g0 * sin(a), 0.0, -g0 * cos(a)};
        dem_ctx_set_gravity(d, g);
        if (has_plate) {
            /* velocity Verlet, first half: pose and predicted velocity at t + dt */
            for (int i = 0; i < 3; i++) xp[i] += vp[i] * dt + 0.5 * ap[i] * dt * dt;
            double vpred[3] = {vp[0] + ap[0] * dt, vp[1] + ap[1] * dt, vp[2] + ap[2] * dt};
            double w0[3] = {0, 0, 0};
            if ((rc = dem_part_set_pose(d, plate, xp, I)) ||
                (rc = dem_part_set_velocity(d, plate, vpred, w0)))
                break;
        }
        if ((rc = dem_ctx_step(d, 1))) break;
        double xs = 0.0;
        if (kind == TILT_SLIDE) {
            double vm[3] = {0, 0, 0}, xm = 0.0;
            dem_particle q[MAX_GROUP];
            for (int i = 0; i < n; i++) {
                dem_particle_get(d, ids[i], &q[i]);
                for (int c = 0; c < 3; c++) vm[c] += q[i].v_m_s[c] / n;
                xm += q[i].x_m[0] / n;
            }
            const double w0[3] = {0, 0, 0};
            for (int i = 0; i < n && !rc; i++) rc = dem_particle_set_velocity(d, ids[i], vm, w0);
            if (rc) break;
            xs = xm;
        } else if (has_plate) {
            double F[3], T[3];
            dem_part_get_load(d, plate, F, T);
            double vpred_z = vp[2] + ap[2] * dt;
            double an[3] = {g[0] + F[0] / o->load_kg, g[1] + F[1] / o->load_kg,
                            g[2] + (F[2] - c_z * vpred_z) / o->load_kg};
            for (int i = 0; i < 3; i++) {
                vp[i] += 0.5 * (ap[i] + an[i]) * dt;
                ap[i] = an[i];
            }
            xs = xp[0];
        } else {
            dem_particle q;
            dem_particle_get(d, ids[0], &q);
            xs = q.x_m[0];
        }
        if (k == n_settle - 1) x0 = xs;
        if (k >= n_settle) {
            double dx = xs - x0;
            if (dx > *disp_m) *disp_m = dx;
            if (dx > slip) {
                *moved = 1;
                break;
            }
        }
    }
    if (rc) rc = lab_dem_fail(m, d, rc, test, "run");
    dem_ctx_free(&d);
    return rc;
}

static int tilt_eval(mdl_ctx *m, const mdl_lab_setup *s, const mdl_lab_tilt_opts *oin, int kind,
                     mdl_lab_tilt_result *out)
{
    const char *test = kind == TILT_SLIDE ? "slide" : "roll";
    mdl_lab_tilt_opts o = oin ? *oin : mdl_lab_tilt_default();
    if (o.n_spheres < 1 || o.n_spheres > MAX_GROUP)
        return MDL_FAIL(m, MDL_E_INPUT, "%s test: n_spheres = %d: must be in 1..%d", test,
                        o.n_spheres, MAX_GROUP);
    if (!(o.tan_lo >= 0 && o.tan_hi > o.tan_lo && o.tan_hi < 10))
        return MDL_FAIL(m, MDL_E_INPUT, "%s test: bracket tan [%g, %g]: need 0 <= lo < hi < 10",
                        test, o.tan_lo, o.tan_hi);
    if (!(o.tol > 0 && o.ramp_s > 0 && o.hold_s > 0 && o.slip_m >= 0))
        return MDL_FAIL(m, MDL_E_INPUT, "%s test: tol, ramp_s, hold_s must be > 0, slip_m >= 0",
                        test);
    if (kind == TILT_ROLL && !(o.load_kg >= 0))
        return MDL_FAIL(m, MDL_E_INPUT, "roll test: load_kg = %g: must be >= 0", o.load_kg);
    double lo = o.tan_lo, hi = o.tan_hi, disp;
    int moved, rc, runs = 0;
    if ((rc = tilt_trial(m, s, &o, kind, hi, &moved, &disp))) return rc;
    runs++;
    if (!moved)
        return MDL_FAIL(m, MDL_E_INPUT, "%s test: the plate does not move at tan = %g (moved %g m)",
                        test, hi, disp);
    if (lo > 0) {
        if ((rc = tilt_trial(m, s, &o, kind, lo, &moved, &disp))) return rc;
        runs++;
        if (moved)
            return MDL_FAIL(m, MDL_E_INPUT, "%s test: the plate already moves at tan = %g", test,
                            lo);
    }
    while (hi - lo > o.tol * (hi + lo) && runs < 60) {
        double mid = 0.5 * (lo + hi);
        if ((rc = tilt_trial(m, s, &o, kind, mid, &moved, &disp))) return rc;
        runs++;
        if (moved)
            hi = mid;
        else
            lo = mid;
    }
    out->tan_angle = 0.5 * (lo + hi);
    out->angle_rad = atan(out->tan_angle);
    out->resolution = 0.5 * (hi - lo);
    out->runs = runs;
    return MDL_OK;
}

int mdl_labtest_slide_eval(mdl_ctx *m, const mdl_lab_setup *s, const mdl_lab_tilt_opts *o,
                           mdl_lab_tilt_result *out)
{
    return tilt_eval(m, s, o, TILT_SLIDE, out);
}

int mdl_labtest_roll_eval(mdl_ctx *m, const mdl_lab_setup *s, const mdl_lab_tilt_opts *o,
                          mdl_lab_tilt_result *out)
{
    return tilt_eval(m, s, o, TILT_ROLL, out);
}
