/* mdl/bucket_volume.h: the volume of a bucket's interior below a horizontal fill plane, as a
 * function of the fill level, computed from the bucket's closed surface mesh (the parametric
 * bucket of mdl/bucket.h or an STL bucket) -- what the book (Gelnar & Zegzulka 2019, ch. 4)
 * read off its CAD model: the water volume V_k of eq 4.1 and V(h) for filling factors.
 *
 * The mesh is the closed, outward-oriented surface of the bucket's material (a thick-walled
 * cup). The interior at level c is the hole of the material's cross-section with the plane
 * x . up = c (docs/analyses.md, section Filling); V(h) is the integral of the hole area from the
 * bottom up to h. Exact for polyhedra: between consecutive vertex levels every hole area is a
 * quadratic in c, integrated by two-point Gauss-Legendre quadrature. The brim (lip) level is
 * the top of the lowest run of levels with a closed hole: above it water spills.
 *
 * Lifecycle: mdl_bucket_volume_create (or _create_parametric) -> get/eval ... -> free.
 * Evaluation does not modify the object: concurrent evals from several threads are safe. */
#ifndef ELEVSIM_MDL_BUCKET_VOLUME_H
#define ELEVSIM_MDL_BUCKET_VOLUME_H

#include <stddef.h>

#include <mdl/bucket.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mdl_bucket_volume mdl_bucket_volume;

/* Build V(h) for the closed mesh vert_m (3 doubles per vertex [m], nv vertices) / tri (3
 * indices per triangle, counter-clockwise seen from outside the material, nt triangles), with
 * the fill planes normal to `up` (any non-zero vector in the mesh frame, normalised here; for a
 * bucket upright on the up leg the bucket frame's z, (0, 0, 1)). Levels are x . up [m] in the
 * mesh frame. The arrays are copied. MDL_E_INPUT when the mesh is not closed (an edge not shared
 * by exactly two triangles, named) or not consistently oriented (either orientation is taken
 * as a whole), an index is out of range, up is zero, the mesh holds no interior (no hole at any
 * level) or its interior is open at the bottom (the bucket upside down); MDL_E_NOMEM. *out owns all it allocates. */
int mdl_bucket_volume_create(mdl_ctx *ctx, const double *vert_m, size_t nv, const int *tri,
                             size_t nt, const double up[3], mdl_bucket_volume **out);
/* V(h) of the parametric bucket (mdl_bucket_mesh), upright: up = the bucket frame's z. */
int mdl_bucket_volume_create_parametric(mdl_ctx *ctx, const mdl_bucket *b,
                                        mdl_bucket_volume **out);
/* Free (NULL-safe); sets *bv = NULL. */
void mdl_bucket_volume_free(mdl_bucket_volume **bv);

/* The brim (lip) level h_k [m] and the water volume V_k = V(h_k) [m^3] (eq 4.1). */
int mdl_bucket_volume_get_brim(const mdl_bucket_volume *bv, double *level_m, double *V_k_m3);
/* The floor level [m]: the lowest level with interior (V = 0 at and below it). */
int mdl_bucket_volume_get_floor(const mdl_bucket_volume *bv, double *level_m);
/* The table the spline interpolates: n levels [m] (every vertex level between floor and brim
 * and a uniform grid of 256 intervals) and the exact volumes there [m^3]. Borrowed, valid
 * until free. */
int mdl_bucket_volume_get_table(const mdl_bucket_volume *bv, size_t *n, const double **level_m,
                                const double **V_m3);

/* V(h) [m^3] at level_m from the monotone (Steffen) GSL spline through the table: exact at the
 * table's levels, C1 in between; 0 below the floor, V_k above the brim. */
int mdl_bucket_volume_eval(const mdl_bucket_volume *bv, double level_m, double *V_m3);
/* V(h) [m^3] by exact quadrature of the hole area (cost: two cross-sections of the mesh). */
int mdl_bucket_volume_eval_exact(const mdl_bucket_volume *bv, double level_m, double *V_m3);
/* Area of the interior's cross-section (the water surface) at level_m [m^2], exact; 0 at a
 * vertex level where faces lie in the plane (taken just above and below: the mean). */
int mdl_bucket_volume_eval_area(const mdl_bucket_volume *bv, double level_m, double *A_m2);
/* The level [m] at which the interior holds V_m3 (inverse of V(h) by the Steffen spline of
 * h(V) through the table); MDL_E_INPUT unless 0 <= V_m3 <= V_k. */
int mdl_bucket_volume_eval_inverse(const mdl_bucket_volume *bv, double V_m3, double *level_m);
/* *inside = 1 when the point x_m (mesh frame [m]) lies in the interior below the brim: its
 * level between floor and brim and its projection inside the interior's cross-section there
 * (cross-sections precomputed at 200 levels; the nearest is used, so a point within
 * (brim - floor)/400 * tan(wall slope) of a wall may be misjudged). */
int mdl_bucket_volume_eval_inside(const mdl_bucket_volume *bv, const double x_m[3],
                                  int *inside);

#ifdef __cplusplus
}
#endif
#endif
