/* The part loads summed on the threads of the pair loop (part_contact.c: with >= 256 particles
 * and 2 threads each thread sums the part loads, per-triangle sums and wear of its block's
 * contacts into accumulators of its own; one thread adds them in thread order).
 * Claims:
 *  - the loads are the physics: 400 spheres sliding at v0 = 0.1 m/s on two tessellated steel
 *    floors (200 spheres each, no particle-particle contact) press each floor with their weight
 *    W, F_z = -W, and drag it with the Coulomb force F_x = mu_s W (the part gets +x); the torque
 *    about P is sum (q - P) x F over the contact points q; over T the normal impulse of
 *    the triangles sums to W T and their sliding work to mu_s W (v0 T - 7/4 mu_s g T^2) (the
 *    slip v - w R falls at 7/2 mu_s g: dv/dt = -mu_s g, d(wR)/dt = 5/2 mu_s g). 0.5 %, 1 % for
 *    the work (its first step starts the spring from zero);
 *  - 2 threads == 2 threads bitwise (loads, triangle sums, wear); 1 thread (serial pass) and 2
 *    threads agree to rounding (1e-12 relative) and the particle states are bit-identical
 *    (no pair contact: each particle's force is its floor contact alone);
 *  - the energy account stays exact: mechanical energy lost = dissipated (1e-3 of the loss)
 *    and the elastic energy of the part contacts is the same on 1 and 2 threads (1e-12).
 * Set-up (ours): 3 mm ABS spheres on a 7 mm grid at their Hertz rest overlap, two meshes
 * (200 triangles of 18 mm each, wear on) side by side at x = 0, dt = 5e-7 s, 1000 steps
 * (T = 0.5 ms). The store is sorted by cell, y before x, so each thread's block holds spheres
 * on both floors, and the triangles across y = 0 carry spheres of both blocks: the threads'
 * sums meet in parts and in triangles. */
#include <dem/dem.h>
#include <dem/part.h>
#include <dem/wear.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "parts_common.h"

#define NG 20          /* spheres per grid row */
#define NP (NG * NG)
#define NSTEP 1000
#define NFLOOR 2
#define MU 0.4
#define V0 0.1

typedef struct {
    double s[NP][9];
    int64_t id[NP];
    size_t n;
    double F[NFLOOR][6];
    long contacts[NFLOOR];
    size_t nt;
    double *fn[NFLOOR], *ft[NFLOOR], *W[NFLOOR], *J[NFLOOR], *shear[NFLOOR];
    double lost, dissipated, elastic;
} state;

static const double P[3] = {0.021, -0.013, 0.007}; /* torque point */

static double mech(const dem_ctx *ctx, dem_energy *e)
{
    dem_ctx_get_energy(ctx, e);
    return e->kinetic_J + e->rotational_J + e->potential_J;
}

