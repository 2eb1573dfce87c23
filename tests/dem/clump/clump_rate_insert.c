/* Clump inserters with rate schedules (dem/clump.h):
 *
 * 1. Mass rate, no gravity, bodies at rest (so nothing moves and the placement can be checked
 *    exactly): grit_5x5x8 steel grains (M = 0.953 g) at 0.1 kg/s into a 40 mm box for 0.5 s.
 *    At every 0.025 s the placed mass is within half a body of rate * t (the schedule's rule:
 *    a body is due when rate * t reaches the placed mass + M/2), at the end 0.05 kg within
 *    M/2; no member of one body overlaps a member of another; no placement failed.
 * 2. Count rate with a type distribution (cube8 10 mm ABS and grit, 1:1 by mass), 200 bodies/s
 *    up to 40 into an 80 mm box: placed = min(40, floor(200 t) + 1) at every check; the same seed gives the same
 *    bodies (poses ==), another seed others; the orientations are spread (mean of the rotated
 *    z axis |<R e_z>| < 0.35 for 40 bodies: 3 sigma of a uniform rotation is 0.27).
 * 3. dem_ctx_get_energy_above_id: with gravity, a floor, spinning grit grains (overlapping
 *    members: a per-member sphere sum with I = 0.4 m r^2 is not their energy) inserted at a count
 *    rate: the energy of the bodies inserted after t1 equals the sum of 1/2 M V^2 + 1/2 L.w -
 *    M g.X over those bodies (from dem_clump_get and the angular momentum) to 1e-12, excludes a
 *    free sphere added first, and with id_after = 0 equals dem_ctx_get_energy's sum.
 * 4. A restart in the middle of a mass-rate insertion of two types continues bit-identically
 *    (restart state version 2: placed, mass, failures, the pending type). */
#include <dem/dem.h>
#include <dem/clump.h>
#include <dem/io.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"

static dem_ctx *setup(int grav, unsigned long seed, int *abs_m, int *steel)
{
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    if (!grav) {
        const double g0[3] = {0, 0, 0};
        dem_ctx_set_gravity(ctx, g0);
    }
    dem_ctx_set_seed(ctx, seed);
    dem_ctx_set_max_impact_speed(ctx, grav ? 1.0 : 0.01); /* at rest: no impacts */
    dem_material m = {.name = "abs", .density_kg_m3 = 1780, .G_Pa = 1e7, .nu = 0.35};
    dem_material w = {.name = "steel", .density_kg_m3 = 7850, .G_Pa = 1e7, .nu = 0.3};
    dem_material_add(ctx, &m, abs_m);
    dem_material_add(ctx, &w, steel);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    dem_pair_set(ctx, *abs_m, *abs_m, &p);
    dem_pair_set(ctx, *abs_m, *steel, &p);
    dem_pair_set(ctx, *steel, *steel, &p);
    return ctx;
}

static int add_type(dem_ctx *ctx, const char *preset, int mat)
{
    double o[DEM_CLUMP_MAX_MEMBERS][3], r[DEM_CLUMP_MAX_MEMBERS];
    size_t n;
    dem_clump_preset(preset, 0.01, 0, o, r, DEM_CLUMP_MAX_MEMBERS, &n);
    dem_clump_template t = {.name = preset, .n = n, .offset_m = (const double(*)[3])o,
                            .radius_m = r, .material = mat};
    int type = -1;
    EXPECT_CODE(dem_clump_type_add(ctx, &t, &type), DEM_OK, preset);
    return type;
}

static const dem_region box40 = {.type = "box", .lo_m = {0, 0, 0}, .hi_m = {0.04, 0.04, 0.04}};
static const dem_region box80 = {.type = "box", .lo_m = {0, 0, 0}, .hi_m = {0.08, 0.08, 0.08}};

