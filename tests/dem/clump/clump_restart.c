/* Restart bit-identity with clumps: 2N steps straight vs N steps -> dem_io_restart_write -> a
 * fresh ctx of the same set-up -> dem_io_restart_read -> N steps, on 1 and 2 threads. The
 * set-up: a lattice of 32 cube8 bodies pressed together on the floor of an open box of plane
 * walls, each with its own velocity and spin, 10 grit_5x5x8 bodies placed above by a clump
 * inserter (random poses from the RNG stream) and 40 free spheres by a sphere inserter (456
 * particles: the 2-thread pair loop with its per-thread buffers runs). Every
 * particle array, every body's pose, velocity and angular velocity, and the energies must be
 * equal with == (bit identity is the claim), and the energy account of the pile closes to 1e-3
 * of the energy involved; the run is checked to be non-trivial at the
 * restart point (contacts, rebuilds before and after), else the test could not fail. */
#include <dem/dem.h>
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

#define N_HALF 600

static dem_ctx *setup(int threads)
{
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    dem_ctx_set_threads(ctx, threads);
    dem_ctx_set_seed(ctx, 7);
    dem_ctx_set_max_impact_speed(ctx, 1.5);
    dem_material m = {.name = "soft", .density_kg_m3 = 1780, .G_Pa = 1e7, .nu = 0.35};
    dem_material w = {.name = "steel", .density_kg_m3 = 7850, .E_Pa = 2.1e11, .nu = 0.3};
    int a, b;
    dem_material_add(ctx, &m, &a);
    dem_material_add(ctx, &w, &b);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    p.mu_s = 0.4;
    p.mu_r = 0.02;
    dem_pair_set(ctx, a, a, &p);
    dem_pair_set(ctx, a, b, &p);
    const double L = 0.06;
    const double pts[5][3] = {{0, 0, 0}, {-L, 0, 0}, {L, 0, 0}, {0, -L, 0}, {0, L, 0}};
    const double nrm[5][3] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (int k = 0; k < 5; k++) dem_part_create_plane(ctx, pts[k], nrm[k], b, NULL);
    double o[64][3], r[64];
    size_t n;
    int t1, t2;
    dem_clump_preset("cube8", 0.01, 0, o, r, 64, &n);
    dem_clump_template t = {.name = "cube8", .n = n, .offset_m = (const double(*)[3])o,
                            .radius_m = r, .material = a};
    dem_clump_type_add(ctx, &t, &t1);
    dem_clump_preset("grit_5x5x8", 0, 0, o, r, 64, &n);
    t.name = "grit";
    t.n = n;
    dem_clump_type_add(ctx, &t, &t2);
    /* a 4 x 4 x 2 lattice of cubes pressed together (1 um overlaps), each with its own
     * velocity and spin, on the floor */
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            for (int k = 0; k < 2; k++) {
                const double s = 0.01 - 1e-6;
                const int q = 8 * i + 2 * j + k;
                dem_clump c = {.type = t1, .x_m = {-1.5 * s + i * s, -1.5 * s + j * s,
                                                   0.005 + k * s},
                               .q = {1, 0, 0, 0},
                               .v_m_s = {0.1 * sin(q), 0.1 * cos(3.0 * q), 0.05 * sin(7.0 * q)},
                               .w_rad_s = {5 * cos(q), 5 * sin(2.0 * q), 3 * cos(5.0 * q)}};
                dem_clump_add(ctx, &c, 0, NULL);
            }
    dem_clump_insert_spec ci = {.name = "grit", .region = {.type = "box",
                                .lo_m = {-0.03, -0.03, 0.026}, .hi_m = {0.03, 0.03, 0.05}},
                                .type = t2, .count = 10, .v_m_s = {0, 0, -0.5},
                                .w_rad_s = {3, 0, 0}};
    dem_clump_insert_add(ctx, &ci, NULL);
    dem_insert_spec si = dem_insert_spec_default();
    si.region.type = "box";
    const double lo[3] = {-0.03, -0.03, 0.026}, hi[3] = {0.03, 0.03, 0.05};
    memcpy(si.region.lo_m, lo, sizeof lo);
    memcpy(si.region.hi_m, hi, sizeof hi);
    si.size.type = "constant";
    si.size.radius_m = 0.002;
    si.material = a;
    si.count = 40;
    si.v_m_s[2] = -0.2;
    si.v_spread_m_s = 0.1;
    dem_insert_add(ctx, &si, NULL);
    return ctx;
}

typedef struct {
    size_t n;
    double *a[13];
    int64_t *id;
    long nb;
    dem_clump *b;
    dem_energy e;
} state;

