/* mdl/bucket_catalogue.h: the standard bucket families (shallow, medium-deep, deep) as
 * parametric buckets, from the catalogue models/data/buckets.yaml (its header says where each
 * dimension comes from). A machine file names one with
 *     buckets: {shape: {catalogue: din15234-deep, size: 160}}
 * (mdl_bucket_of_machine, mdl/elevator.h). */
#ifndef ELEVSIM_MDL_BUCKET_CATALOGUE_H
#define ELEVSIM_MDL_BUCKET_CATALOGUE_H

#include <mdl/bucket.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The bucket `size` (the nominal width in mm, as the catalogue lists it) of `family` in the
 * catalogue at path (NULL: the data directory's buckets.yaml). Fills width, projection,
 * height, tilt and wall of *b (rear_offset_m is left as it is). MDL_OK; MDL_E_INPUT for an
 * unknown family or size (the message lists the known ones) or a bad catalogue entry (file,
 * line, key); MDL_E_IO when the catalogue cannot be read. */
int mdl_bucket_catalogue_find(mdl_ctx *ctx, const char *path, const char *family,
                              const char *size, mdl_bucket *b);

#ifdef __cplusplus
}
#endif
#endif
