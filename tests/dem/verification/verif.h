/* tests/dem/verification/verif.h: shared set-up and measurement for the DEM verification tests
 * (Chung & Ooi 2011, Ai et al. 2011, conservation, determinism). Public dem headers only
 * (docs/style.md §8: verification tests use the published interface).
 *
 * Closed forms used by several tests:
 *   Hertz elastic impact (Johnson 1985, §11.4), relative normal speed v:
 *     d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),  F_max = 4/3 E* sqrt(R*) d_max^(3/2),
 *     t_c   = 2 (d_max / v) * int_0^1 dx / sqrt(1 - x^(5/2))
 *           = 2 (d_max / v) * (2/5) B(2/5, 1/2) = 2.9432 d_max / v
 *   (the "2.87 (m*^2/(R* E*^2 v))^(1/5)" of the literature is this with 2.94 rounded).
 *   Rigid-body impulse in gross sliding (Maw, Barber & Fawcett 1976; Chung & Ooi 2011 §3):
 *     normal impulse J_n = m* (1 + e) v_n, tangential impulse J_t = mu J_n against the slip,
 *     valid while the slip does not stop, i.e. |v_slip| >= 7/2 mu (1 + e) v_n for solid
 *     spheres (the slip changes by J_t (1/m_i + R_i^2/I_i + ...) = 7/2 mu (1+e) v_n).
 *
 * A "rigid" part material: the Chung & Ooi plane is rigid. In the case files (tests/dem/cases)
 * the plane's material is the sphere's with E x 1000 (the loader accepts E <= 1e15 Pa and
 * rho <= 1e6 kg/m3): E* within 1e-3 of E/(1-nu^2); the cases give a fixed dt_s (0.019 of the
 * sphere's Rayleigh step), so dt does not depend on whether the step check counts wall-only
 * materials (whose Rayleigh step is sqrt(1000) shorter). The set-ups
 * built in C here (rolling, gas) use E x 1e6 and scale the wall's density by the same 1e6, so
 * that its Rayleigh step equals the sphere's. (A part has no mass; its density is unused.) */
#ifndef ELEVSIM_TESTS_DEM_VERIF_H
#define ELEVSIM_TESTS_DEM_VERIF_H

#include <dem/dem.h>
#include <dem/part.h>
#include <mdl/ctx.h>
#include <mdl/dem_case.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

/* A material of Chung & Ooi (2011), Table 1 (values in the test that uses it). */
typedef struct {
    const char *name;
    double E_Pa, nu, rho_kg_m3;
} vf_material;

static inline double vf_estar2(const vf_material *a, const vf_material *b)
{
    return 1.0 / ((1 - a->nu * a->nu) / a->E_Pa + (1 - b->nu * b->nu) / b->E_Pa);
}

static inline double vf_sphere_mass(double rho, double R)
{
    return rho * 4.0 / 3.0 * M_PI * R * R * R;
}

/* Hertz closed forms (see the file comment). */
static inline double vf_hertz_dmax(double m_star, double R_star, double E_star, double v)
{
    return pow(15.0 * m_star * v * v / (16.0 * E_star * sqrt(R_star)), 0.4);
}
static inline double vf_hertz_fmax(double R_star, double E_star, double dmax)
{
    return 4.0 / 3.0 * E_star * sqrt(R_star) * dmax * sqrt(dmax);
}
static inline double vf_hertz_tc(double dmax, double v)
{
    /* int_0^1 (1 - x^(5/2))^(-1/2) dx = (2/5) Gamma(2/5) Gamma(1/2) / Gamma(9/10) = 1.47162 */
    const double I = 0.4 * tgamma(0.4) * sqrt(M_PI) / tgamma(0.9);
    return 2.0 * I * dmax / v;
}

/* A context with zero gravity, the given dt fraction of the Rayleigh step and largest impact
 * speed. Aborts the test (exit 2) on an API failure: a set-up error is not a physics result. */
