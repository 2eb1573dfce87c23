/* lab_casing.h: the validation elevator's casing as its machine file gives it (the `casing:`
 * section over the dimensions derived from its drums and its parametric bucket), for tests
 * that place particles or walls relative to it. */
#ifndef ELEVSIM_TEST_LAB_CASING_H
#define ELEVSIM_TEST_LAB_CASING_H

#include <drive/params.h>
#include <mdl/bucket.h>
#include "lab_bucket.h"
#include <mdl/elevator.h>
#include <mdl/machine.h>

/* 0 and *c set, or -1 (machine file missing or refused). */
static inline int lab_casing(mdl_casing *c)
{
    mdl_ctx *m = NULL;
    char path[4096];
    drive_params P;
    const mdl_bucket b = lab_bucket();
    int rc = mdl_ctx_create(&m);
    if (!rc) rc = mdl_machine_path(m, "validation-elevator", path, sizeof path);
    if (!rc) rc = mdl_machine_load(m, path, &P);
    if (!rc) rc = mdl_casing_for_machine(m, path, &P, &b, c);
    mdl_ctx_free(&m);
    return rc ? -1 : 0;
}

#endif
