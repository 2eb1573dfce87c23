/* The sphere-part contacts run on the OpenMP threads (part_contact.c: each thread evaluates a
 * block of candidates into per-candidate outputs, then one pass sums them in candidate order).
 * Claim: the result does not depend on the thread count at all -- 1 and 2 threads give
 * bit-identical particle states, part loads, per-triangle loads and wear accounts (memcmp),
 * the claim itself.
 * Set-up (ours): 3 mm ABS spheres on a tessellated steel floor (a mesh part with wear), a few
 * of them against a plane wall, six sliding down the side of a standing cylinder and one on top
 * of a box: every part shape, about 130 candidates (the threaded path starts at 64), no
 * particle-particle contact (so that the pair loop's thread-order summation, which differs by
 * rounding between thread counts, plays no part). All move at 0.1 m/s with spin: sliding,
 * history, damping; 3000 steps. */
#include <dem/dem.h>
#include <dem/part.h>
#include <dem/wear.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "parts_common.h"

#define MAXP 256
#define NPART 4

typedef struct {
    size_t n;
    int64_t id[MAXP];
    double s[MAXP][9];
    double F[NPART][6];
    long contacts[NPART];
    double *fn[NPART], *ft[NPART], *W[NPART], *J[NPART];
    size_t nt[NPART];
} state;

static int run(int threads, state *out)
{
    setup s = make_ctx(0.5, 0.4);
    dem_ctx *ctx = s.ctx;
    dem_ctx_set_threads(ctx, threads);
    double *v;
    int *t;
    size_t nv, nt;
    tess_square(10, 4e-3, &v, &nv, &t, &nt); /* +-40 mm */
    int part[NPART], rc = 0;
    rc |= dem_part_create_trimesh(ctx, v, nv, t, nt, s.steel, &part[0]);
    free(v);
    free(t);
    const double pw[3] = {37.99e-3, 0, 0}, nw[3] = {-1, 0, 0};
    rc |= dem_part_create_plane(ctx, pw, nw, s.steel, &part[1]);
    rc |= dem_part_create_cylinder(ctx, 5e-3, 30e-3, s.steel, &part[2]);
    const double pc[3] = {0, 0, 15e-3}, I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    rc |= dem_part_set_pose(ctx, part[2], pc, I);
    const double hb[3] = {4e-3, 4e-3, 4e-3}, pb[3] = {24.5e-3, 24.5e-3, 4e-3};
    rc |= dem_part_create_box(ctx, hb, s.steel, &part[3]);
    rc |= dem_part_set_pose(ctx, part[3], pb, I);
    for (int k = 0; k < NPART; k++) rc |= dem_part_set_wear(ctx, part[k], 1e-4, 2e9);
    if (fail_msg(ctx, rc, "parts")) return 1;
    const double R = R_SPHERE, d = hertz_overlap(sphere_mass(R) * 9.81, R);
    dem_particle p = {.v_m_s = {0.1, 0.05, 0}, .w_rad_s = {0, 3, 5}, .radius_m = R,
                      .material = s.abs};
    for (int j = -5; j <= 5; j++)
        for (int i = -5; i <= 5; i++) {
            const double x = 7e-3 * i, y = 7e-3 * j;
            if (x * x + y * y < 12e-3 * 12e-3) continue;                /* cylinder */
            if (x > 14e-3 && x < 35e-3 && y > 14e-3 && y < 35e-3) continue; /* box */
            p.x_m[0] = x, p.x_m[1] = y, p.x_m[2] = R - d;
            rc |= dem_particle_add(ctx, &p, 0, NULL);
        }
    for (int k = 0; k < 6; k++) { /* against the cylinder side, above the floor */
        const double a = k * 2 * M_PI / 6, rr = 5e-3 + R - 1e-6;
        p.x_m[0] = rr * cos(a), p.x_m[1] = rr * sin(a), p.x_m[2] = 20e-3;
        rc |= dem_particle_add(ctx, &p, 0, NULL);
    }
    p.x_m[0] = 24.5e-3, p.x_m[1] = 24.5e-3, p.x_m[2] = 8e-3 + R - d; /* on the box */
    rc |= dem_particle_add(ctx, &p, 0, NULL);
    if (fail_msg(ctx, rc, "particles") || fail_msg(ctx, dem_ctx_init(ctx), "init") ||
        fail_msg(ctx, dem_ctx_step(ctx, 3000), "step"))
        return 1;
    dem_particle_view pv;
    dem_particle_get_view(ctx, &pv);
    out->n = pv.n;
    for (size_t i = 0; i < pv.n && i < MAXP; i++) {
        out->id[i] = pv.id[i];
        const double q[9] = {pv.x[i], pv.y[i], pv.z[i], pv.vx[i], pv.vy[i], pv.vz[i],
                             pv.wx[i], pv.wy[i], pv.wz[i]};
        memcpy(out->s[i], q, sizeof q);
    }
    for (int k = 0; k < NPART; k++) {
        dem_part_get_load(ctx, part[k], out->F[k], out->F[k] + 3);
        dem_part_get_contacts(ctx, part[k], &out->contacts[k]);
        size_t n;
        dem_part_get_triangle_count(ctx, part[k], &n);
        out->nt[k] = n;
        out->fn[k] = calloc(n, sizeof(double));
        out->ft[k] = calloc(n, sizeof(double));
        out->W[k] = calloc(n, sizeof(double));
        out->J[k] = calloc(n, sizeof(double));
        dem_part_get_triangle_loads(ctx, part[k], out->fn[k], out->ft[k], n);
        dem_part_get_wear(ctx, part[k], out->W[k], NULL, out->J[k], NULL, n);
    }
    dem_ctx_free(&ctx);
    return 0;
}

