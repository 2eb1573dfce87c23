/* insert_impl.h: inserter internals -- the region and size-distribution types (docs/style.md §4) and
 * the per-inserter records. Private to dem/src/insert. */
#ifndef ELEVSIM_DEM_INSERT_IMPL_H
#define ELEVSIM_DEM_INSERT_IMPL_H

#include <stddef.h>

#include <gsl/gsl_rng.h>

#include <dem/insert.h>

#include "dem_impl.h"
#include "region.h"

#define DEM_INSERT_TABLE_MAX 64

/* A size distribution with what its type precomputed. */
typedef struct {
    double r_min, r_max;           /* bounds [m] */
    double mean_r, mean_r2, mean_r3; /* number means of r, r^2, r^3 */
    /* type parameters */
    double a, b, mean, sd;         /* uniform/normal bounds, normal mean and sd */
    size_t n;                      /* table */
    double r[DEM_INSERT_TABLE_MAX], cum[DEM_INSERT_TABLE_MAX]; /* radii, cumulative number
                                                                 fraction */
} dem_size_state;

typedef struct {
    const char *name, *summary;
    int (*init)(dem_size_state *s, const dem_size_dist *in, char *err, size_t errlen);
    double (*sample)(const dem_size_state *s, gsl_rng *rng);
} dem_size_type;

#define DEM_REGION(name) extern const dem_region_type dem_region_##name;
#include "region_list.h"
#undef DEM_REGION
#define DEM_SIZE(name) extern const dem_size_type dem_size_##name;
#include "size_list.h"
#undef DEM_SIZE

const dem_size_type *dem_size_type_find(const char *name);

/* Small vector helpers for the region files. */
static inline double dem_v3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

#endif
