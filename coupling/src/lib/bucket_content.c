/* The content test of a bucket (bucket_content.h). */
#include "bucket_content.h"

#include <math.h>
#include <stdio.h>

int cpl_bucket_content_init(cpl_bucket_content *c, const double *vert, size_t nv, const int *tri,
                            size_t nt, double heap_m, char *err, size_t errlen)
{
    *c = (cpl_bucket_content){.heap = heap_m > 0 ? heap_m : 0};
    if (mdl_ctx_create(&c->mctx)) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (!vert || !tri) {
        snprintf(err, errlen, "no bucket surface in the settings (bucket_vert)");
        return -1;
    }
    const double up[3] = {0, 0, 1};
    if (mdl_bucket_volume_create(c->mctx, vert, nv, tri, nt, up, &c->bv) ||
        mdl_bucket_volume_get_brim(c->bv, &c->brim, &c->Vk)) {
        snprintf(err, errlen, "%s", mdl_ctx_errmsg(c->mctx));
        return -1;
    }
    for (size_t i = 0; i < nv; i++) {
        const double *x = vert + 3 * i;
        c->reach = fmax(c->reach, sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
    }
    return 0;
}

void cpl_bucket_content_free(cpl_bucket_content *c)
{
    mdl_bucket_volume_free(&c->bv);
    mdl_ctx_free(&c->mctx);
}

double cpl_bucket_content_of(const cpl_bucket_content *c, const double p[3], const double R[9],
                             const dem_particle_view *v, long *count,
                             void (*each)(void *u, const dem_particle_view *v, size_t i),
                             void *u)
{
    const double r2 = (c->reach + c->heap) * (c->reach + c->heap);
    double m = 0;
    long n = 0;
    if (count) *count = 0;
    if (!c->bv) return 0; /* an open bucket surface: no interior */
    for (size_t i = 0; i < v->n; i++) {
        const double dx = v->x[i] - p[0], dy = v->y[i] - p[1], dz = v->z[i] - p[2];
        if (dx * dx + dy * dy + dz * dz > r2) continue;
        double l[3] = {R[0] * dx + R[3] * dy + R[6] * dz, /* R^T (x - p): bucket frame */
                       R[1] * dx + R[4] * dy + R[7] * dz, R[2] * dx + R[5] * dy + R[8] * dz};
        /* the heap above the brim is judged on the brim's cross-section */
        if (l[2] >= c->brim && l[2] <= c->brim + c->heap) l[2] = c->brim - 1e-9;
        int in = 0;
        mdl_bucket_volume_eval_inside(c->bv, l, &in);
        if (!in) continue;
        m += v->m[i], n++;
        if (each) each(u, v, i);
    }
    if (count) *count = n;
    return m;
}
