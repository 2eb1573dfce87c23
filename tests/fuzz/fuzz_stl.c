/* Fuzz harness: the STL reader (dem/part.h, ASCII and binary) and the mesh check behind it. */
#include <dem/dem.h>
#include <dem/part.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    dem_ctx *ctx = NULL;
    if (dem_ctx_create(&ctx)) return 0;
    dem_material m = {.name = "steel", .density_kg_m3 = 7850, .G_Pa = 79e9, .nu = 0.3};
    int mat = -1, part = -1;
    if (dem_material_add(ctx, &m, &mat) == DEM_OK) {
        int rc = dem_part_load_stl(ctx, fuzz_file("part.stl", data, size), 1e-3, mat, &part);
        fuzz_note(rc, dem_ctx_errmsg(ctx));
    }
    dem_ctx_free(&ctx);
    return 0;
}