static void grab(dem_ctx *ctx, state *s)
{
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    const double *src[13] = {v.x, v.y, v.z, v.vx, v.vy, v.vz, v.wx, v.wy, v.wz, v.fx, v.fy, v.fz, v.r};
    s->n = v.n;
    for (int k = 0; k < 13; k++) {
        s->a[k] = malloc((v.n + 1) * sizeof(double));
        memcpy(s->a[k], src[k], v.n * sizeof(double));
    }
    s->id = malloc((v.n + 1) * sizeof(int64_t));
    memcpy(s->id, v.id, v.n * sizeof(int64_t));
    s->nb = dem_clump_count(ctx);
    s->b = calloc((size_t)s->nb + 1, sizeof *s->b);
    for (long k = 0; k < s->nb; k++) dem_clump_get(ctx, k, &s->b[k]);
    dem_ctx_get_energy(ctx, &s->e);
}

static void drop(state *s)
{
    for (int k = 0; k < 13; k++) free(s->a[k]);
    free(s->id);
    free(s->b);
}

int main(void)
{
    for (int th = 1; th <= 2; th++) {
        char what[128];
        dem_ctx *A = setup(th);
        EXPECT_CODE(dem_ctx_init(A), DEM_OK, "init straight run");
        dem_energy e0;
        dem_ctx_get_energy(A, &e0);
        if (dem_ctx_errmsg(A)[0]) printf("message: %s\n", dem_ctx_errmsg(A));
        long placed;
        dem_clump_insert_get_placed(A, 0, &placed);
        printf("threads %d: %zu particles, %ld bodies (%ld grit placed)\n", th,
               dem_particle_count(A), dem_clump_count(A), placed);
        dem_ctx_step(A, N_HALF);
        long rb_half = dem_ctx_get_rebuilds(A), c_half = dem_ctx_get_contacts(A);
        dem_ctx_step(A, N_HALF);
        state sa;
        grab(A, &sa);
        {
            /* the energy account of the pile (many bodies, walls, friction, rolling): the
             * balance within 1e-3 of the energy involved, as for spheres */
            const dem_energy *e = &sa.e;
            const double bal = e->kinetic_J + e->rotational_J + e->potential_J + e->elastic_J +
                               e->dissipated_J -
                               (e0.kinetic_J + e0.rotational_J + e0.potential_J + e0.elastic_J);
            const double inv = e0.kinetic_J + e0.rotational_J + fabs(e->potential_J - e0.potential_J);
            printf("threads %d: dissipated %.4g J, balance error %.3g J of %.4g J involved\n", th,
                   e->dissipated_J, bal, inv);
            snprintf(what, sizeof what, "threads %d: energy account of the pile closes", th);
            EXPECT_ABS(bal / inv, 0.0, 1e-3, what);
        }
        long rb_end = dem_ctx_get_rebuilds(A);

        dem_ctx *B = setup(th);
        dem_ctx_init(B);
        dem_ctx_step(B, N_HALF);
        EXPECT_CODE(dem_io_restart_write(B, "clump_restart.h5"), DEM_OK, "restart write");
        dem_ctx_free(&B);
        dem_ctx *C = setup(th);
        EXPECT_CODE(dem_io_restart_read(C, "clump_restart.h5"), DEM_OK, "restart read");
        dem_ctx_step(C, N_HALF);
        state sc;
        grab(C, &sc);
        printf("threads %d: at the restart point %ld contacts, %ld rebuilds (%ld at the end)\n",
               th, c_half, rb_half, rb_end);
        EXPECT_TRUE(c_half >= 10 && rb_half > 1 && rb_end > rb_half,
                    "non-trivial: contacts and rebuilds before and after the restart");
        EXPECT_TRUE(sa.n == sc.n && sa.nb == sc.nb, "same particle and body counts");
        int same = sa.n == sc.n;
        for (int k = 0; k < 13 && same; k++)
            same = !memcmp(sa.a[k], sc.a[k], sa.n * sizeof(double));
        same = same && !memcmp(sa.id, sc.id, sa.n * sizeof(int64_t));
        snprintf(what, sizeof what, "threads %d: every particle array bit-identical", th);
        EXPECT_TRUE(same, what);
        same = sa.nb == sc.nb && !memcmp(sa.b, sc.b, (size_t)sa.nb * sizeof *sa.b);
        snprintf(what, sizeof what, "threads %d: every body state bit-identical", th);
        EXPECT_TRUE(same, what);
        snprintf(what, sizeof what, "threads %d: energies bit-identical", th);
        EXPECT_TRUE(!memcmp(&sa.e, &sc.e, sizeof sa.e), what);
        drop(&sa);
        drop(&sc);
        dem_ctx_free(&A);
        dem_ctx_free(&C);
    }
    remove("clump_restart.h5");
    return check_summary();
}
