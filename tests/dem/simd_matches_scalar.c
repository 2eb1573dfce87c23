/* The SIMD contact kernels of dem/src/force.c (force_lanes.h: SSE2 with 2 lanes, AVX2 with 4,
 * AVX-512F with 8, each where the CPU has it) give bit-identical forces, torques, spring
 * histories and dissipated energy to the scalar kernel (dem_hm_eval_coef), on 1 and 2
 * threads. force.c keeps a lane-by-lane copy of the contact law for speed; this test is what
 * keeps the two from drifting apart when the law changes.
 *
 * A jittered, over-packed 7 x 7 x 7 cluster with random velocities and spins is stepped a few
 * times (springs build up, many contacts slide, some separate). Then one force evaluation is
 * done twice from the same state: by the library (SIMD path) and by a second copy of force.c
 * compiled here with DEM_NO_SIMD; every output array must match bit for bit (== on doubles is
 * the claim here: same operations in the same order). Twice: with one material (the kernel
 * broadcasts the one pair's constants) and with two materials placed at random, three
 * different pairs, one without rolling resistance (constants gathered per contact, per-lane
 * rolling mask). */
#define DEM_NO_SIMD
#define dem_forces_pairs dem_forces_pairs_scalar
#define dem_forces_costs dem_forces_costs_scalar
#include "force.c"
#undef dem_forces_pairs
#undef DEM_NO_SIMD
int dem_forces_pairs(dem_ctx *ctx); /* the library's (SIMD) one; dem_impl.h declared it renamed */

#include <dem/dem.h>

#include <stdio.h>
#include <stdlib.h>

#include "check.h"

static double urand(unsigned long *s)
{
    *s = *s * 6364136223846793005ul + 1442695040888963407ul;
    return (double)(*s >> 11) * 0x1.0p-53;
}

static int same(const double *a, const double *b, size_t n) { return !memcmp(a, b, n * sizeof *a); }

