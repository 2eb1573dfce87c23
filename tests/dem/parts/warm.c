/* A warm step with part contacts allocates nothing (docs/style.md §6): spheres resting on a plane, a
 * box, a cylinder's cap and a tessellated plane (on a vertex) are stepped without a rebuild;
 * the heap in use (glibc mallinfo2) must not change, and every part keeps its contact. */
#include <dem/dem.h>
#include <dem/part.h>

#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "parts_common.h"

static size_t heap_in_use(void)
{
    struct mallinfo2 mi = mallinfo2();
    return mi.uordblks + mi.hblkhd;
}

int main(void)
{
    setup s = make_ctx(0.3, 0.5);
    int parts[4];
    const double p0[3] = {0, 0, 0}, n[3] = {0, 0, 1}, h[3] = {0.01, 0.01, 0.01};
    dem_part_create_plane(s.ctx, p0, n, s.steel, &parts[0]);
    dem_part_create_box(s.ctx, h, s.steel, &parts[1]);
    dem_part_create_cylinder(s.ctx, 0.01, 0.02, s.steel, &parts[2]);
    double *v;
    int *t;
    size_t nv, nt;
    tess_square(5, 1e-3, &v, &nv, &t, &nt);
    dem_part_create_trimesh(s.ctx, v, nv, t, nt, s.steel, &parts[3]);
    free(v);
    free(t);
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double at[4][3] = {{-0.05, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0}, {0, -0.05, 0.005}};
    for (int k = 1; k < 4; k++) dem_part_set_pose(s.ctx, parts[k], at[k], I);
    const double top[4] = {0, 0.01, 0.01, 0.005};
    for (int k = 0; k < 4; k++) {
        dem_particle p = {.x_m = {at[k][0], at[k][1], top[k] + R_SPHERE}, .radius_m = R_SPHERE,
                          .material = s.abs};
        if (k == 0) p.x_m[0] -= 0.02; /* on the plane, away from the box */
        dem_particle_add(s.ctx, &p, 0, NULL);
    }
    EXPECT_CODE(dem_ctx_init(s.ctx), DEM_OK, "init");
    dem_ctx_step(s.ctx, 2000);
    long rb = dem_ctx_get_rebuilds(s.ctx);
    size_t before = heap_in_use();
    EXPECT_CODE(dem_ctx_step(s.ctx, 200), DEM_OK, "200 warm steps");
    size_t after = heap_in_use();
    EXPECT_TRUE(dem_ctx_get_rebuilds(s.ctx) == rb, "no rebuild during the warm steps");
    for (int k = 0; k < 4; k++) {
        long nc = 0;
        dem_part_get_contacts(s.ctx, parts[k], &nc);
        char w[64];
        snprintf(w, sizeof w, "part %d (shape %d) has its contact", k, k);
        EXPECT_TRUE(nc == 1, w);
    }
    printf("heap in use: before %zu B, after %zu B\n", before, after);
    EXPECT_TRUE(after == before, "warm steps with part contacts allocate zero bytes");
    dem_ctx_free(&s.ctx);
    return check_summary();
}
