/* Inserter region "box": an axis-aligned box; spheres are placed wholly inside it. */
#include <math.h>
#include <stdio.h>

#include "insert_impl.h"

static int box_init(dem_region_geo *g, const dem_region *in, char *err, size_t len)
{
    for (int a = 0; a < 3; a++)
        if (!isfinite(in->lo_m[a]) || !isfinite(in->hi_m[a]) || !(in->lo_m[a] < in->hi_m[a])) {
            snprintf(err, len, "box: lo_m[%d] = %g, hi_m[%d] = %g: need finite lo < hi", a,
                     in->lo_m[a], a, in->hi_m[a]);
            return DEM_E_INPUT;
        }
    g->measure = (in->hi_m[0] - in->lo_m[0]) * (in->hi_m[1] - in->lo_m[1]) *
                 (in->hi_m[2] - in->lo_m[2]);
    return DEM_OK;
}

static void box_bbox(const dem_region_geo *g, double lo[3], double hi[3])
{
    for (int a = 0; a < 3; a++) {
        lo[a] = g->in.lo_m[a];
        hi[a] = g->in.hi_m[a];
    }
}

static double box_max_radius(const dem_region_geo *g)
{
    double m = INFINITY;
    for (int a = 0; a < 3; a++) m = fmin(m, 0.5 * (g->in.hi_m[a] - g->in.lo_m[a]));
    return m;
}

static void box_sample(const dem_region_geo *g, double r, gsl_rng *rng, double x[3])
{
    for (int a = 0; a < 3; a++) {
        const double lo = g->in.lo_m[a] + r, hi = g->in.hi_m[a] - r;
        x[a] = lo + (hi - lo) * gsl_rng_uniform(rng);
    }
}

static int box_contains(const dem_region_geo *g, const double x[3], double r)
{
    for (int a = 0; a < 3; a++)
        if (x[a] - r < g->in.lo_m[a] || x[a] + r > g->in.hi_m[a]) return 0;
    return 1;
}

const dem_region_type dem_region_box = {
    .name = "box",
    .summary = "axis-aligned box (lo_m, hi_m); spheres wholly inside",
    .dim = 3,
    .init = box_init,
    .bbox = box_bbox,
    .max_radius = box_max_radius,
    .sample = box_sample,
    .contains = box_contains,
};
