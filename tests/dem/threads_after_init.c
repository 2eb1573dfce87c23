/* dem_ctx_set_threads after dem_ctx_init: the thread count may change between steps, up as well
 * as down. The pair loop's per-thread buffers (force.c, sized at init for the thread count of
 * then) grow at the next step, the part contacts' scratch at the next rebuild (serial until
 * then). Without the growth, more threads than at init read and write past the buffers (ASan:
 * heap-buffer-overflow in dem_forces_pairs).
 * Set-up (ours): 288 ABS spheres (3 mm) on a 6 x 6 x 8 grid overlapping their neighbours by
 * 0.004 R, in a box of five steel plane walls with gravity: every sphere in contact from the
 * first step, pushed apart, damped, sliding; no rolling resistance (cdt's torque direction
 * w_rel / |w_rel| is rounding noise while the spins are ~0, which turns rounding differences
 * into 1e-5 R in 200 steps). 700 steps in all (>= 256 spheres: the threaded loop).
 * Claims:
 *  - schedules 2 -> 3 -> 1 -> 2 threads and 1 -> 2 threads step without error, and each gives
 *    bit-identical states when run twice (deterministic for a given schedule);
 *  - each agrees with 1 thread throughout to rounding: max |x - x_1| / R < 1e-9 (measured at
 *    a constant 2 and 3 threads: 3.5e-15 and 2.8e-14 after 700 steps; a lost or doubled spill
 *    or part contribution moves a sphere by O(overlap) = 4e-3 R);
 *  - the energy account closes across the changes: mechanical energy lost = dissipated
 *    (1e-3 of the loss). */
#include <dem/dem.h>
#include <dem/part.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "dem_mats.h"

#define NX 6
#define NZ 8
#define N (NX * NX * NZ)
#define R 0.003

typedef struct {
    double s[N][9];
    double lost, dissipated;
    int rc;
} result;

static double mech(const dem_ctx *ctx, double *diss)
{
    dem_energy e;
    dem_ctx_get_energy(ctx, &e);
    *diss = e.dissipated_J;
    return e.kinetic_J + e.rotational_J + e.potential_J + e.elastic_J;
}

/* Run the pile with threads[k] for steps[k] steps, k < nsched (threads[0] set before init). */
static void run(const int *threads, const long *steps, int nsched, result *out)
{
    int a, b;
    dem_ctx *ctx = test_ctx_abs_steel(&a, &b);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    p.mu_s = 0.4;
    p.mu_r = 0.0;
    p.rolling = "none"; /* cdt's torque direction w_rel / |w_rel| is rounding noise at w = 0 */
    dem_pair_set(ctx, a, a, &p);
    dem_pair_set(ctx, a, b, &p);
    const double h = 1.996 * R, L = NX * h + 0.2 * R; /* overlap 0.004 R; walls 0.1 R off */
    const double planes[5][6] = {{0, 0, 0, 0, 0, 1}, {0, 0, 0, 1, 0, 0}, {L, 0, 0, -1, 0, 0},
                                 {0, 0, 0, 0, 1, 0}, {0, L, 0, 0, -1, 0}};
    int rc = 0;
    for (int q = 0; q < 5; q++) rc |= dem_part_create_plane(ctx, planes[q], planes[q] + 3, b, NULL);
    for (int k = 0; k < NZ; k++)
        for (int j = 0; j < NX; j++)
            for (int i = 0; i < NX; i++) {
                dem_particle s = {.x_m = {0.1 * R + R + h * i, 0.1 * R + R + h * j,
                                          0.99 * R + h * k},
                                  .v_m_s = {0.01 * (i - 2.5), 0.01 * (j - 2.5), 0},
                                  .radius_m = R, .material = a};
                rc |= dem_particle_add(ctx, &s, 0, NULL); /* overlaps on purpose */
            }
    rc |= dem_ctx_set_threads(ctx, threads[0]);
    rc |= dem_ctx_init(ctx);
    double d0, e0 = mech(ctx, &d0);
    for (int k = 0; k < nsched && !rc; k++) {
        if (k) rc |= dem_ctx_set_threads(ctx, threads[k]);
        rc |= dem_ctx_step(ctx, steps[k]);
    }
    if (rc) printf("run failed: %s\n", dem_ctx_errmsg(ctx));
    double d1, e1 = mech(ctx, &d1);
    out->rc = rc;
    out->lost = e0 - e1;
    out->dissipated = d1 - d0;
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    memset(out->s, 0, sizeof out->s);
    for (size_t i = 0; i < v.n && i < N; i++) { /* by id: the store is re-sorted */
        const size_t k = (size_t)(v.id[i] - 1);
        if (k >= N) continue;
        const double q[9] = {v.x[i], v.y[i], v.z[i], v.vx[i], v.vy[i], v.vz[i],
                             v.wx[i], v.wy[i], v.wz[i]};
        memcpy(out->s[k], q, sizeof q);
    }
    dem_ctx_free(&ctx);
}

static double max_dx(const result *a, const result *b)
{
    double d = 0;
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++)
            if (fabs(a->s[i][k] - b->s[i][k]) > d) d = fabs(a->s[i][k] - b->s[i][k]);
    return d;
}

int main(void)
{
    static result one, a1, a2, b1, b2;
    const int t1[1] = {1}, ta[4] = {2, 3, 1, 2}, tb[2] = {1, 2};
    const long s1[1] = {700}, sa[4] = {200, 200, 100, 200}, sb[2] = {300, 400};
    run(t1, s1, 1, &one);
    run(ta, sa, 4, &a1);
    run(ta, sa, 4, &a2);
    run(tb, sb, 2, &b1);
    run(tb, sb, 2, &b2);
    EXPECT_TRUE(!one.rc && !a1.rc && !a2.rc && !b1.rc && !b2.rc,
                "every run steps without error (set_threads after init returns DEM_OK)");
    EXPECT_TRUE(!memcmp(a1.s, a2.s, sizeof a1.s), "2 -> 3 -> 1 -> 2 threads, twice: bit-identical");
    EXPECT_TRUE(!memcmp(b1.s, b2.s, sizeof b1.s), "1 -> 2 threads, twice: bit-identical");
    EXPECT_ABS(max_dx(&a1, &one) / R, 0.0, 1e-9,
               "2 -> 3 -> 1 -> 2 threads vs 1 thread: max position difference / R");
    EXPECT_ABS(max_dx(&b1, &one) / R, 0.0, 1e-9, "1 -> 2 threads vs 1 thread: max position difference / R");
    printf("energy lost %.6g J, dissipated %.6g J (1 thread: %.6g, %.6g)\n", a1.lost,
           a1.dissipated, one.lost, one.dissipated);
    EXPECT_TRUE(one.lost > 0, "the pile loses mechanical energy");
    EXPECT_ABS(a1.lost, a1.dissipated, 1e-3 * fabs(one.lost),
               "2 -> 3 -> 1 -> 2 threads: mechanical energy lost = dissipated [J]");
    return check_summary();
}