static void run(int threads, int mixed, const char *simd)
{
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    if (dem_ctx_set_simd(ctx, simd)) {
        printf("%s: not on this CPU (%s): skipped\n", simd, dem_ctx_errmsg(ctx));
        dem_ctx_free(&ctx);
        return;
    }
    dem_material m = {.name = "abs", .density_kg_m3 = 1780, .G_Pa = 8.89e8, .nu = 0.35};
    int id, id2;
    dem_material_add(ctx, &m, &id);
    dem_pair p = dem_pair_default();
    p.restitution = 0.49;
    p.mu_s = 0.3;
    p.mu_r = 0.02;
    p.rolling = "cdt";
    dem_pair_set(ctx, id, id, &p);
    id2 = id;
    if (mixed) {
        dem_material m2 = {.name = "pa", .density_kg_m3 = 1140, .G_Pa = 1.1e9, .nu = 0.4};
        dem_material_add(ctx, &m2, &id2);
        p.restitution = 0.6;
        p.mu_s = 0.35;
        p.mu_r = 0.03;
        dem_pair_set(ctx, id, id2, &p);
        p.restitution = 0.7;
        p.mu_s = 0.25;
        p.rolling = "none";
        dem_pair_set(ctx, id2, id2, &p);
    }
    double g0[3] = {0, 0, 0};
    dem_ctx_set_gravity(ctx, g0);
    dem_ctx_set_threads(ctx, threads);
    const double R = 0.003, a = 1.995 * R;
    unsigned long seed = 12345;
    for (int i = 0; i < 7; i++)
        for (int j = 0; j < 7; j++)
            for (int k = 0; k < 7; k++) {
                dem_particle q = {.x_m = {i * a, j * a, k * a}, .radius_m = R,
                                  .material = urand(&seed) < 0.5 ? id2 : id};
                for (int c = 0; c < 3; c++) {
                    q.x_m[c] += 2e-5 * (urand(&seed) - 0.5);
                    q.v_m_s[c] = 0.4 * (urand(&seed) - 0.5);
                    q.w_rad_s[c] = 100.0 * (urand(&seed) - 0.5);
                }
                dem_particle_add(ctx, &q, 0, NULL);
            }
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    dem_ctx_step(ctx, 30);

    const size_t n = ctx->p.n, ne = ctx->nl.n_entries;
    double *h0 = malloc(ne * DEM_HIST * sizeof *h0), *h1 = malloc(ne * DEM_HIST * sizeof *h1);
    unsigned char *t0 = malloc(ne), *t1 = malloc(ne);
    double *f1 = malloc(6 * n * sizeof *f1);
    memcpy(h0, ctx->nl.hist, ne * DEM_HIST * sizeof *h0);
    memcpy(t0, ctx->nl.touch, ne);
    long springs = 0; /* contacts entering with a spring: the rotation path is exercised */
    for (size_t e = 0; e < ne; e++) springs += t0[e];

    const double diss0 = ctx->dissipated;
    EXPECT_CODE(dem_forces_pairs(ctx), DEM_OK, "library (SIMD) force evaluation");
    const double diss_simd = ctx->dissipated - diss0;
    const long contacts_simd = ctx->contacts;
    double *arr[6] = {ctx->p.fx, ctx->p.fy, ctx->p.fz, ctx->p.tx, ctx->p.ty, ctx->p.tz};
    for (int k = 0; k < 6; k++) memcpy(f1 + k * n, arr[k], n * sizeof *f1);
    memcpy(h1, ctx->nl.hist, ne * DEM_HIST * sizeof *h1);
    memcpy(t1, ctx->nl.touch, ne);

    memcpy(ctx->nl.hist, h0, ne * DEM_HIST * sizeof *h0);
    memcpy(ctx->nl.touch, t0, ne);
    ctx->dissipated = diss0;
    EXPECT_CODE(dem_forces_pairs_scalar(ctx), DEM_OK, "scalar force evaluation");
    const double diss_scalar = ctx->dissipated - diss0;

    char what[160];
    printf("%s, %s, threads %d: %zu particles, %zu listed pairs, %ld contacts (%ld with "
           "history before)\n", dem_ctx_get_simd(ctx), mixed ? "two materials" : "one material",
           threads, n, ne, contacts_simd, springs);
    EXPECT_TRUE(contacts_simd > 600 && contacts_simd == ctx->contacts,
                "dense cluster, same contact count on both paths");
    const char *names[6] = {"fx", "fy", "fz", "tx", "ty", "tz"};
    for (int k = 0; k < 6; k++) {
        snprintf(what, sizeof what, "%s, %s, %d threads: %s bit-identical", simd,
                 mixed ? "2 mat" : "1 mat", threads, names[k]);
        EXPECT_TRUE(same(f1 + k * n, arr[k], n), what);
    }
    snprintf(what, sizeof what, "%s, %s, %d threads: spring histories bit-identical", simd,
             mixed ? "2 mat" : "1 mat", threads);
    EXPECT_TRUE(same(h1, ctx->nl.hist, ne * DEM_HIST) && !memcmp(t1, ctx->nl.touch, ne), what);
    snprintf(what, sizeof what, "%s, %s, %d threads: dissipated energy bit-identical (%.17g J)",
             simd, mixed ? "2 mat" : "1 mat", threads, diss_simd);
    EXPECT_TRUE(diss_simd == diss_scalar, what);
    free(h0);
    free(h1);
    free(t0);
    free(t1);
    free(f1);
    dem_ctx_free(&ctx);
}

int main(void)
{
    const char *sets[3] = {"sse2", "avx2", "avx512"};
    for (int k = 0; k < 3; k++)
        for (int mixed = 0; mixed <= 1; mixed++) {
            run(1, mixed, sets[k]);
            run(2, mixed, sets[k]);
        }
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    printf("auto: %s\n", dem_ctx_get_simd(ctx));
    EXPECT_CODE(dem_ctx_set_simd(ctx, "neon"), DEM_E_INPUT, "an unknown set is refused");
    EXPECT_HAS(dem_ctx_errmsg(ctx), "simd 'neon': expected auto, avx512, avx2, sse2 or scalar",
               "naming the choices");
    EXPECT_CODE(dem_ctx_set_simd(ctx, "scalar"), DEM_OK, "scalar is always there");
    dem_ctx_free(&ctx);
    return check_summary();
}
