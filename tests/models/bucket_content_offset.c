/* The content's lever arm on the belt (mdl_bucket_content_offset, a closed form over the cavity's
 * profile) against the interior of the bucket's own mesh (mdl_bucket_volume: the hole's
 * cross-sections of the triangle mesh, another representation of the same bucket): the centroid
 * in x (outward from the pitch line) of the mesh frame's grid points inside the interior below
 * the level that holds k_phi V_k (mdl_bucket_volume_eval_inverse), on the validation elevator's
 * bucket and on a wide grain bucket, at k_phi 0.1 .. 1. */
#include "check.h"

#include <mdl/bucket.h>
#include <mdl/bucket_volume.h>
#include <mdl/ctx.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The grid centroid x of the interior below the level holding k V_k. */
static double grid_offset(mdl_ctx *m, const mdl_bucket *b, double k)
{
    mdl_bucket_volume *bv = NULL;
    double Vk, h, lvl, sx = 0;
    long n = 0;
    if (mdl_bucket_volume_create_parametric(m, b, &bv)) return NAN;
    mdl_bucket_volume_get_brim(bv, &lvl, &Vk);
    mdl_bucket_volume_eval_inverse(bv, k * Vk, &h);
    const int N = 600;
    const double x0 = 0, x1 = b->rear_offset_m + 2 * b->projection_m, z1 = b->height_m;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            const double x[3] = {x0 + (i + 0.5) * (x1 - x0) / N, 0, (j + 0.5) * z1 / N};
            int in = 0;
            mdl_bucket_volume_eval_inside(bv, x, &in);
            if (in && x[2] < h) sx += x[0], n++;
        }
    mdl_bucket_volume_free(&bv);
    return n ? sx / n : NAN;
}

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    const mdl_bucket rig = {0.100, 0.070, 0.070, 15 * M_PI / 180, 0.002, 0.002};
    const mdl_bucket grain = {0.200, 0.125, 0.110, 15 * M_PI / 180, 0.004, 0.005};
    const mdl_bucket *bs[2] = {&rig, &grain};
    const char *name[2] = {"rig", "grain"};
    for (int i = 0; i < 2; i++)
        for (double k = 0.1; k <= 1.0001; k += 0.3) {
            const double e = mdl_bucket_content_offset(bs[i], k), g = grid_offset(m, bs[i], k);
            char what[128];
            snprintf(what, sizeof what, "%s bucket at k_phi %.1f: lever arm %.5f m against the "
                     "mesh's %.5f m", name[i], k, e, g);
            EXPECT_REL(e, g, 0.01, what);
        }
    mdl_ctx_free(&m);
    return check_summary();
}
