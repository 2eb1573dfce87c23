/* The bucket wear map (cpl/wear_map.h) against an analytic case: two parts of the sheet's
 * bucket mesh (mdl/bucket.h) standing upright, a 3 mm ABS sphere in each driven at a constant
 * 0.2 m/s without spin across the cavity floor under gravity (mu = 0.4, gross sliding the whole
 * time, as tests/dem/parts/wear.c): in bucket 0 across the belt (y), in bucket 1 outward (x).
 *
 * Claims:
 *  - the sheet's 28 triangles fall into the regions by construction of the mesh: 2 lip, 2 front
 *    inner, 2 front outer, 2 floor, 2 underside, 4 back (inner, rim), 2 belt side (outer rear), 12 sides; the
 *    region areas add up to the mesh area (1e-12);
 *  - summed over the two buckets, the map's sliding work is mu m g (d_0 + d_1) (1 %, as the DEM
 *    test), all of it on the cavity floor (other regions exactly 0), per-area intensity
 *    W / (2 A_floor), and per triangle the map is the sum of the two parts' accounts (1e-12);
 *  - a bucket part without wear is refused with a message. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "lab_bucket.h"
#include "check.h"
#include "../dem/parts/parts_common.h"

#include <cpl/wear_map.h>
#include <dem/dem.h>
#include <dem/wear.h>
#include <mdl/bucket.h>

#define V_SLIDE 0.2

int main(void)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    const mdl_bucket b = lab_bucket();
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT], region[MDL_BUCKET_NT];
    if (mdl_bucket_mesh(m, &b, vert, tri)) return 1;
    EXPECT_CODE(cpl_wear_classify(vert, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, region), CPL_OK,
                "classify the sheet's bucket");
    int count[CPL_WEAR_N_REGIONS] = {0};
    for (int t = 0; t < MDL_BUCKET_NT; t++) count[region[t]]++;
    const int want[CPL_WEAR_N_REGIONS] = {2, 2, 2, 2, 2, 4, 2, 12};
    for (int r = 0; r < CPL_WEAR_N_REGIONS; r++) {
        char what[64];
        snprintf(what, sizeof what, "triangles in region %s", cpl_wear_region_name(r));
        EXPECT_CODE(count[r], want[r], what);
    }

    setup s = make_ctx(0.5, 0.4);
    int part[3];
    for (int k = 0; k < 3; k++) {
        if (fail_msg(s.ctx, dem_part_create_trimesh(s.ctx, vert, MDL_BUCKET_NV, tri,
                                                    MDL_BUCKET_NT, s.steel, &part[k]), "mesh"))
            return 1;
        const double pos[3] = {0.3 * k, 0, 0}, R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        dem_part_set_pose(s.ctx, part[k], pos, R);
        if (k < 2 && fail_msg(s.ctx, dem_part_set_wear(s.ctx, part[k], 1e-4, 2e9), "wear"))
            return 1;
    }
    const double mg = sphere_mass(R_SPHERE) * DEM_GRAVITY_EARTH_M_S2;
    const double z = b.wall_m + R_SPHERE - hertz_overlap(mg, R_SPHERE);
    const double x0[2][3] = {{0.025, -0.01, z}, {0.3 + 0.015, 0.01, z}};
    const double v[2][3] = {{0, V_SLIDE, 0}, {V_SLIDE, 0, 0}}, w0[3] = {0, 0, 0};
    int64_t id[2];
    for (int k = 0; k < 2; k++) {
        dem_particle p = {.x_m = {x0[k][0], x0[k][1], x0[k][2]},
                          .v_m_s = {v[k][0], v[k][1], v[k][2]}, .radius_m = R_SPHERE,
                          .material = s.abs};
        if (fail_msg(s.ctx, dem_particle_add(s.ctx, &p, 0, &id[k]), "add")) return 1;
    }
    if (fail_msg(s.ctx, dem_ctx_init(s.ctx), "init")) return 1;
    const long n = (long)(0.1 / dem_ctx_get_dt(s.ctx) + 0.5);
    for (long i = 0; i < n; i++) {
        if (fail_msg(s.ctx, dem_ctx_step(s.ctx, 1), "step")) return 1;
        for (int k = 0; k < 2; k++) dem_particle_set_velocity(s.ctx, id[k], v[k], w0);
    }
    double d = 0;
    for (int k = 0; k < 2; k++) {
        dem_particle q;
        dem_particle_get(s.ctx, id[k], &q);
        d += k ? q.x_m[0] - x0[k][0] : q.x_m[1] - x0[k][1];
    }
    cpl_wear_map map;
    char err[256];
    int rc = cpl_wear_map_collect(s.ctx, part, 2, vert, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, &map,
                                  err, sizeof err);
    EXPECT_CODE(rc, CPL_OK, "collect the map of two buckets");
    if (rc) {
        printf("%s\n", err);
        return check_summary();
    }
    EXPECT_CODE(map.n_buckets, 2, "buckets summed");
    double A = 0, Ar = 0;
    for (int t = 0; t < MDL_BUCKET_NT; t++) A += map.area_m2[t];
    for (int r = 0; r < CPL_WEAR_N_REGIONS; r++) Ar += map.region_area_m2[r];
    EXPECT_REL(Ar, A, 1e-12, "region areas add up to the mesh area [m^2]");
    printf("slid %.6f m in total; map work %.6e J\n", d, map.total_work_J);
    EXPECT_REL(map.total_work_J, 0.4 * mg * d, 0.01, "sliding work of both buckets = mu m g d [J]");
    EXPECT_REL(map.region_work_J[CPL_WEAR_BOTTOM_INNER], map.total_work_J, 1e-12,
               "all of it on the cavity floor [J]");
    EXPECT_REL(cpl_wear_map_region_intensity(&map, CPL_WEAR_BOTTOM_INNER),
               map.total_work_J / (2 * map.region_area_m2[CPL_WEAR_BOTTOM_INNER]), 1e-12,
               "floor intensity = W / (2 A_floor) [J/m^2]");
    double W0[MDL_BUCKET_NT], W1[MDL_BUCKET_NT], dev = 0;
    dem_part_get_wear(s.ctx, part[0], W0, NULL, NULL, NULL, MDL_BUCKET_NT);
    dem_part_get_wear(s.ctx, part[1], W1, NULL, NULL, NULL, MDL_BUCKET_NT);
    for (int t = 0; t < MDL_BUCKET_NT; t++)
        dev = fmax(dev, fabs(map.sliding_work_J[t] - W0[t] - W1[t]));
    EXPECT_ABS(dev, 0, 1e-12 * map.total_work_J, "per triangle: the sum of the two parts [J]");
    EXPECT_CODE(cpl_wear_map_write(&map, vert, tri, "wear_map_test", 1, err, sizeof err), CPL_OK,
                "tables and PNG written");
    cpl_wear_map_free(&map);
    rc = cpl_wear_map_collect(s.ctx, part, 3, vert, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, &map,
                              err, sizeof err);
    EXPECT_CODE(rc, CPL_E_INPUT, "a bucket without wear refused");
    EXPECT_HAS(err, "not switched on", "message says why");
    dem_ctx_free(&s.ctx);
    mdl_ctx_free(&m);
    return check_summary();
}
