/* mdl/bucket.h: the parametric bucket of a machine file (buckets.shape; mdl_bucket_of_machine) as a
 * closed, consistently oriented triangle mesh for the DEM (a thin-walled cup: outer faces,
 * inner faces and the rim of the open top).
 *
 * Local frame of the mesh: z along the belt in the running direction (the bucket opens
 * towards +z), x outward from the belt (the rear wall lies on the belt's outer face at
 * x = rear_offset_m), y across the belt; origin on the belt pitch line at the bucket bottom. */
#ifndef ELEVSIM_MDL_BUCKET_H
#define ELEVSIM_MDL_BUCKET_H

#include <stddef.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double width_m;        /* along y */
    double projection_m;   /* outward reach of the open top from the rear wall */
    double height_m;       /* along the belt */
    double front_tilt_rad; /* front wall tilt outward from the belt direction */
    double wall_m;         /* wall thickness */
    double rear_offset_m;  /* pitch line to rear wall (half the belt thickness) */
} mdl_bucket;


/* Check the dimensions (all > 0, walls thinner than a third of every dimension, tilt in
 * [0, 60 deg), the bottom at least one wall deep). MDL_E_INPUT names the field. */
int mdl_bucket_check(mdl_ctx *ctx, const mdl_bucket *b);

/* Mesh of the bucket: 16 vertices, 28 triangles. vert gets 3 doubles per vertex [m], tri 3
 * indices per triangle, counter-clockwise seen from outside the material. Caller provides
 * arrays of at least MDL_BUCKET_NV*3 doubles and MDL_BUCKET_NT*3 ints. */
#define MDL_BUCKET_NV 16
#define MDL_BUCKET_NT 28
int mdl_bucket_mesh(mdl_ctx *ctx, const mdl_bucket *b, double *vert, int *tri);

/* Volume of the walls [m^3] (exact, for mass and mesh checks) and the volume of the cavity
 * below the top rim (the bucket's water volume V_k of eq 4.1) [m^3]. */
int mdl_bucket_volumes(mdl_ctx *ctx, const mdl_bucket *b, double *walls_m3, double *cavity_m3);

/* The outward distance from the pitch line to the centre of mass of the content of an upright
 * bucket (on the up leg) filled to the fraction k_phi of its cavity (level content, at most to
 * the brim), from the cavity's profile in closed form [m]: the lever arm of the content's weight
 * on the belt. */
double mdl_bucket_content_offset(const mdl_bucket *b, double k_phi);

#ifdef __cplusplus
}
#endif
#endif
