/* lab_bucket.h: the validation elevator's parametric bucket as its machine file gives it
 * (models/data/validation-elevator.yaml, buckets.shape: 0.100 x 0.070 x 0.070 m, front 15 deg,
 * 2 mm walls, on the 4 mm belt), for tests that need the rig's bucket. */
#ifndef ELEVSIM_TEST_LAB_BUCKET_H
#define ELEVSIM_TEST_LAB_BUCKET_H

#include <string.h>

#include <mdl/bucket.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>

/* The bucket, or all zeros when the machine file is missing or refused (mdl_bucket_check then
 * refuses it, and the test fails there). */
static inline mdl_bucket lab_bucket(void)
{
    mdl_ctx *m = NULL;
    char path[4096];
    mdl_bucket b = {0};
    if (mdl_ctx_create(&m)) return b;
    if (mdl_machine_path(m, "validation-elevator", path, sizeof path) ||
        mdl_bucket_of_machine(m, path, &b))
        memset(&b, 0, sizeof b);
    mdl_ctx_free(&m);
    return b;
}

#endif
