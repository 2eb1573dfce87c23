/* region.h: the inserter region type (one file per shape, region_<name>.c, listed in
 * region_list.h) and the geometry it precomputes. Private to dem/src: the sphere inserters
 * (insert.c) and the clump inserters (clump_insert.c) place through it. */
#ifndef ELEVSIM_DEM_INSERT_REGION_H
#define ELEVSIM_DEM_INSERT_REGION_H

#include <stddef.h>

#include <gsl/gsl_rng.h>

#include <dem/insert.h>

/* A region with what its type precomputed (orthonormal basis, measure). */
typedef struct {
    dem_region in;       /* as given (type pointer not kept) */
    double u[3], v[3], w[3]; /* basis: cylinder w = axis; rectangle u, v along the edges */
    double lu, lv;       /* rectangle edge lengths [m] */
    double measure;      /* volume [m^3] or area [m^2] */
} dem_region_geo;

typedef struct {
    const char *name, *summary;
    int dim;             /* 3: volume, 2: surface */
    /* Check and precompute; on failure write the reason into err and return DEM_E_INPUT. */
    int (*init)(dem_region_geo *g, const dem_region *in, char *err, size_t errlen);
    /* Axis-aligned bounding box of the region [m]. */
    void (*bbox)(const dem_region_geo *g, double lo[3], double hi[3]);
    /* Largest radius a sphere may have to fit (volume: wholly inside; surface: centre inset). */
    double (*max_radius)(const dem_region_geo *g);
    /* A uniformly random centre for a sphere of radius r (r <= max_radius). */
    void (*sample)(const dem_region_geo *g, double r, gsl_rng *rng, double x[3]);
    /* 1 when the sphere (x, r) lies wholly inside the region (the members of a clump body
     * are tested one by one); NULL for a surface, which holds no body. */
    int (*contains)(const dem_region_geo *g, const double x[3], double r);
} dem_region_type;

/* The region type called name, or NULL (insert.c). */
const dem_region_type *dem_region_type_find(const char *name);

#endif
