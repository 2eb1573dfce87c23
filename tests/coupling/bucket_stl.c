/* STL input for other buckets (mdl_bucket_read_stl): the sheet's parametric bucket written as
 * an ASCII STL in millimetres and read back with scale 1e-3 gives the same surface: 16 merged
 * vertices, 28 triangles, every triangle equal to the original within 1e-12 m (the reader goes
 * through the solver's STL reader and merges bit-identical vertices). A missing file is
 * MDL_E_IO naming the path. */
#include <stdlib.h>

#include "lab_bucket.h"
#include "check.h"

#include <mdl/bucket.h>
#include <mdl/elevator.h>

int main(void)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_bucket b = lab_bucket();
    double v[3 * MDL_BUCKET_NV];
    int t[3 * MDL_BUCKET_NT];
    mdl_bucket_mesh(m, &b, v, t);
    FILE *f = fopen("bucket_mm.stl", "w");
    fprintf(f, "solid bucket\n");
    for (int k = 0; k < MDL_BUCKET_NT; k++) {
        fprintf(f, "facet normal 0 0 0\n outer loop\n");
        for (int q = 0; q < 3; q++) {
            const double *p = v + 3 * t[3 * k + q];
            fprintf(f, "  vertex %.17g %.17g %.17g\n", 1e3 * p[0], 1e3 * p[1], 1e3 * p[2]);
        }
        fprintf(f, " endloop\nendfacet\n");
    }
    fprintf(f, "endsolid bucket\n");
    fclose(f);
    double *rv = NULL;
    int *rt = NULL;
    size_t nv = 0, nt = 0;
    int rc = mdl_bucket_read_stl(m, "bucket_mm.stl", 1e-3, &rv, &nv, &rt, &nt);
    EXPECT_CODE(rc, MDL_OK, "STL read");
    if (rc) printf("%s\n", mdl_ctx_errmsg(m));
    EXPECT_CODE((int)nv, MDL_BUCKET_NV, "merged vertices");
    EXPECT_CODE((int)nt, MDL_BUCKET_NT, "triangles");
    double err = 0;
    for (size_t k = 0; k < nt && !rc; k++)
        for (int q = 0; q < 3; q++)
            for (int c = 0; c < 3; c++)
                err = fmax(err, fabs(rv[3 * rt[3 * k + q] + c] - v[3 * t[3 * k + q] + c]));
    EXPECT_ABS(err, 0, 1e-12, "largest vertex difference [m]");
    free(rv), free(rt);
    rc = mdl_bucket_read_stl(m, "no_such_bucket.stl", 1, &rv, &nv, &rt, &nt);
    EXPECT_CODE(rc, MDL_E_IO, "missing file");
    EXPECT_HAS(mdl_ctx_errmsg(m), "no_such_bucket.stl", "message names the path");
    mdl_ctx_free(&m);
    return check_summary();
}