static inline void vf_ok(dem_ctx *ctx, int rc, const char *what)
{
    if (rc != DEM_OK) {
        printf("FAIL set-up: %s: %s (%s)\n", what, dem_strerror(rc),
               ctx ? dem_ctx_errmsg(ctx) : "");
        exit(2);
    }
}

static inline dem_ctx *vf_ctx(double dt_fraction, double v_max)
{
    dem_ctx *ctx = NULL;
    vf_ok(NULL, dem_ctx_create(&ctx), "dem_ctx_create");
    const double g0[3] = {0, 0, 0};
    vf_ok(ctx, dem_ctx_set_gravity(ctx, g0), "gravity");
    vf_ok(ctx, dem_ctx_set_dt_fraction(ctx, dt_fraction), "dt fraction");
    vf_ok(ctx, dem_ctx_set_max_impact_speed(ctx, v_max), "max impact speed");
    return ctx;
}

static inline int vf_add_material(dem_ctx *ctx, const vf_material *m, double stiffen)
{
    dem_material d = {.name = m->name,
                      .density_kg_m3 = m->rho_kg_m3 * stiffen,
                      .E_Pa = m->E_Pa * stiffen,
                      .nu = m->nu};
    int id = -1;
    vf_ok(ctx, dem_material_add(ctx, &d, &id), m->name);
    return id;
}

static inline void vf_set_pair(dem_ctx *ctx, int a, int b, double e, double mu_s, double mu_r,
                               const char *rolling)
{
    dem_pair p = dem_pair_default();
    p.restitution = e;
    p.mu_s = mu_s;
    p.mu_r = mu_r;
    p.rolling = rolling;
    vf_ok(ctx, dem_pair_set(ctx, a, b, &p), "pair");
}

static inline int64_t vf_add_sphere(dem_ctx *ctx, int mat, double R, const double x[3],
                                    const double v[3], const double w[3])
{
    dem_particle p = {.radius_m = R, .material = mat};
    for (int k = 0; k < 3; k++) {
        p.x_m[k] = x[k];
        p.v_m_s[k] = v ? v[k] : 0.0;
        p.w_rad_s[k] = w ? w[k] : 0.0;
    }
    int64_t id = 0;
    vf_ok(ctx, dem_particle_add(ctx, &p, 1, &id), "particle");
    return id;
}

static inline dem_particle vf_get(const dem_ctx *ctx, int64_t id)
{
    dem_particle p;
    if (dem_particle_get(ctx, id, &p) != DEM_OK) {
        printf("FAIL set-up: particle %lld vanished\n", (long long)id);
        exit(2);
    }
    return p;
}

/* Force of the last evaluation on a particle (view fx/fy/fz; the view is in solver order). */
static inline void vf_force(const dem_ctx *ctx, int64_t id, double F[3])
{
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    for (size_t i = 0; i < v.n; i++)
        if (v.id[i] == id) {
            F[0] = v.fx[i];
            F[1] = v.fy[i];
            F[2] = v.fz[i];
            return;
        }
    F[0] = F[1] = F[2] = NAN;
}

/* One impact, sampled every step: gap(t) < 0 is overlap. */
typedef struct {
    double dmax, fmax; /* largest overlap [m] and normal force [N] seen */
    double t0, t1;     /* contact start and end [s], linear interpolation of the gap */
    long steps;        /* steps in contact */
    int done;          /* 1 when the bodies separated after touching */
} vf_impact;

/* The gap and the normal force magnitude now. */
typedef void (*vf_probe)(const dem_ctx *ctx, void *user, double *gap, double *fn);