static int run(int threads, state *out)
{
    setup s = make_ctx(0.5, MU);
    dem_ctx *ctx = s.ctx;
    dem_ctx_set_threads(ctx, threads);
    double *v;
    int *t;
    size_t nv, nt;
    tess_square(5, 18e-3, &v, &nv, &t, &nt); /* +-90 mm, 200 triangles */
    int part[NFLOOR], rc = 0;
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int k = 0; k < NFLOOR; k++) { /* x in [0.5, 180.5] mm and [-180.5, -0.5] mm */
        const double pos[3] = {k ? -90.5e-3 : 90.5e-3, 9e-3, 0};
        rc |= dem_part_create_trimesh(ctx, v, nv, t, nt, s.steel, &part[k]);
        rc |= dem_part_set_pose(ctx, part[k], pos, I);
        rc |= dem_part_set_wear(ctx, part[k], 1e-4, 2e9);
        rc |= dem_part_set_torque_point(ctx, part[k], P);
    }
    free(v);
    free(t);
    out->nt = nt;
    if (fail_msg(ctx, rc, "parts")) return 1;
    const double R = R_SPHERE, d = hertz_overlap(sphere_mass(R) * DEM_GRAVITY_EARTH_M_S2, R);
    dem_particle p = {.v_m_s = {V0, 0, 0}, .radius_m = R, .material = s.abs};
    for (int j = 0; j < NG; j++)
        for (int i = 0; i < NG; i++) {
            p.x_m[0] = 7e-3 * (i - 9.5), p.x_m[1] = 7e-3 * (j - 9.5), p.x_m[2] = R - d;
            rc |= dem_particle_add(ctx, &p, 0, NULL);
        }
    if (fail_msg(ctx, rc, "particles") || fail_msg(ctx, dem_ctx_init(ctx), "init")) return 1;
    for (int k = 0; k < NFLOOR; k++) rc |= dem_part_reset_wear(ctx, part[k]);
    dem_energy e;
    const double e0 = mech(ctx, &e), d0 = e.dissipated_J;
    if (fail_msg(ctx, rc, "reset") || fail_msg(ctx, dem_ctx_step(ctx, NSTEP), "step")) return 1;
    const double e1 = mech(ctx, &e);
    out->lost = e0 - e1;
    out->dissipated = e.dissipated_J - d0;
    out->elastic = e.elastic_J;
    dem_particle_view pv;
    dem_particle_get_view(ctx, &pv);
    out->n = pv.n;
    for (size_t i = 0; i < pv.n && i < NP; i++) {
        out->id[i] = pv.id[i];
        const double q[9] = {pv.x[i], pv.y[i], pv.z[i], pv.vx[i], pv.vy[i], pv.vz[i],
                             pv.wx[i], pv.wy[i], pv.wz[i]};
        memcpy(out->s[i], q, sizeof q);
    }
    for (int k = 0; k < NFLOOR; k++) {
        dem_part_get_load(ctx, part[k], out->F[k], out->F[k] + 3);
        dem_part_get_contacts(ctx, part[k], &out->contacts[k]);
        out->fn[k] = calloc(nt, sizeof(double));
        out->ft[k] = calloc(nt, sizeof(double));
        out->W[k] = calloc(nt, sizeof(double));
        out->J[k] = calloc(nt, sizeof(double));
        out->shear[k] = calloc(nt, sizeof(double));
        dem_part_get_triangle_loads(ctx, part[k], out->fn[k], out->ft[k], nt);
        dem_part_get_wear(ctx, part[k], out->W[k], NULL, out->J[k], NULL, nt);
        dem_part_get_triangle_work(ctx, part[k], out->shear[k], NULL, NULL, nt);
    }
    dem_ctx_free(&ctx);
    return 0;
}

static void state_free(state *a)
{
    for (int k = 0; k < NFLOOR; k++)
        free(a->fn[k]), free(a->ft[k]), free(a->W[k]), free(a->J[k]), free(a->shear[k]);
}

/* Largest |a - b| over n values, relative to the largest |a|. */
static double rel_diff(const double *a, const double *b, size_t n)
{
    double d = 0, m = 0;
    for (size_t k = 0; k < n; k++) {
        if (fabs(a[k] - b[k]) > d) d = fabs(a[k] - b[k]);
        if (fabs(a[k]) > m) m = fabs(a[k]);
    }
    return m > 0 ? d / m : d;
}

