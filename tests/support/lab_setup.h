/* The source book's calibration set-up for the lab-test tests: its 6 mm ABS spheres (radius
 * 3 mm) against steel, the materials and Table 6.2 interactions read from the data directory's
 * materials.yaml (mdl_lab_setup_load), so that no test carries the book's numbers itself. */
#ifndef ELEVSIM_TEST_LAB_SETUP_H
#define ELEVSIM_TEST_LAB_SETUP_H

#include <stdio.h>
#include <stdlib.h>

#include <mdl/ctx.h>
#include <mdl/labtest.h>

static inline mdl_lab_setup lab_book_setup(mdl_ctx *m)
{
    mdl_lab_setup s;
    if (mdl_lab_setup_load(m, NULL, "abs-particles", "steel", 0.003, &s)) {
        fprintf(stderr, "the book's lab set-up: %s\n", mdl_ctx_errmsg(m));
        exit(1);
    }
    return s;
}

#endif
