/* JKR pull-off of two equal spheres against Johnson, Kendall & Roberts (1971): the spheres are
 * driven together at a constant relative speed to an overlap, then apart, with no damping and
 * no friction, so the normal force follows the JKR curve of the law (dem/src/contact/jkr.c).
 * Checked against the closed forms with w the work of adhesion and R* = R/2:
 *   most tensile force on the way out       F_c = 3/2 pi w R*             (load-control pull-off)
 *   force at first touch                    -8/9 F_c                      (delta = 0)
 *   separation where the neck breaks        -delta_f = 3/4 c (R* c / 4)^(1/3), c^2 = 2 pi w / E*
 * Tolerances: F_c 0.1 % (the curve is flat at its minimum, sampled every 4.3 nm of travel);
 * first touch 1 %, break separation 1 % (one step of travel is 0.5 % of it). (The force at the
 * break, -5/9 F_c, is not checked: the curve is vertical there, so a sample one step before
 * it is off by the order of sqrt(step / delta_f), 10 %.)
 * The same against a wall (R* = R, the wall of the same material): a sphere driven onto a plane
 * part and onto a flat triangle-mesh part and back, with the same three checks; the neck holds
 * on to the wall beyond touching as it does to a sphere. */
#include <dem/dem.h>
#include <dem/part.h>

#include <math.h>
#include <stdio.h>

#include "check.h"

#define R 1e-3
#define W 0.1
#define V 1e-3 /* relative speed [m/s] */

typedef struct {
    double f_min, f_touch, sep_break;
} pulloff;

/* The drive in and out and what it records: out turns 1 past the overlap `in_m`; returns 1 when
 * the gap has opened to 2 um on the way out (the run is over). */
typedef struct {
    int out, touched;
    double f_prev, sep_prev;
} drive_state;

static int record(pulloff *r, drive_state *q, double fn, double sep, double in_m)
{
    if (!q->touched && fn != 0.0) q->touched = 1, r->f_touch = fn;
    if (fn < r->f_min) r->f_min = fn;
    if (q->out && q->touched && fn == 0.0 && q->f_prev != 0.0 && isnan(r->sep_break))
        r->sep_break = q->sep_prev;
    q->f_prev = fn;
    q->sep_prev = sep;
    if (sep < -in_m) q->out = 1;
    return q->out && sep > 2e-6;
}

/* A context with one soft material whose pair with itself is JKR (work of adhesion W), no
 * damping (e = 1) and no friction; its index in *mat. */
static dem_ctx *jkr_ctx(int *mat)
{
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    dem_material m = {.name = "soft", .density_kg_m3 = 2500, .E_Pa = 1e7, .nu = 0.3};
    dem_material_add(ctx, &m, mat);
    dem_pair p = dem_pair_default();
    p.restitution = 1.0;
    p.mu_s = 0.0;
    p.law = "jkr";
    p.law_param[0] = W;
    if (dem_pair_set(ctx, *mat, *mat, &p)) printf("pair: %s\n", dem_ctx_errmsg(ctx));
    return ctx;
}

static dem_ctx *setup(int64_t id[2])
{
    int mat;
    dem_ctx *ctx = jkr_ctx(&mat);
    const double g0[3] = {0, 0, 0};
    dem_ctx_set_gravity(ctx, g0);
    dem_ctx_set_dt_fraction(ctx, 0.05);
    dem_ctx_set_max_impact_speed(ctx, 0.01);
    dem_particle a = {.x_m = {-R - 5e-7, 0, 0}, .radius_m = R};
    dem_particle b = {.x_m = {R + 5e-7, 0, 0}, .radius_m = R};
    dem_particle_add(ctx, &a, 1, &id[0]);
    dem_particle_add(ctx, &b, 1, &id[1]);
    if (dem_ctx_init(ctx)) printf("init: %s\n", dem_ctx_errmsg(ctx));
    return ctx;
}

/* Drive the pair in to an overlap of 2 um and back out to a gap of 2 um. */
static pulloff run(void)
{
    int64_t id[2];
    dem_ctx *ctx = setup(id);
    pulloff r = {0, NAN, NAN};
    drive_state q = {0};
    for (int s = 0; s < 20000; s++) {
        const double va[3] = {q.out ? -0.5 * V : 0.5 * V, 0, 0}, vb[3] = {-va[0], 0, 0};
        const double w0[3] = {0, 0, 0};
        dem_particle_set_velocity(ctx, id[0], va, w0);
        dem_particle_set_velocity(ctx, id[1], vb, w0);
        dem_ctx_step(ctx, 1);
        dem_particle pa, pb;
        dem_particle_get(ctx, id[0], &pa);
        dem_particle_get(ctx, id[1], &pb);
        const double sep = pb.x_m[0] - pa.x_m[0] - 2 * R; /* -overlap */
        dem_particle_view v;
        dem_particle_get_view(ctx, &v);
        const double fn = id[0] == v.id[0] ? -v.fx[0] : -v.fx[1]; /* on a (left): repulsion > 0 */
        if (record(&r, &q, fn, sep, 2e-6)) break;
    }
    dem_ctx_free(&ctx);
    return r;
}

