/* tests/support/dem_mats.h: the DEM context most dem tests start from: the ABS spheres of the
 * bench case and Table 6.1 (rho 1780 kg/m3, G 8.89e8 Pa, nu 0.35) and, where walls are needed,
 * steel (E 2.1e11 Pa, nu 0.3, rho 7850 kg/m3). The pairs are each test's own. Header-only. */
#ifndef ELEVSIM_TESTS_DEM_MATS_H
#define ELEVSIM_TESTS_DEM_MATS_H

#include <dem/dem.h>

/* A new context with the ABS material (its index in *abs); NULL when out of memory. */
static inline dem_ctx *test_ctx_abs(int *abs)
{
    dem_ctx *ctx = NULL;
    if (dem_ctx_create(&ctx)) return NULL;
    const dem_material m = {.name = "abs", .density_kg_m3 = 1780, .G_Pa = 8.89e8, .nu = 0.35};
    dem_material_add(ctx, &m, abs);
    return ctx;
}

/* The same with steel added after it (index in *steel). */
static inline dem_ctx *test_ctx_abs_steel(int *abs, int *steel)
{
    dem_ctx *ctx = test_ctx_abs(abs);
    const dem_material w = {.name = "steel", .density_kg_m3 = 7850, .E_Pa = 2.1e11, .nu = 0.3};
    if (ctx) dem_material_add(ctx, &w, steel);
    return ctx;
}

#endif
