/* The validation elevator's casing (models/src/elevator.c, [assumed] dimensions) lets the
 * buckets pass: along the whole nominal belt path (1 cm steps), a 2.5 mm sphere at each of the
 * bucket's 8 outer corners is accepted by the solver's overlap check against all casing parts
 * (walls, floor, boot slopes, divider, hood, chutes): every clearance >= 2.5 mm. The tightest
 * is the sheet's feed chute outlet at x = -0.20 m against the buckets' reach of 0.197 m (3 mm,
 * narrower than a 6 mm sphere, so nothing jams there). And the check
 * has teeth: a casing with its outer walls moved in to 0.19 m (inside the buckets' reach of
 * 0.197 m) is refused by mdl_casing_check and, built anyway, collides.
 * The casing is derived from the machine (mdl_casing_derive): on the rig every dimension is the
 * documented one (docs/coupled-run.md, value for value, to the bit), and on the industrial example
 * (examples/grain-elevator.machine.yaml: r 0.3 m, 12 m centres, 2.09 L buckets), with nothing
 * of its casing given, the buckets clear every wall along the whole loop too. */
#include "lab_bucket.h"
#include "check.h"
#include "lab_casing.h"

#include <stdlib.h>

#include <dem/dem.h>
#include <dem/part.h>
#include <mdl/elevator.h>
#include <cpl/sim.h>

static int collisions(const mdl_casing *c, const double *vert, double r, double H, int *checked)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    int bad = 0;
    const double L = 2 * H + 2 * M_PI * r;
    *checked = 0;
    for (double s = 0; s < L; s += 0.01) {
        dem_ctx *d;
        dem_ctx_create(&d);
        int mat;
        const dem_material steel = {"steel", 7850, 0, 8.08e10, 0.3};
        dem_material_add(d, &steel, &mat);
        int first;
        if (mdl_casing_build(m, c, d, mat, mat, &first)) {
            printf("build: %s\n", mdl_ctx_errmsg(m));
            bad++;
        }
        double p[3], a, R[9];
        cpl_path_eval(r, H, s, p, &a, NULL);
        cpl_bucket_rotation(a, R);
        const int outer[8] = {0, 1, 2, 3, 4, 5, 6, 7}; /* outer profile, both sides */
        for (int q = 0; q < 8; q++) {
            const double *l = vert + 3 * outer[q];
            dem_particle sp = {.radius_m = 0.0025, .material = mat};
            for (int i = 0; i < 3; i++)
                sp.x_m[i] = p[i] + R[3 * i] * l[0] + R[3 * i + 1] * l[1] + R[3 * i + 2] * l[2];
            if (dem_particle_add(d, &sp, 1, NULL)) {
                if (bad < 3) printf("  s = %.3f m, corner %d at (%.3f, %.3f, %.3f): %s\n", s, q,
                                    sp.x_m[0], sp.x_m[1], sp.x_m[2], dem_ctx_errmsg(d));
                bad++;
            }
            (*checked)++;
        }
        dem_ctx_free(&d);
    }
    mdl_ctx_free(&m);
    return bad;
}

