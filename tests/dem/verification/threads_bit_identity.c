/* Same case, seed and thread count give bit-identical output; 1 and 2 threads agree to
 * round-off (docs/style.md §6, docs/design.md "Determinism").
 * Set-up (ours): the colliding cloud of momentum_pairs.c with 1000 spheres (the pair loop runs
 * threaded from 256 particles), e = 0.5, mu_s = 0.5, rolling "cdt" 0.05, at dt = 0.2 T_R. The
 * cloud collapses into a dense cluster: by 2000 steps every sphere has had many contacts, with
 * sliding, damping, rolling torque and list rebuilds.
 * Claims and tolerances:
 *  - 1 vs 1 thread and 2 vs 2 threads, 2000 steps: positions, velocities and spins of every
 *    particle bit-identical (memcmp), the claim itself;
 *  - 1 vs 2 threads: the per-thread force buffers sum the contributions to a particle in a
 *    different order, so forces differ by rounding (~1e-16 relative), and the collapsing
 *    cluster is chaotic. Measured max |x1 - x2| / R: 0 up to 500 steps, 3.5e-15 at 600,
 *    9.4e-14 at 700, 1.2e-10 at 800, ~1e-7 at 1000 and ~1e-2 at 1500 (the growth depends on
 *    the exact summation order of force.c). So 1 vs 2 threads is compared at 700 steps, where
 *    contacts have made the orders differ but the amplification is still small: tolerance
 *    1e-9 R, four orders above the figure at 700 and far below the O(R) difference that a
 *    wrong reduction (a lost or doubled contribution) gives at once (seen: 3.4 R). A
 *    refactoring of force.c that changes the order may move the figure; it stays a rounding
 *    figure as long as it is << R. */
#include "verif.h"

#define N 1000

typedef struct {
    double x[N][3], v[N][3], w[N][3];
    long contacts;
} snapshot;

static void run(int threads, int steps, snapshot *out)
{
    const vf_material m = {"grain", 1.0e8, 0.30, 2500};
    const double R = 0.001, L = 0.028;
    dem_ctx *ctx = vf_ctx(0.2, 3.0);
    int s = vf_add_material(ctx, &m, 1.0);
    vf_set_pair(ctx, s, s, 0.5, 0.5, 0.05, "cdt");
    vf_ok(ctx, dem_ctx_set_threads(ctx, threads), "threads");
    unsigned long long seed = 2011;
    int64_t ids[N];
    int placed = 0;
    for (int tries = 0; placed < N && tries < 200000; tries++) {
        dem_particle p = {.radius_m = R, .material = s};
        for (int k = 0; k < 3; k++)
            p.x_m[k] = L * vf_uniform(&seed);
        for (int k = 0; k < 3; k++)
            p.v_m_s[k] = vf_uniform(&seed) - 0.5 - (p.x_m[k] - L / 2) / (L / 2);
        if (dem_particle_add(ctx, &p, 1, &ids[placed]) == DEM_OK) placed++;
    }
    if (placed < N) {
        printf("FAIL set-up: placed %d of %d\n", placed, N);
        exit(2);
    }
    vf_ok(ctx, dem_ctx_init(ctx), "init");
    out->contacts = 0;
    for (int k = 0; k < steps / 100; k++) {
        vf_ok(ctx, dem_ctx_step(ctx, 100), "step");
        out->contacts += dem_ctx_get_contacts(ctx);
    }
    for (int i = 0; i < N; i++) {
        dem_particle p = vf_get(ctx, ids[i]);
        memcpy(out->x[i], p.x_m, sizeof out->x[i]);
        memcpy(out->v[i], p.v_m_s, sizeof out->v[i]);
        memcpy(out->w[i], p.w_rad_s, sizeof out->w[i]);
    }
    dem_ctx_free(&ctx);
}

static int same(const snapshot *a, const snapshot *b)
{
    return !memcmp(a->x, b->x, sizeof a->x) && !memcmp(a->v, b->v, sizeof a->v) &&
           !memcmp(a->w, b->w, sizeof a->w);
}

int main(void)
{
    static snapshot a, b, c, d, e, f;
    const double R = 0.001;
    run(1, 2000, &a);
    run(1, 2000, &b);
    run(2, 2000, &c);
    run(2, 2000, &d);
    run(1, 700, &e);
    run(2, 700, &f);
    printf("contacts sampled every 100 steps, summed: %ld over 2000 steps, %ld over 700\n",
           a.contacts, e.contacts);
    EXPECT_TRUE(a.contacts > 4 * N && e.contacts > N / 2,
                "many contacts during the runs (> 200 open on average)");
    EXPECT_TRUE(same(&a, &b), "1 thread vs 1 thread: state bit-identical");
    EXPECT_TRUE(same(&c, &d), "2 threads vs 2 threads: state bit-identical");
    double dmax = 0;
    for (int i = 0; i < N; i++)
        for (int k = 0; k < 3; k++)
            dmax = fmax(dmax, fabs(e.x[i][k] - f.x[i][k]));
    EXPECT_ABS(dmax / R, 0.0, 1e-9, "1 vs 2 threads after 700 steps: max position difference / R");
    return check_summary();
}
