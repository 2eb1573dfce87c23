/* The bucket catalogue (models/data/buckets.yaml, mdl/bucket_catalogue.h): every entry of every
 * family is a valid parametric bucket whose mesh-integrated water volume (mdl_bucket_volumes,
 * a divergence-theorem sum over the triangles) equals the closed-form prism volume of its
 * interior -- inner width (W - 2t) times the inner trapezoid
 *     A = (H - t)(B - t/cos a - t) + tan a (H^2 - t^2) / 2,  B = P - H tan a
 * (bottom depth B, the front's inner face offset t along its normal) -- to 1e-9; the V(h)
 * table's brim is the same volume. A machine file names an entry by family and size, its own
 * keys override the entry's; an unknown family, size or shape key is refused naming the file,
 * line and the known names (a misspelt key before any missing one). The air drag's default
 * frontal area is the catalogue bucket's face. */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <mdl/bucket_catalogue.h>
#include <mdl/bucket_volume.h>
#include <mdl/cfg.h>
#include <mdl/data.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>

static double prism_volume(const mdl_bucket *b)
{
    const double t = b->wall_m, H = b->height_m, a = b->front_tilt_rad;
    const double B = b->projection_m - H * tan(a);
    const double A = (H - t) * (B - t / cos(a) - t) + tan(a) * (H * H - t * t) / 2;
    return (b->width_m - 2 * t) * A;
}

static int every_entry(mdl_ctx *m)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/buckets.yaml", mdl_data_dir());
    mdl_cfg *cfg = NULL;
    EXPECT_CODE(mdl_cfg_open(m, path, &cfg), MDL_OK, "the catalogue opens");
    if (!cfg) return 0;
    mdl_node *fs = mdl_node_child(mdl_cfg_root(cfg), "families");
    int n = 0;
    for (size_t i = 0; fs && i < mdl_node_len(fs); i++) {
        const char *fam, *size;
        mdl_node *sz = mdl_node_child(mdl_node_at(fs, i, &fam), "sizes");
        double vlast = 0;
        for (size_t j = 0; sz && j < mdl_node_len(sz); j++, n++) {
            mdl_node_at(sz, j, &size);
            mdl_bucket b = (mdl_bucket){0};
            char what[160];
            snprintf(what, sizeof what, "%s %s", fam, size);
            EXPECT_CODE(mdl_bucket_catalogue_find(m, NULL, fam, size, &b), MDL_OK, what);
            EXPECT_CODE(mdl_bucket_check(m, &b), MDL_OK, what);
            double walls, cav, lev, vb;
            EXPECT_CODE(mdl_bucket_volumes(m, &b, &walls, &cav), MDL_OK, what);
            EXPECT_REL(cav, prism_volume(&b), 1e-9, what);
            mdl_bucket_volume *bv = NULL;
            EXPECT_CODE(mdl_bucket_volume_create_parametric(m, &b, &bv), MDL_OK, what);
            if (bv && !mdl_bucket_volume_get_brim(bv, &lev, &vb)) EXPECT_REL(vb, cav, 1e-6, what);
            mdl_bucket_volume_free(&bv);
            EXPECT_TRUE(cav > vlast, "sizes in order of volume");
            vlast = cav;
            printf("%-18s %4s: W %.3f P %.3f H %.3f tilt %2.0f deg t %.3f  V %.3f L\n", fam, size,
                   b.width_m, b.projection_m, b.height_m, b.front_tilt_rad * 180 / M_PI, b.wall_m,
                   cav * 1e3);
        }
    }
    mdl_cfg_close(&cfg);
    return n;
}

static void write_machine(const char *path, const char *shape)
{
    FILE *f = fopen(path, "w");
    fprintf(f, "elevsim: machine-1\nname: catalogue-test\nbelt:\n  thickness_m: 0.006\n"
               "buckets:\n  count: 60\n  shape:\n%s", shape);
    fclose(f);
}

static void refused(mdl_ctx *m, const char *shape, const char *what, const char *a, const char *b)
{
    char path[] = "bucket_catalogue_test.yaml";
    write_machine(path, shape);
    mdl_bucket bk;
    EXPECT_CODE(mdl_bucket_of_machine(m, path, &bk), MDL_E_INPUT, what);
    EXPECT_HAS(mdl_ctx_errmsg(m), a, what);
    EXPECT_HAS(mdl_ctx_errmsg(m), b, what);
    printf("%s: %s\n", what, mdl_ctx_errmsg(m));
    unlink(path);
}

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    int n = every_entry(m);
    EXPECT_TRUE(n >= 20, "three families, several sizes each");

    /* by name, with an override of the wall */
    const char *path = "bucket_catalogue_test.yaml";
    write_machine(path, "    catalogue: din15234-deep\n    size: 160\n    wall_m: 0.003\n");
    mdl_bucket b;
    EXPECT_CODE(mdl_bucket_of_machine(m, path, &b), MDL_OK, "a catalogue bucket loads");
    EXPECT_ABS(b.width_m, 0.160, 1e-12, "width from the catalogue");
    EXPECT_ABS(b.projection_m, 0.104, 1e-12, "projection from the catalogue");
    EXPECT_ABS(b.front_tilt_rad * 180 / M_PI, 15, 1e-9, "the family's tilt");
    EXPECT_ABS(b.wall_m, 0.003, 1e-12, "the machine's wall overrides");
    EXPECT_ABS(b.rear_offset_m, 0.003, 1e-12, "rear wall on the belt face");
    /* the face the air drag sees (width x height; tests/models/motor_nameplate.c reads it
     * from a whole machine file) */
    EXPECT_REL(b.width_m * b.height_m, 0.160 * 0.114, 1e-12, "face of din15234-deep 160 [m2]");
    unlink(path);

    refused(m, "    catalogue: din15234-dep\n    size: 160\n", "unknown family", "din15234-dep",
            "known: din15231-shallow, din15233-medium, din15234-deep");
    refused(m, "    catalogue: din15234-deep\n    size: 150\n", "unknown size", "no size '150'",
            "known: 125, 160");
    refused(m, "    catalogue: din15234-deep\n", "size missing", "bucket_catalogue_test.yaml:8",
            "size");
    refused(m, "    catalog: din15234-deep\n    size: 160\n", "misspelt key",
            "bucket_catalogue_test.yaml:8", "unknown key 'catalog'");
    mdl_ctx_free(&m);
    return check_summary();
}