static void mass_rate(void)
{
    int a, s;
    dem_ctx *ctx = setup(0, 7, &a, &s);
    const int grit = add_type(ctx, "grit_5x5x8", s);
    dem_clump_insert_spec sp = {.name = "grit", .region = box40, .type = grit,
                                .mass_rate_kg_s = 0.1};
    int id;
    EXPECT_CODE(dem_clump_insert_add(ctx, &sp, &id), DEM_OK, "mass-rate inserter");
    dem_ctx_set_dt(ctx, 2e-5);
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    if (dem_ctx_errmsg(ctx)[0]) printf("%s\n", dem_ctx_errmsg(ctx));
    dem_clump_props pr;
    dem_clump_type_get_props(ctx, grit, &pr);
    const double M = pr.mass_kg;
    double worst = 0;
    dem_clump_insert_stats st;
    for (int k = 0; k < 20; k++) {
        dem_ctx_step(ctx, 1250);
        dem_clump_insert_get_stats(ctx, id, &st);
        const double dev = (st.mass_kg - 0.1 * dem_ctx_get_time(ctx)) / M;
        if (fabs(dev) > fabs(worst)) worst = dev;
    }
    printf("mass rate: %ld bodies, %.6g kg at t = %g s (M = %.4g kg), worst deviation %.3f M, "
           "%ld failed\n", st.placed, st.mass_kg, dem_ctx_get_time(ctx), M, worst, st.failed);
    EXPECT_ABS(worst, 0.0, 0.5 + 1e-9, "placed mass - rate * t within half a body [M]");
    EXPECT_ABS(st.mass_kg, 0.05, 0.5 * M, "0.05 kg placed in 0.5 s [kg]");
    EXPECT_TRUE(st.failed == 0, "no placement failed");
    EXPECT_TRUE(dem_clump_count(ctx) == st.placed, "one body per placement");
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    long over = 0;
    for (size_t i = 0; i < v.n; i++)
        for (size_t j = i + 1; j < v.n; j++) {
            if (v.clump[i] == v.clump[j]) continue;
            const double dx = v.x[i] - v.x[j], dy = v.y[i] - v.y[j], dz = v.z[i] - v.z[j];
            if (dx * dx + dy * dy + dz * dz < (v.r[i] + v.r[j]) * (v.r[i] + v.r[j])) over++;
        }
    EXPECT_TRUE(over == 0, "no member overlaps a member of another body");
    dem_ctx_free(&ctx);
}

/* Count rate with two types; fills q[] (4 per body) and returns the bodies placed. */
static long count_rate(unsigned long seed, double (*q)[4], double (*x)[3])
{
    int a, s;
    dem_ctx *ctx = setup(0, seed, &a, &s);
    const int types[2] = {add_type(ctx, "cube8", a), add_type(ctx, "grit_5x5x8", s)};
    const double frac[2] = {0.5, 0.5};
    dem_clump_insert_spec sp = {.name = "mix", .region = box80, .count = 40, .count_per_s = 200,
                                .n_types = 2, .types = types, .mass_fraction = frac};
    int id;
    EXPECT_CODE(dem_clump_insert_add(ctx, &sp, &id), DEM_OK, "count-rate inserter");
    dem_ctx_set_dt(ctx, 2e-5);
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    int ok = 1;
    dem_clump_insert_stats st;
    for (int k = 0; k < 25; k++) {
        dem_ctx_step(ctx, 500);
        dem_clump_insert_get_stats(ctx, id, &st);
        double d = floor(dem_ctx_get_time(ctx) * 200 + 1e-9) + 1;
        const long want = d > 40 ? 40 : (long)d;
        if (st.placed != want) {
            printf("t = %g s: placed %ld, want %ld\n", dem_ctx_get_time(ctx), st.placed, want);
            ok = 0;
        }
    }
    EXPECT_TRUE(ok, "placed = min(count, floor(rate t) + 1) at every check");
    EXPECT_TRUE(st.done && st.failed == 0, "schedule done, no failure");
    for (long b = 0; b < st.placed && b < 40; b++) {
        dem_clump c;
        dem_clump_get(ctx, b, &c);
        memcpy(q[b], c.q, sizeof c.q);
        memcpy(x[b], c.x_m, sizeof c.x_m);
    }
    dem_ctx_free(&ctx);
    return st.placed;
}