int main(void)
{
    const double r = 0.125, H = 1.60;
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_bucket b = lab_bucket();
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    mdl_bucket_mesh(m, &b, vert, tri);
    mdl_casing c;
    EXPECT_CODE(lab_casing(&c), 0, "the lab casing");
    EXPECT_CODE(mdl_casing_check(m, &c, r, H, b.rear_offset_m + b.projection_m, b.height_m, NULL),
                MDL_OK, "default casing passes its check");
    int n;
    int bad = collisions(&c, vert, r, H, &n);
    printf("checked %d corner positions\n", n);
    EXPECT_TRUE(n > 3000, "the whole loop was sampled");
    EXPECT_CODE(bad, 0, "bucket corners (2.5 mm spheres) colliding with the casing");
    mdl_casing narrow = c;
    narrow.outer_x_m = 0.19;
    EXPECT_CODE(mdl_casing_check(m, &narrow, r, H, b.rear_offset_m + b.projection_m, b.height_m,
                                 NULL),
                MDL_E_INPUT, "outer walls inside the buckets' reach are refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "outer_x_m", "the message names the field");
    EXPECT_TRUE(collisions(&narrow, vert, r, H, &n) > 0, "and, built anyway, collide");

    /* the rig's casing dimensions as docs/coupled-run.md lists them ("The machine geometry") */
    {
        const double e = 0.072, h = 0.070, sw = sqrt((r + e) * (r + e) + h * h);
        const double want[] = {0.09, r + e + 0.063, r - 0.015, 0.20, H - 0.20, -(sw + 0.020),
                               0.13, H + sw + 0.040, 0.33, 0.50, H - 0.35, H - 0.05, -0.20,
                               0.35, 0.10 / cos(M_PI / 4), M_PI / 4, r + e + 0.018, H - 0.18,
                               0.25, M_PI / 4, 0.005, 0};
        const double got[] = {c.half_width_m, c.outer_x_m, c.divider_x_m, c.divider_z_m[0],
                              c.divider_z_m[1], c.boot_floor_z_m, c.boot_floor_half_m,
                              c.roof_z_m, c.feed_opening_z_m[0], c.feed_opening_z_m[1],
                              c.discharge_opening_z_m[0], c.discharge_opening_z_m[1],
                              c.feed_outlet_m[0], c.feed_outlet_m[1], c.feed_length_m,
                              c.feed_angle_rad, c.discharge_lip_m[0], c.discharge_lip_m[1],
                              c.discharge_length_m, c.discharge_angle_rad, c.wall_m,
                              c.boot_clearance_m};
        int same = 0;
        for (size_t i = 0; i < sizeof want / sizeof *want; i++) same += want[i] == got[i];
        EXPECT_CODE(same, (int)(sizeof want / sizeof *want),
                    "the derived rig casing is the documented one, value for value");
    }
    /* the industrial example: derived casing, no dimension given */
    {
        const char *src = getenv("ELEVSIM_SOURCE_DIR");
        char path[4096];
        snprintf(path, sizeof path, "%s/examples/grain-elevator.machine.yaml", src ? src : "../..");
        drive_params P;
        mdl_bucket g;
        mdl_casing cg;
        EXPECT_CODE(mdl_machine_load(m, path, &P), MDL_OK, "the grain elevator loads");
        EXPECT_CODE(mdl_bucket_of_machine(m, path, &g), MDL_OK, "its bucket");
        EXPECT_CODE(mdl_casing_for_machine(m, path, &P, &g, &cg), MDL_OK, "its casing");
        const double eg = g.rear_offset_m + g.projection_m;
        EXPECT_CODE(mdl_casing_check(m, &cg, P.drum_radius_m, P.head_height_m, eg, g.height_m,
                                     NULL), MDL_OK, "the derived casing passes its check");
        printf("grain elevator casing: outer x %.4f m, divider z %.3f .. %.3f m, floor z %.4f m, "
               "roof z %.4f m, feed outlet (%.4f, %.4f) m\n", cg.outer_x_m, cg.divider_z_m[0],
               cg.divider_z_m[1], cg.boot_floor_z_m, cg.roof_z_m, cg.feed_outlet_m[0],
               cg.feed_outlet_m[1]);
        double vg[3 * MDL_BUCKET_NV];
        int tg[3 * MDL_BUCKET_NT];
        mdl_bucket_mesh(m, &g, vg, tg);
        int ng;
        EXPECT_CODE(collisions(&cg, vg, P.drum_radius_m, P.head_height_m, &ng), 0,
                    "grain elevator: bucket corners colliding with its derived casing");
        EXPECT_TRUE(ng > 20000, "the whole 25.9 m loop was sampled");
    }
    mdl_ctx_free(&m);
    return check_summary();
}
