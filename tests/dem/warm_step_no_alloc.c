/* A warm step allocates nothing (docs/style.md §6): buffers are sized at init and grow only at a
 * neighbour rebuild or an insertion. A compressed cluster of touching spheres in zero gravity
 * is stepped without a rebuild; the heap in use (glibc mallinfo2) must not change. */
#include <dem/dem.h>

#include <malloc.h>
#include <stdio.h>

#include "check.h"
#include "dem_mats.h"

static size_t heap_in_use(void)
{
    struct mallinfo2 mi = mallinfo2();
    return mi.uordblks + mi.hblkhd;
}

int main(void)
{
    int id;
    dem_ctx *ctx = test_ctx_abs(&id);
    dem_pair p = dem_pair_default();
    p.restitution = 0.3;
    dem_pair_set(ctx, id, id, &p);
    double g0[3] = {0, 0, 0};
    dem_ctx_set_gravity(ctx, g0);
    const double R = 0.003, a = 1.999 * R; /* slight overlap: every neighbour in contact */
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++)
            for (int k = 0; k < 8; k++) {
                dem_particle q = {.x_m = {i * a, j * a, k * a}, .radius_m = R, .material = id};
                dem_particle_add(ctx, &q, 0, NULL);
            }
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    dem_ctx_step(ctx, 10);
    long rb = dem_ctx_get_rebuilds(ctx), contacts = dem_ctx_get_contacts(ctx);
    size_t before = heap_in_use();
    EXPECT_CODE(dem_ctx_step(ctx, 50), DEM_OK, "50 warm steps");
    size_t after = heap_in_use();
    EXPECT_TRUE(dem_ctx_get_rebuilds(ctx) == rb, "no neighbour rebuild during the warm steps");
    printf("contacts: %ld before, %ld after the warm steps\n", contacts, dem_ctx_get_contacts(ctx));
    EXPECT_TRUE(contacts > 1000 && dem_ctx_get_contacts(ctx) > 0, "the cluster is in contact");
    printf("heap in use: before %zu B, after %zu B\n", before, after);
    EXPECT_TRUE(after == before, "warm steps allocate zero bytes");
    dem_ctx_free(&ctx);
    return check_summary();
}
