/* cpl/wear_map.h: wear maps of the buckets of a coupled run.
 *
 * The DEM keeps an Archard wear account per triangle of every part with wear (dem/wear.h:
 * sliding work W = sum -F_t . v_t dt, load-distance L = sum F_n |v_t| dt, both in gross
 * sliding, worn volume
 * V = k_w W / H). In the bucket frame (mdl/bucket.h) every bucket has the same mesh, so the
 * map of the bucket is the per-triangle sum over all buckets: what one bucket of the chain
 * has suffered on average times the number of buckets. The triangles are sorted into regions
 * by position and normal in the bucket frame (cpl_wear_classify), so the share of sliding work
 * per region can be compared with the book's paint tests (book ch. 12: the front edge
 * and the front inner surface of a scooping bucket wear most).
 *
 * Outputs (cpl_wear_map_write, each written to a temporary name and renamed):
 *   <prefix>_wear_regions.csv   region, area_m2, sliding_work_J, share_of_work,
 *                               work_per_area_J_m2, load_distance_N_m, worn_volume_m3,
 *                               worn_depth_m (mean over the region, V / A)
 *   <prefix>_wear_regions.json  the same per region, with n_buckets and the totals
 *   <prefix>_wear_triangles.csv per triangle: index, region, centroid (bucket frame), area,
 *                               sliding work, load-distance, worn volume, worn depth
 *   <prefix>_wear_map.png       two views of the bucket coloured by sliding work per area
 *                               (J/m^2): into the bucket from above its opening (inner faces
 *                               and the rim) and from outside onto the front wall */
#ifndef ELEVSIM_CPL_WEAR_MAP_H
#define ELEVSIM_CPL_WEAR_MAP_H

#include <stddef.h>

#include <cpl/status.h>

#ifdef __cplusplus
extern "C" {
#endif

struct dem_ctx;

/* Regions of the bucket surface. */
typedef enum {
    CPL_WEAR_LIP = 0,      /* the rim of the front wall: the front edge that cuts the bed */
    CPL_WEAR_FRONT_INNER,  /* the inside of the front wall */
    CPL_WEAR_FRONT_OUTER,  /* the outside of the front wall */
    CPL_WEAR_BOTTOM_INNER, /* the floor of the cavity */
    CPL_WEAR_BOTTOM_OUTER, /* the underside of the bottom */
    CPL_WEAR_BACK,         /* the inside of the rear wall and its rim */
    CPL_WEAR_BELT_SIDE,    /* the outside of the rear wall: it lies on the belt, so in the
                              machine it is covered; the DEM has the belt only on the drums,
                              so on the legs spheres can reach it (a model artefact) */
    CPL_WEAR_SIDES,        /* the two side walls inside and out and their rims */
    CPL_WEAR_N_REGIONS
} cpl_wear_region;

/* Name of region r ("lip", "front_inner", ...), or "?" . */
const char *cpl_wear_region_name(int r);

/* Sort the triangles of a bucket mesh (bucket frame of mdl/bucket.h: x outward from the belt,
 * y across, z along the belt towards the opening; triangles counter-clockwise seen from
 * outside the material) into regions, region[t] for each triangle. The rules use the mesh's
 * bounding box, so they hold for the parametric bucket and for STL buckets of that layout:
 * a face with normal within 25 deg of +z in the upper half is rim (lip when over the front
 * half of the depth and away from the sides, back when over the rear half); |n_y| > 0.9 is a
 * side; n_z < -0.9 the bottom's underside, n_z > 0.9 in the lower half the cavity floor; the
 * remaining walls are front (centroid in the outer half of the depth; outer when n_x > 0) or
 * back (belt side when n_x < 0). CPL_E_INPUT for an empty mesh or a vertex index out of range. */
int cpl_wear_classify(const double *vert, size_t nv, const int *tri, size_t nt, int *region);

/* The bucket wear map: per triangle of the bucket mesh, summed over buckets, and per region. */
typedef struct {
    size_t nt;
    int n_buckets;            /* buckets summed */
    double k_w, hardness_Pa;  /* constants of the first bucket (all the same in a run) */
    int *region;              /* per triangle */
    double *area_m2;          /* per triangle (one bucket) */
    double *centroid_m;       /* 3 per triangle, bucket frame */
    double *sliding_work_J;   /* per triangle, sum over buckets */
    double *load_distance_N_m;
    double *worn_volume_m3;
    double region_area_m2[CPL_WEAR_N_REGIONS];   /* one bucket's area per region */
    double region_work_J[CPL_WEAR_N_REGIONS];    /* sum over the region and the buckets */
    double region_ld_N_m[CPL_WEAR_N_REGIONS];
    double region_volume_m3[CPL_WEAR_N_REGIONS];
    double total_work_J;
} cpl_wear_map;

/* Collect the wear map of the bucket parts parts[0..nparts) of dem (each a trimesh of the
 * given bucket mesh, nt triangles, with wear switched on) into *out (zeroed first; free with
 * cpl_wear_map_free). The worn depth of a triangle of one bucket is V / (n_buckets A), the
 * mean over the buckets. CPL_E_INPUT (a part without wear or with another triangle count,
 * bad mesh), CPL_E_NOMEM; err gets the message. */
int cpl_wear_map_collect(struct dem_ctx *dem, const int *parts, int nparts, const double *vert,
                         size_t nv, const int *tri, size_t nt, cpl_wear_map *out, char *err,
                         size_t errlen);

/* Release the arrays of m (m itself is the caller's). */
void cpl_wear_map_free(cpl_wear_map *m);

/* Sliding work per unit area [J/m^2] of region r (0 for a region without area). */
double cpl_wear_map_region_intensity(const cpl_wear_map *m, int r);

/* Write the CSV, JSON and PNG files listed above for the mesh vert/tri the map was collected
 * on. CPL_E_IO (names the path), CPL_E_NOMEM; err gets the message. The PNG needs PLplot's
 * pngcairo device; it is skipped when png is 0. */
int cpl_wear_map_write(const cpl_wear_map *m, const double *vert, const int *tri,
                       const char *prefix, int png, char *err, size_t errlen);

struct cpl_sim;

/* Zero the wear account of every part of dem that has wear (dem_part_reset_wear), e.g. after
 * the bed has settled with the machine parked, so the account counts the run only. */
int cpl_wear_reset_all(struct dem_ctx *dem);

/* The wear outputs of a coupled run at its end: dem_io_wear_write(<prefix>) for every part with
 * wear and, when the buckets have wear (wear_buckets of cpl_settings), the bucket map of the
 * sim's bucket parts on the mesh vert/tri (the files above; the PNG when png). The region
 * table is also returned in *map when map is not NULL (caller frees with cpl_wear_map_free).
 * Nothing is done when no part has wear (CPL_OK). CPL_E_IO, CPL_E_INPUT, CPL_E_NOMEM. */
int cpl_wear_run_output(struct cpl_sim *sim, int buckets, const double *vert, size_t nv,
                        const int *tri, size_t nt, const char *prefix, int png,
                        cpl_wear_map *map, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