static void energy_above(void)
{
    int a, s;
    dem_ctx *ctx = setup(1, 3, &a, &s);
    const double pt[3] = {0, 0, 0}, nn[3] = {0, 0, 1};
    dem_part_create_plane(ctx, pt, nn, s, NULL);
    dem_particle ball = {.x_m = {0.02, 0.02, 0.1}, .v_m_s = {0, 0, -0.3}, .radius_m = 0.003,
                         .material = a};
    dem_particle_add(ctx, &ball, 1, NULL);
    const int cube = add_type(ctx, "grit_5x5x8", s); /* overlapping members */
    dem_clump_insert_spec sp = {.name = "cubes", .region = box40, .type = cube, .count = 30,
                                .count_per_s = 100, .w_rad_s = {20, -10, 5},
                                .v_m_s = {0, 0, -0.2}};
    EXPECT_CODE(dem_clump_insert_add(ctx, &sp, NULL), DEM_OK, "inserter");
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    dem_ctx_step(ctx, (long)(0.1 / dem_ctx_get_dt(ctx)));
    const int64_t id1 = dem_particle_max_id(ctx);
    const long nb1 = dem_clump_count(ctx);
    dem_ctx_step(ctx, (long)(0.15 / dem_ctx_get_dt(ctx)));
    const long nb2 = dem_clump_count(ctx);
    dem_energy e, all, tot;
    dem_ctx_get_energy_above_id(ctx, id1, &e);
    dem_clump_props pr;
    dem_clump_type_get_props(ctx, cube, &pr);
    double g[3], want = 0;
    dem_ctx_get_gravity(ctx, g);
    for (long b = nb1; b < nb2; b++) {
        dem_clump c;
        double L[3];
        if (dem_clump_get(ctx, b, &c)) continue;
        dem_clump_get_angular_momentum(ctx, b, L);
        want += 0.5 * pr.mass_kg * (c.v_m_s[0] * c.v_m_s[0] + c.v_m_s[1] * c.v_m_s[1] +
                                    c.v_m_s[2] * c.v_m_s[2]) +
                0.5 * (L[0] * c.w_rad_s[0] + L[1] * c.w_rad_s[1] + L[2] * c.w_rad_s[2]) -
                pr.mass_kg * (g[0] * c.x_m[0] + g[1] * c.x_m[1] + g[2] * c.x_m[2]);
    }
    const double got = e.kinetic_J + e.rotational_J + e.potential_J;
    printf("energy above id %lld: %ld of %ld bodies, %.9g J (kinetic %.3g, rotational %.3g, "
           "potential %.3g)\n", (long long)id1, nb2 - nb1, nb2, got, e.kinetic_J,
           e.rotational_J, e.potential_J);
    { /* for comparison, what a per-sphere sum over the members gives (I = 0.4 m r^2 each) */
        dem_particle_view v;
        dem_particle_get_view(ctx, &v);
        double ps = 0;
        for (size_t i = 0; i < v.n; i++) {
            if (v.id[i] <= id1) continue;
            const double m = v.m[i], I = 0.4 * m * v.r[i] * v.r[i];
            ps += 0.5 * m * (v.vx[i] * v.vx[i] + v.vy[i] * v.vy[i] + v.vz[i] * v.vz[i]) +
                  0.5 * I * (v.wx[i] * v.wx[i] + v.wy[i] * v.wy[i] + v.wz[i] * v.wz[i]) -
                  m * (g[0] * v.x[i] + g[1] * v.y[i] + g[2] * v.z[i]);
        }
        printf("per-member sphere sum: %.9g J (%.4g of the bodies' %.9g J)\n", ps, ps / want,
               want);
    }
    EXPECT_TRUE(nb1 > 5 && nb2 > nb1 + 5, "bodies inserted before and after the id");
    EXPECT_REL(got, want, 1e-12, "energy above the id = the later bodies' rigid-body energy");
    dem_ctx_get_energy_above_id(ctx, 0, &all);
    dem_ctx_get_energy(ctx, &tot);
    EXPECT_REL(all.kinetic_J + all.rotational_J + all.potential_J,
               tot.kinetic_J + tot.rotational_J + tot.potential_J, 1e-12,
               "above id 0 = dem_ctx_get_energy (kinetic + rotational + potential)");
    dem_ctx_free(&ctx);
}

/* A mass-rate inserter of two types into a box with a floor, with gravity: returns a ctx
 * after init. */