/* Step until the bodies have touched and separated (or max_steps). */
static inline vf_impact vf_run_impact(dem_ctx *ctx, vf_probe probe, void *user, long max_steps)
{
    vf_impact r = {0, 0, -1, -1, 0, 0};
    double gap_prev, fn;
    probe(ctx, user, &gap_prev, &fn);
    double t_prev = dem_ctx_get_time(ctx);
    for (long s = 0; s < max_steps; s++) {
        vf_ok(ctx, dem_ctx_step(ctx, 1), "step");
        double gap, t = dem_ctx_get_time(ctx);
        probe(ctx, user, &gap, &fn);
        if (gap < 0) {
            if (r.t0 < 0) r.t0 = t_prev + (t - t_prev) * gap_prev / (gap_prev - gap);
            r.steps++;
            if (-gap > r.dmax) r.dmax = -gap;
            if (fn > r.fmax) r.fmax = fn;
        } else if (r.t0 >= 0) {
            r.t1 = t_prev + (t - t_prev) * gap_prev / (gap_prev - gap);
            r.done = 1;
            break;
        }
        gap_prev = gap;
        t_prev = t;
    }
    return r;
}

/* Two spheres a, b: gap = |x_b - x_a| - R_a - R_b; fn = |F on a| projected on the centre line. */
typedef struct {
    int64_t a, b;
} vf_pair_ids;

static inline void vf_probe_pair(const dem_ctx *ctx, void *user, double *gap, double *fn)
{
    const vf_pair_ids *ids = user;
    dem_particle pa = vf_get(ctx, ids->a), pb = vf_get(ctx, ids->b);
    double d[3] = {pb.x_m[0] - pa.x_m[0], pb.x_m[1] - pa.x_m[1], pb.x_m[2] - pa.x_m[2]};
    double dist = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    *gap = dist - pa.radius_m - pb.radius_m;
    double F[3];
    vf_force(ctx, ids->a, F);
    *fn = fabs((F[0] * d[0] + F[1] * d[1] + F[2] * d[2]) / dist);
}

/* A sphere and the plane z = 0 (normal +z): gap = z - R; fn = |F_z| on the sphere. */
static inline void vf_probe_floor(const dem_ctx *ctx, void *user, double *gap, double *fn)
{
    const int64_t *id = user;
    dem_particle p = vf_get(ctx, *id);
    *gap = p.x_m[2] - p.radius_m;
    double F[3];
    vf_force(ctx, *id, F);
    *fn = fabs(F[2]);
}

