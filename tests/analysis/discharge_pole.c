/* Verification: the pole method (eq 4.2-4.4) and the discharge start angle of eq 4.8 as the
 * discharge analysis computes them, and the bucket edge radii it uses, against the bucket mesh.
 *  - edge radii: the inner edge (top of the rear wall) and the outer edge (front lip) of the
 *    validation bucket on the head drum, vs the largest radius of the mesh's rim vertices on the
 *    rear and the front side (within the 2 mm wall: the cavity is the inner surface);
 *  - l_p = g / omega^2 exactly; the regime flips at l_p = r_outer and l_p = r_inner;
 *  - the regimes of the Table 8.1 speeds by the pole method for this bucket (printed with the
 *    book's observation; the boundary speeds are v = r_drum sqrt(g / r_edge));
 *  - eq 4.8: gamma = 90 deg at omega^2 = g / r_s (the mixed boundary of eq 4.4), 30 deg at
 *    omega^2 = 2 g / r_s, none below the mixed speed. */
#include <math.h>
#include <stdio.h>

#include "lab_bucket.h"
#include "check.h"
#include "lab_casing.h"

#include <cpl/discharge.h>
#include <mdl/bucket.h>
#include <mdl/table81.h>

int main(void)
{
    const double r = 0.125, H = 1.60, g = 9.80665;
    const mdl_bucket b = lab_bucket();
    cpl_discharge_geom geo;
    mdl_casing cas;
    EXPECT_CODE(lab_casing(&cas), 0, "the lab casing");
    EXPECT_CODE(cpl_discharge_geom_default(&b, &cas, r, H, g, &geo), CPL_OK, "geometry");
    double ri, ro;
    cpl_discharge_edge_radii(&geo, &ri, &ro);
    /* the mesh: rim vertices are those at the top (local z = height); rear ones at the
     * smallest local x, front ones at the largest */
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    EXPECT_CODE(mdl_bucket_mesh(m, &b, vert, tri), 0, "bucket mesh");
    mdl_ctx_free(&m);
    double ztop = -1, rear_r = INFINITY, front_r = 0;
    for (int i = 0; i < MDL_BUCKET_NV; i++) ztop = fmax(ztop, vert[3 * i + 2]);
    for (int i = 0; i < MDL_BUCKET_NV; i++) {
        const double x = vert[3 * i], z = vert[3 * i + 2];
        if (fabs(z - ztop) > 1e-9) continue;
        const double rr = hypot(r + x, z);
        rear_r = fmin(rear_r, rr), front_r = fmax(front_r, rr);
    }
    printf("edge radii: inner %.4f m (mesh rear rim %.4f), outer %.4f m (mesh front rim %.4f)\n",
           ri, rear_r, ro, front_r);
    EXPECT_ABS(ri, rear_r, b.wall_m + 1e-9, "inner edge radius vs mesh rear rim (wall 2 mm)");
    EXPECT_ABS(ro, front_r, b.wall_m + 1e-9, "outer edge radius vs mesh front rim (wall 2 mm)");

    double lp;
    const double w = 7.0;
    cpl_discharge_pole_regime(g, w, ri, ro, &lp);
    EXPECT_REL(lp, g / (w * w), 1e-15, "pole distance l_p = g / omega^2 (eq 4.3)");
    const double wo = sqrt(g / ro), wi = sqrt(g / ri); /* l_p = r_outer, l_p = r_inner */
    EXPECT_TRUE(cpl_discharge_pole_regime(g, 0.999 * wo, ri, ro, NULL) == CPL_REGIME_GRAVITY,
                "gravity just below l_p = r_outer");
    EXPECT_TRUE(cpl_discharge_pole_regime(g, 1.001 * wo, ri, ro, NULL) == CPL_REGIME_MIXED,
                "mixed just above l_p = r_outer");
    EXPECT_TRUE(cpl_discharge_pole_regime(g, 0.999 * wi, ri, ro, NULL) == CPL_REGIME_MIXED,
                "mixed just below l_p = r_inner");
    EXPECT_TRUE(cpl_discharge_pole_regime(g, 1.001 * wi, ri, ro, NULL) == CPL_REGIME_CENTRIFUGAL,
                "centrifugal just above l_p = r_inner");
    printf("pole-method boundaries as belt speeds: gravity|mixed %.3f m/s, mixed|centrifugal "
           "%.3f m/s (book observed: 0.69 < . < 0.79 and 0.79 < . < 0.89)\n", r * wo, r * wi);
    mdl_ctx *mc = NULL;
    mdl_table81 tab;
    mdl_ctx_create(&mc);
    if (mdl_table81_load(mc, NULL, &tab)) return printf("%s\n", mdl_ctx_errmsg(mc)), 1;
    mdl_ctx_free(&mc);
    for (int i = 0; i < tab.n; i++) {
        const double v = tab.row[i].belt_speed_m_s;
        const int reg = cpl_discharge_pole_regime(g, v / r, ri, ro, &lp);
        printf("  v = %.2f m/s: l_p = %.4f m -> %s (book: %s)\n", v, lp,
               cpl_discharge_regime_name(reg), cpl_discharge_regime_name(tab.row[i].regime));
    }
    /* the two slowest speeds are gravity and the fastest centrifugal by both pole and book */
    EXPECT_TRUE(cpl_discharge_pole_regime(g, 0.39 / r, ri, ro, NULL) == CPL_REGIME_GRAVITY,
                "0.39 m/s gravity by the pole method");
    EXPECT_TRUE(cpl_discharge_pole_regime(g, 1.97 / r, ri, ro, NULL) == CPL_REGIME_CENTRIFUGAL,
                "1.97 m/s centrifugal by the pole method");

    const double rs = 0.14;
    EXPECT_ABS(cpl_discharge_start_angle_eq48(g, rs, sqrt(g / rs)), 90, 1e-6,
               "eq 4.8 at the mixed speed of eq 4.4: 90 deg (top dead centre)");
    EXPECT_ABS(cpl_discharge_start_angle_eq48(g, rs, sqrt(2 * g / rs)), 30, 1e-9,
               "eq 4.8 at omega^2 = 2 g / r_s: 30 deg");
    EXPECT_TRUE(isnan(cpl_discharge_start_angle_eq48(g, rs, 0.99 * sqrt(g / rs))),
                "eq 4.8 has no start below the mixed speed");
    return check_summary();
}