/* A sphere driven at V/2 onto a wall (plane or a flat two-triangle mesh at z = 0) to an overlap
 * of 1 um and back out to a gap of 2 um. */
static pulloff run_wall(int mesh)
{
    int mat, part;
    dem_ctx *ctx = jkr_ctx(&mat);
    const double g0[3] = {0, 0, 0}, p0[3] = {0, 0, 0}, n[3] = {0, 0, 1};
    if (mesh) {
        const double v[12] = {-0.01, -0.01, 0, 0.01, -0.01, 0, 0.01, 0.01, 0, -0.01, 0.01, 0};
        const int t[6] = {0, 1, 2, 0, 2, 3};
        dem_part_create_trimesh(ctx, v, 4, t, 2, mat, &part);
    } else {
        dem_part_create_plane(ctx, p0, n, mat, &part);
    }
    dem_ctx_set_gravity(ctx, g0);
    dem_ctx_set_dt_fraction(ctx, 0.05);
    dem_ctx_set_max_impact_speed(ctx, 0.01);
    int64_t id;
    dem_particle a = {.x_m = {0.001, 0.002, R + 5e-7}, .radius_m = R};
    dem_particle_add(ctx, &a, 1, &id);
    if (dem_ctx_init(ctx)) printf("init: %s\n", dem_ctx_errmsg(ctx));
    pulloff r = {0, NAN, NAN};
    drive_state q = {0};
    for (int s = 0; s < 40000; s++) {
        const double va[3] = {0, 0, q.out ? 0.5 * V : -0.5 * V}, w0[3] = {0, 0, 0};
        dem_particle_set_velocity(ctx, id, va, w0);
        dem_ctx_step(ctx, 1);
        dem_particle_view v;
        dem_particle_get_view(ctx, &v);
        const double sep = v.z[0] - R, fn = v.fz[0]; /* repulsion > 0 */
        if (record(&r, &q, fn, sep, 1e-6)) break;
    }
    dem_ctx_free(&ctx);
    return r;
}

int main(void)
{
    const double nu = 0.3, Es = 1e7 / (2 * (1 - nu * nu)), Rs = 0.5 * R;
    const double Fc = 1.5 * M_PI * W * Rs, c = sqrt(2 * M_PI * W / Es);
    const double sep_f = 0.75 * c * cbrt(0.25 * Rs * c);
    pulloff r = run();
    printf("F_c = %.6g N, -delta_f = %.6g m\n", Fc, sep_f);
    EXPECT_REL(-r.f_min, Fc, 1e-3, "pull-off force 3/2 pi w R*");
    EXPECT_REL(r.f_touch, -8.0 / 9.0 * Fc, 1e-2, "force at first touch -8/9 F_c");
    EXPECT_REL(r.sep_break, sep_f, 1e-2, "separation at which the neck breaks");
    const double Fw = 1.5 * M_PI * W * R, cw = sqrt(2 * M_PI * W / Es);
    const double sep_w = 0.75 * cw * cbrt(0.25 * R * cw);
    for (int mesh = 0; mesh < 2; mesh++) {
        const char *on = mesh ? "mesh" : "plane";
        pulloff q = run_wall(mesh);
        printf("%s: F_c = %.6g N (got %.6g), -delta_f = %.6g m (got %.6g)\n", on, Fw, -q.f_min,
               sep_w, q.sep_break);
        char what[96];
        snprintf(what, sizeof what, "%s: pull-off force 3/2 pi w R", on);
        EXPECT_REL(-q.f_min, Fw, 1e-3, what);
        snprintf(what, sizeof what, "%s: force at first touch -8/9 F_c", on);
        EXPECT_REL(q.f_touch, -8.0 / 9.0 * Fw, 1e-2, what);
        snprintf(what, sizeof what, "%s: separation at which the neck breaks", on);
        EXPECT_REL(q.sep_break, sep_w, 1e-2, what);
    }
    return check_summary();
}