/* Tiny deterministic RNG for set-ups (splitmix64): the tests must not depend on libc rand(). */
static inline double vf_uniform(unsigned long long *s)
{
    unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

/* A body for the rigid-body impulse solution: a solid sphere, or a fixed wall (inv_m = 0). */
typedef struct {
    double v[3], w[3];
    double R, inv_m, inv_I;
} vf_body;

static inline void vf_cross(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* Gross-sliding impact of a on b (normal n from a's centre towards b): applies the impulses
 * J_n = m* (1 + e) v_n and mu J_n against the initial slip (see the file comment) to a and b.
 * Returns the ratio of the initial slip speed to the slip change 7/2 mu (1+e) v_n: > 1 means
 * the slip never stops, i.e. the gross-sliding solution applies. */
static inline double vf_sliding_impulse(vf_body *a, vf_body *b, const double n[3], double e,
                                        double mu)
{
    double ca[3], cb[3], la[3] = {a->R * n[0], a->R * n[1], a->R * n[2]};
    double lb[3] = {-b->R * n[0], -b->R * n[1], -b->R * n[2]};
    vf_cross(a->w, la, ca);
    vf_cross(b->w, lb, cb);
    double slip[3], vn = 0, sn = 0;
    for (int k = 0; k < 3; k++) {
        vn += (a->v[k] - b->v[k]) * n[k];
        slip[k] = a->v[k] + ca[k] - b->v[k] - cb[k];
    }
    for (int k = 0; k < 3; k++)
        sn += slip[k] * n[k];
    for (int k = 0; k < 3; k++)
        slip[k] -= sn * n[k];
    const double s = sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
    const double m_star = 1.0 / (a->inv_m + b->inv_m);
    const double Jn = m_star * (1 + e) * vn;
    double P[3]; /* impulse on a */
    for (int k = 0; k < 3; k++)
        P[k] = -Jn * n[k] - (s > 0 ? mu * Jn * slip[k] / s : 0.0);
    double ta[3], tb[3];
    vf_cross(la, P, ta);
    double mP[3] = {-P[0], -P[1], -P[2]};
    vf_cross(lb, mP, tb);
    for (int k = 0; k < 3; k++) {
        a->v[k] += P[k] * a->inv_m;
        a->w[k] += ta[k] * a->inv_I;
        b->v[k] -= P[k] * b->inv_m;
        b->w[k] += tb[k] * b->inv_I;
    }
    const double dslip =
        mu * Jn * (a->inv_m + b->inv_m + a->R * a->R * a->inv_I + b->R * b->R * b->inv_I);
    return s / dslip;
}

static inline vf_body vf_body_of(const dem_particle *p, double rho)
{
    const double m = vf_sphere_mass(rho, p->radius_m);
    vf_body b = {
        .R = p->radius_m, .inv_m = 1.0 / m, .inv_I = 1.0 / (0.4 * m * p->radius_m * p->radius_m)};
    memcpy(b.v, p->v_m_s, sizeof b.v);
    memcpy(b.w, p->w_rad_s, sizeof b.w);
    return b;
}

/* ---- Chung & Ooi cases as case files (tests/dem/cases, docs/case-format.md) ---- */

#ifndef VF_CASE_DIR
#define VF_CASE_DIR "tests/dem/cases"
#endif

typedef struct {
    mdl_ctx *m;
    mdl_dem_case *c;
    dem_ctx *ctx;
} vf_case;

/* Load tests/dem/cases/<file> through the case loader (mdl/dem_case.h): the YAML is the declared
 * set-up; a test may then change velocities or pairs through the public dem API (sweeps). */
static inline vf_case vf_case_open(const char *file)
{
    vf_case k = {0};
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", VF_CASE_DIR, file);
    if (mdl_ctx_create(&k.m) != MDL_OK || mdl_dem_case_open(k.m, path, &k.c) != MDL_OK) {
        printf("FAIL set-up: case %s: %s\n", path, k.m ? mdl_ctx_errmsg(k.m) : "no mdl_ctx");
        exit(2);
    }
    k.ctx = mdl_dem_case_get_ctx(k.c);
    return k;
}

static inline void vf_case_init(vf_case *k)
{
    if (mdl_dem_case_init(k->m, k->c) != MDL_OK) {
        printf("FAIL set-up: init %s: %s\n", mdl_dem_case_get_name(k->c), mdl_ctx_errmsg(k->m));
        exit(2);
    }
}

static inline void vf_case_close(vf_case *k)
{
    mdl_dem_case_close(&k->c);
    mdl_ctx_free(&k->m);
    k->ctx = NULL;
}

static inline int vf_material_id(const dem_ctx *ctx, const char *name)
{
    int id = -1;
    if (dem_material_find(ctx, name, &id) != DEM_OK) {
        printf("FAIL set-up: material %s not in the case\n", name);
        exit(2);
    }
    return id;
}

/* The case file must declare the paper's values: the material as the test's table says. */
static inline void vf_expect_material(const dem_ctx *ctx, const vf_material *want)
{
    dem_material got;
    dem_material_get(ctx, vf_material_id(ctx, want->name), &got);
    char what[128];
    snprintf(what, sizeof what, "case declares %s: E, nu, rho of Chung & Ooi Table 1", want->name);
    EXPECT_TRUE(fabs(got.E_Pa / want->E_Pa - 1) < 1e-12 && got.nu == want->nu &&
                    got.density_kg_m3 == want->rho_kg_m3,
                what);
}

/* Set the interaction of materials a and b as the cases do (rolling none), e.g. to sweep e. */
static inline void vf_case_pair(dem_ctx *ctx, const char *a, const char *b, double e, double mu)
{
    vf_set_pair(ctx, vf_material_id(ctx, a), vf_material_id(ctx, b), e, mu, 0.0, "none");
}

#endif
