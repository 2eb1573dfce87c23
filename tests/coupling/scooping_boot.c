/* The boot shaped to the buckets' path (mdl_casing.boot_clearance_m, models/src/elevator.c):
 * the floor part is a half-cylinder trough about the boot drum axis of radius R = the rim
 * corner's sweep sqrt((r + e)^2 + h^2) = 0.2091 m + clearance. Checked with the solver's own
 * overlap test (a particle touching a part is refused):
 *  - along the trough (bottom, 30, 60 and 82.5 deg off it: strip vertices) a 3 mm sphere
 *    whose centre is 3.1 mm inside R is accepted and one 2.9 mm inside is refused: the surface
 *    is the circle R to 0.1 mm at the vertices of its 48 strips (chord sag 0.12 mm between
 *    them), not the flat floor of the default boot (at its -0.229 m a probe at 30 deg would be
 *    far from any wall);
 *  - a 3 mm sphere just outside the trough rim on each 45-deg slope touches it (the slopes start
 *    at the rim, no gap for spheres to fall through);
 *  - the bucket's 8 outer corners (2.5 mm spheres) clear every casing part along the whole loop;
 *  - the check refuses a negative clearance and a floor that is not sweep + clearance, naming
 *    the key. */
#include "lab_bucket.h"
#include "check.h"
#include "lab_casing.h"

#include <dem/dem.h>
#include <dem/part.h>
#include <mdl/elevator.h>
#include <cpl/sim.h>

static dem_ctx *casing_ctx(const mdl_casing *c, int *mat)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    dem_ctx *d;
    dem_ctx_create(&d);
    const dem_material steel = {"steel", 7850, 0, 8.08e10, 0.3};
    dem_material_add(d, &steel, mat);
    int first;
    if (mdl_casing_build(m, c, d, *mat, *mat, &first)) printf("build: %s\n", mdl_ctx_errmsg(m));
    mdl_ctx_free(&m);
    return d;
}

/* 1 when a sphere of radius rad at (x, 0, z) is accepted (touches no part) */
static int fits(const mdl_casing *c, double x, double z, double rad)
{
    int mat;
    dem_ctx *d = casing_ctx(c, &mat);
    dem_particle sp = {.radius_m = rad, .material = mat, .x_m = {x, 0, z}};
    const int ok = dem_particle_add(d, &sp, 1, NULL) == DEM_OK;
    dem_ctx_free(&d);
    return ok;
}

int main(void)
{
    const double r = 0.125, H = 1.60, clear = 0.012;
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_bucket b = lab_bucket();
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    mdl_bucket_mesh(m, &b, vert, tri);
    const double e = b.rear_offset_m + b.projection_m;
    const double sweep = sqrt((r + e) * (r + e) + b.height_m * b.height_m), R = sweep + clear;
    mdl_casing c;
    EXPECT_CODE(lab_casing(&c), 0, "the lab casing");
    c.boot_clearance_m = clear;
    c.boot_floor_z_m = -R;
    EXPECT_CODE(mdl_casing_check(m, &c, r, H, e, b.height_m, NULL), MDL_OK, "shaped boot passes");
    EXPECT_REL(R, 0.2211, 1e-3, "trough radius [m] = sweep 0.2091 + 0.012");
    const double deg[4] = {0, 30, 60, 82.5}, rad = 0.003;
    for (int i = 0; i < 4; i++) {
        const double a = deg[i] * M_PI / 180; /* angle from the bottom */
        const double rin = R - rad - 1e-4, rout = R - rad + 1e-4;
        printf("%4.1f deg off the bottom: at %.4f m %s, at %.4f m %s\n", deg[i], rin,
               fits(&c, rin * sin(a), -rin * cos(a), rad) ? "fits" : "touches", rout,
               fits(&c, rout * sin(a), -rout * cos(a), rad) ? "fits" : "touches");
        EXPECT_TRUE(fits(&c, rin * sin(a), -rin * cos(a), rad), "3.1 mm inside R: clear");
        EXPECT_TRUE(!fits(&c, rout * sin(a), -rout * cos(a), rad), "2.9 mm inside R: touches");
    }
    for (int s = -1; s <= 1; s += 2) { /* on the slope, 1 mm outward of the rim */
        const double x = s * (R + 0.001), z = 0.001 + rad * 0.5;
        EXPECT_TRUE(!fits(&c, x, z, rad), "a sphere at the trough's rim touches the slope");
    }
    /* the buckets clear the shaped casing along the whole loop */
    int bad = 0, n = 0;
    const double L = 2 * H + 2 * M_PI * r;
    for (double s = 0; s < L; s += 0.01) {
        int mat;
        dem_ctx *d = casing_ctx(&c, &mat);
        double p[3], a, Rb[9];
        cpl_path_eval(r, H, s, p, &a, NULL);
        cpl_bucket_rotation(a, Rb);
        for (int q = 0; q < 8; q++, n++) {
            const double *l = vert + 3 * q;
            dem_particle sp = {.radius_m = 0.0025, .material = mat};
            for (int i = 0; i < 3; i++)
                sp.x_m[i] = p[i] + Rb[3 * i] * l[0] + Rb[3 * i + 1] * l[1] + Rb[3 * i + 2] * l[2];
            if (dem_particle_add(d, &sp, 1, NULL)) bad++;
        }
        dem_ctx_free(&d);
    }
    printf("checked %d corner positions\n", n);
    EXPECT_TRUE(n > 3000, "the whole loop was sampled");
    EXPECT_CODE(bad, 0, "bucket corners colliding with the shaped casing");
    mdl_casing neg = c;
    neg.boot_clearance_m = -0.001;
    EXPECT_CODE(mdl_casing_check(m, &neg, r, H, e, b.height_m, NULL), MDL_E_INPUT,
                "negative clearance refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "boot_clearance_m", "the message names the key");
    mdl_casing off = c;
    off.boot_floor_z_m = -(R + 0.01);
    EXPECT_CODE(mdl_casing_check(m, &off, r, H, e, b.height_m, NULL), MDL_E_INPUT,
                "a trough not at sweep + clearance is refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "boot trough radius", "the message says what");
    mdl_ctx_free(&m);
    return check_summary();
}
