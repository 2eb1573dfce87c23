/* Snapshots of a clump run carry the bodies: /clump (body index per particle, -1 for a free
 * sphere) and /clumps/{position_m, orientation_wxyz, velocity_m_s, angular_velocity_rad_s,
 * type, index, first_id}, equal (==, they are copies) to dem_clump_get after some steps of
 * two tumbling bodies and a sphere; the XDMF lists the clump attribute; a snapshot of a
 * clump-free run has neither (its files are unchanged by the clump code). */
#include <dem/dem.h>
#include <dem/clump.h>
#include <dem/io.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "dem_mats.h"
#include "../io/h5read_io.h"

static dem_ctx *setup(int with_clumps)
{
    int id;
    dem_ctx *ctx = test_ctx_abs(&id);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    dem_pair_set(ctx, id, id, &p);
    dem_particle s = {.x_m = {0.05, 0, 0}, .radius_m = 0.003};
    dem_particle_add(ctx, &s, 1, NULL);
    if (with_clumps) {
        double o[16][3], r[16];
        size_t n;
        dem_clump_preset("grit_5x5x8", 0, 0, o, r, 16, &n);
        dem_clump_template t = {.name = "grit", .n = n, .offset_m = (const double(*)[3])o,
                                .radius_m = r};
        int type;
        dem_clump_type_add(ctx, &t, &type);
        dem_clump a = {.type = type, .x_m = {0, 0, 0}, .q = {1, 0.2, 0, 0},
                       .v_m_s = {0.1, 0, 0}, .w_rad_s = {3, 20, -5}};
        dem_clump b = {.type = type, .x_m = {0, 0.02, 0}, .q = {0.5, 0.5, 0.5, 0.5},
                       .w_rad_s = {-7, 0, 11}};
        dem_clump_add(ctx, &a, 1, NULL);
        dem_clump_add(ctx, &b, 1, NULL);
    }
    dem_ctx_init(ctx);
    return ctx;
}

int main(void)
{
    mkdir("clumpsnap", 0777);
    dem_ctx *ctx = setup(1);
    dem_io_snap *sn;
    EXPECT_CODE(dem_io_snap_open(ctx, "clumpsnap/c", &sn), DEM_OK, "open series");
    dem_ctx_step(ctx, 300);
    EXPECT_CODE(dem_io_snap_write(sn), DEM_OK, "write snapshot");
    if (dem_ctx_errmsg(ctx)[0]) printf("message: %s\n", dem_ctx_errmsg(ctx));
    dem_io_snap_close(&sn);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t f = H5Fopen("clumpsnap/c_000000.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_TRUE(f >= 0, "snapshot file opens");
    size_t n;
    double *pos = h5r_doubles(f, "/clumps/position_m", &n);
    double *q = h5r_doubles(f, "/clumps/orientation_wxyz", &n);
    double *vel = h5r_doubles(f, "/clumps/velocity_m_s", &n);
    double *ang = h5r_doubles(f, "/clumps/angular_velocity_rad_s", &n);
    int64_t *idx = h5r_int64(f, "/clumps/index", &n);
    int64_t *first = h5r_int64(f, "/clumps/first_id", &n);
    int64_t *cl = h5r_int64(f, "/clump", &n);
    int64_t *ids = h5r_int64(f, "/id", &n);
    EXPECT_TRUE(pos && q && vel && ang && idx && first && cl && ids, "all clump datasets present");
    if (pos && q && vel && ang && idx && first && cl && ids) {
        int same = 1;
        for (int b = 0; b < 2; b++) {
            dem_clump c;
            dem_clump_get(ctx, b, &c);
            same &= idx[b] == b && !memcmp(pos + 3 * b, c.x_m, sizeof c.x_m) &&
                    !memcmp(q + 4 * b, c.q, sizeof c.q) && !memcmp(vel + 3 * b, c.v_m_s, sizeof c.v_m_s) &&
                    !memcmp(ang + 3 * b, c.w_rad_s, sizeof c.w_rad_s);
        }
        EXPECT_TRUE(same, "body poses and velocities equal dem_clump_get (==)");
        EXPECT_TRUE(first[0] == 2 && first[1] == 18, "first member ids 2 and 18 (sphere is 1)");
        int ok = 1;
        for (size_t i = 0; i < n; i++) {
            long want = ids[i] == 1 ? -1 : (ids[i] < 18 ? 0 : 1);
            ok &= cl[i] == want;
        }
        EXPECT_TRUE(ok, "/clump: -1 for the sphere, the body index for members");
        /* /mass_kg: a member's share of its body (its contact mass is the body's) */
        size_t nm;
        double *mk = h5r_doubles(f, "/mass_kg", &nm);
        dem_particle_view v;
        dem_particle_get_view(ctx, &v);
        double msnap = 0, mview = 0;
        for (size_t i = 0; mk && i < nm; i++) msnap += mk[i];
        for (size_t i = 0; i < v.n; i++) mview += v.m[i];
        EXPECT_TRUE(mk && nm == v.n, "/mass_kg present, one per particle");
        EXPECT_REL(msnap, mview, 1e-12, "/mass_kg sums to the view's mass (members' shares)");
        free(mk);
    }
    free(pos), free(q), free(vel), free(ang), free(idx), free(first), free(cl), free(ids);
    if (f >= 0) H5Fclose(f);
    FILE *x = fopen("clumpsnap/c.xdmf", "r");
    char buf[16384] = "";
    if (x) {
        size_t got = fread(buf, 1, sizeof buf - 1, x);
        buf[got] = '\0';
        fclose(x);
    }
    EXPECT_TRUE(strstr(buf, "Attribute Name=\"clump\"") != NULL, "the XDMF lists the clump attribute");
    dem_ctx_free(&ctx);

    ctx = setup(0);
    dem_io_snap_open(ctx, "clumpsnap/free", &sn);
    dem_io_snap_write(sn);
    dem_io_snap_close(&sn);
    f = H5Fopen("clumpsnap/free_000000.h5", H5F_ACC_RDONLY, H5P_DEFAULT);
    hsize_t d[3];
    EXPECT_TRUE(f >= 0 && h5r_dims(f, "/clump", d) < 0 && H5Lexists(f, "/clumps", H5P_DEFAULT) <= 0,
                "a clump-free snapshot has no clump datasets");
    if (f >= 0) H5Fclose(f);
    dem_ctx_free(&ctx);
    return check_summary();
}