static dem_ctx *restart_setup(void)
{
    int a, s;
    dem_ctx *ctx = setup(1, 5, &a, &s);
    const double pt[3] = {0, 0, 0}, nn[3] = {0, 0, 1};
    dem_part_create_plane(ctx, pt, nn, s, NULL);
    const int types[2] = {add_type(ctx, "cube8", a), add_type(ctx, "grit_5x5x8", s)};
    const double frac[2] = {0.3, 0.7};
    dem_clump_insert_spec sp = {.name = "pour", .region = box40, .mass_rate_kg_s = 0.2,
                                .n_types = 2, .types = types, .mass_fraction = frac,
                                .v_m_s = {0, 0, -0.3}, .w_rad_s = {0, 4, 0}};
    dem_clump_insert_add(ctx, &sp, NULL);
    return ctx;
}

/* 4. Restart in the middle of a mass-rate insertion (a drawn type pending): 2N steps straight
 *    vs N -> restart file -> fresh ctx -> N gives the same bodies (==) and inserter stats. */
static void restart_mid_insert(void)
{
    dem_ctx *A = restart_setup();
    EXPECT_CODE(dem_ctx_init(A), DEM_OK, "init");
    const long N = (long)(0.06 / dem_ctx_get_dt(A));
    dem_ctx_step(A, 2 * N);
    dem_ctx *B = restart_setup();
    dem_ctx_init(B);
    dem_ctx_step(B, N);
    dem_clump_insert_stats sh;
    dem_clump_insert_get_stats(B, 0, &sh);
    EXPECT_CODE(dem_io_restart_write(B, "clump_rate_restart.h5"), DEM_OK, "restart write");
    dem_ctx_free(&B);
    dem_ctx *C = restart_setup();
    EXPECT_CODE(dem_io_restart_read(C, "clump_rate_restart.h5"), DEM_OK, "restart read");
    dem_ctx_step(C, N);
    dem_clump_insert_stats sa, sc;
    dem_clump_insert_get_stats(A, 0, &sa);
    dem_clump_insert_get_stats(C, 0, &sc);
    printf("restart: %ld bodies at the restart point, %ld / %ld at the end (%.5g / %.5g kg)\n",
           sh.placed, sa.placed, sc.placed, sa.mass_kg, sc.mass_kg);
    EXPECT_TRUE(sh.placed >= 3 && sa.placed > sh.placed + 3, "bodies before and after the restart");
    EXPECT_TRUE(sa.placed == sc.placed && sa.mass_kg == sc.mass_kg && sa.failed == sc.failed,
                "inserter stats equal (==)");
    int same = dem_clump_count(A) == dem_clump_count(C);
    for (long b = 0; same && b < dem_clump_count(A); b++) {
        dem_clump x, y;
        dem_clump_get(A, b, &x);
        dem_clump_get(C, b, &y);
        same = !memcmp(&x, &y, sizeof x);
    }
    EXPECT_TRUE(same, "every body bit-identical after the restart");
    dem_ctx_free(&A);
    dem_ctx_free(&C);
    remove("clump_rate_restart.h5");
}

int main(void)
{
    mass_rate();
    double q1[40][4], q2[40][4], q3[40][4], x1[40][3], x2[40][3], x3[40][3];
    const long n1 = count_rate(11, q1, x1), n2 = count_rate(11, q2, x2),
               n3 = count_rate(12, q3, x3);
    EXPECT_TRUE(n1 == 40 && n2 == 40 && n3 == 40, "40 bodies each run");
    EXPECT_TRUE(!memcmp(q1, q2, sizeof q1) && !memcmp(x1, x2, sizeof x1),
                "same seed: the same poses (==)");
    EXPECT_TRUE(memcmp(x1, x3, sizeof x1) != 0, "another seed: other positions");
    double mz[3] = {0, 0, 0};
    for (int b = 0; b < 40; b++) { /* R e_z, third column of R(q) */
        const double w = q1[b][0], x = q1[b][1], y = q1[b][2], z = q1[b][3];
        mz[0] += 2 * (x * z + w * y) / 40;
        mz[1] += 2 * (y * z - w * x) / 40;
        mz[2] += (1 - 2 * (x * x + y * y)) / 40;
    }
    const double mzn = sqrt(mz[0] * mz[0] + mz[1] * mz[1] + mz[2] * mz[2]);
    EXPECT_ABS(mzn, 0.0, 0.35, "orientations spread: |mean of R e_z| over 40 bodies");
    energy_above();
    restart_mid_insert();
    return check_summary();
}