int main(void)
{
    static state a, b, c;
    if (run(2, &a) || run(2, &b) || run(1, &c)) return 1;
    const double g = DEM_GRAVITY_EARTH_M_S2, T = NSTEP * 5e-7;
    const double W = NP / NFLOOR * sphere_mass(R_SPHERE) * g;
    for (int k = 0; k < NFLOOR; k++) {
        /* analytic torque about P: sum (q - P) x (mu W_i, 0, -W_i), q = (x, y, 0) of each
         * sphere on this floor (floor 0: x > 0) at the end (x moved by the slide) */
        double Tw[3] = {0, 0, 0}, Wi = sphere_mass(R_SPHERE) * g;
        for (size_t i = 0; i < a.n; i++) {
            if ((a.s[i][0] > 0) != (k == 0)) continue;
            const double r[3] = {a.s[i][0] - P[0], a.s[i][1] - P[1], 0.0 - P[2]};
            Tw[0] += -r[1] * Wi;
            Tw[1] += r[2] * MU * Wi + r[0] * Wi;
            Tw[2] += -r[1] * MU * Wi;
        }
        double Jsum = 0, Wsum = 0, Ssum = 0;
        for (size_t q = 0; q < a.nt; q++) Jsum += a.J[k][q], Wsum += a.W[k][q], Ssum += a.shear[k][q];
        const double Tn = sqrt(Tw[0] * Tw[0] + Tw[1] * Tw[1] + Tw[2] * Tw[2]);
        const double work = MU * W * (V0 * T - 1.75 * MU * g * T * T);
        printf("floor %d (2 threads): %ld contacts, F = (%.6g, %.6g, %.6g) N, T = (%.6g, %.6g, "
               "%.6g) N m\n", k, a.contacts[k], a.F[k][0], a.F[k][1], a.F[k][2], a.F[k][3],
               a.F[k][4], a.F[k][5]);
        EXPECT_TRUE(a.contacts[k] == NP / NFLOOR, "every sphere touches its floor once");
        EXPECT_REL(-a.F[k][2], W, 0.005, "2 threads: F_z = -(weight of the floor's spheres) [N]");
        EXPECT_REL(a.F[k][0], MU * W, 0.005, "2 threads: F_x = mu_s W (sliding friction) [N]");
        EXPECT_ABS(a.F[k][1], 0.0, 0.005 * W, "2 threads: F_y [N]");
        EXPECT_ABS(a.F[k][3], Tw[0], 0.005 * Tn, "2 threads: torque about P, x [N m]");
        EXPECT_ABS(a.F[k][4], Tw[1], 0.005 * Tn, "2 threads: torque about P, y [N m]");
        EXPECT_ABS(a.F[k][5], Tw[2], 0.005 * Tn, "2 threads: torque about P, z [N m]");
        EXPECT_REL(Jsum, W * T, 0.005, "2 threads: triangles' normal impulse = W T [N s]");
        EXPECT_REL(Wsum, work, 0.01,
                   "2 threads: triangles' sliding work = mu W (v0 T - 7/4 mu g T^2) [J]");
        EXPECT_REL(Ssum, work, 0.01, "2 threads: triangles' shear work (pure sliding: the same) [J]");
    }
    EXPECT_ABS(a.lost, a.dissipated, 1e-3 * a.lost,
               "2 threads: mechanical energy lost = dissipated [J]");
    EXPECT_REL(a.elastic, c.elastic, 1e-12, "elastic energy of the part contacts: 2 vs 1 thread [J]");
    int same2 = !memcmp(a.F, b.F, sizeof a.F) && a.elastic == b.elastic;
    double dmax = rel_diff(&a.F[0][0], &c.F[0][0], 6 * NFLOOR);
    for (int k = 0; k < NFLOOR; k++) {
        const size_t n = a.nt * sizeof(double);
        same2 &= !memcmp(a.fn[k], b.fn[k], n) && !memcmp(a.ft[k], b.ft[k], n) &&
                 !memcmp(a.W[k], b.W[k], n) && !memcmp(a.J[k], b.J[k], n) &&
                 !memcmp(a.shear[k], b.shear[k], n);
        const double *x[5] = {a.fn[k], a.ft[k], a.W[k], a.J[k], a.shear[k]};
        const double *y[5] = {c.fn[k], c.ft[k], c.W[k], c.J[k], c.shear[k]};
        for (int m = 0; m < 5; m++) {
            const double r = rel_diff(x[m], y[m], a.nt);
            if (r > dmax) dmax = r;
        }
    }
    EXPECT_TRUE(same2, "loads, triangle sums, wear, elastic energy: 2 threads == 2 threads (bitwise)");
    EXPECT_ABS(dmax, 0.0, 1e-12, "loads, triangle sums, wear: 2 vs 1 thread, largest relative difference");
    EXPECT_TRUE(a.n == c.n && !memcmp(a.id, c.id, a.n * sizeof a.id[0]) &&
                    !memcmp(a.s, c.s, a.n * sizeof a.s[0]),
                "particle states: 1 thread == 2 threads (bitwise; no pair contact)");
    state_free(&a), state_free(&b), state_free(&c);
    return check_summary();
}