int main(void)
{
    static state a, b;
    if (run(1, &a) || run(2, &b)) return 1;
    double Wsum[NPART] = {0};
    int touched = 1;
    for (int k = 0; k < NPART; k++) {
        for (size_t t = 0; t < a.nt[k]; t++) Wsum[k] += a.W[k][t];
        touched &= Wsum[k] > 0;
    }
    printf("%zu particles; part contacts at the end: mesh %ld, plane %ld, cylinder %ld, box %ld; "
           "sliding work [J]: %.3g %.3g %.3g %.3g\n", a.n, a.contacts[0], a.contacts[1],
           a.contacts[2], a.contacts[3], Wsum[0], Wsum[1], Wsum[2], Wsum[3]);
    EXPECT_TRUE(a.n > 64 && a.contacts[0] > 64 && touched,
                "every part shape had contacts (sliding work > 0), > 64 candidates (threaded)");
    EXPECT_TRUE(a.n == b.n && !memcmp(a.id, b.id, a.n * sizeof a.id[0]) &&
                    !memcmp(a.s, b.s, a.n * sizeof a.s[0]),
                "particle positions, velocities, spins: 1 thread == 2 threads (bitwise)");
    EXPECT_TRUE(!memcmp(a.F, b.F, sizeof a.F) && !memcmp(a.contacts, b.contacts, sizeof a.contacts),
                "part forces, torques, contact counts: 1 thread == 2 threads (bitwise)");
    int tri_ok = 1;
    for (int k = 0; k < NPART; k++) {
        const size_t n = a.nt[k] * sizeof(double);
        tri_ok &= !memcmp(a.fn[k], b.fn[k], n) && !memcmp(a.ft[k], b.ft[k], n) &&
                  !memcmp(a.W[k], b.W[k], n) && !memcmp(a.J[k], b.J[k], n);
        free(a.fn[k]), free(a.ft[k]), free(a.W[k]), free(a.J[k]);
        free(b.fn[k]), free(b.ft[k]), free(b.W[k]), free(b.J[k]);
    }
    EXPECT_TRUE(tri_ok, "per-triangle loads and wear: 1 thread == 2 threads (bitwise)");
    return check_summary();
}
