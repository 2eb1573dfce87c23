/* labtest_impl.h: shared helpers of the virtual lab tests (models/src/labtest/). */
#ifndef ELEVSIM_MDL_LABTEST_IMPL_H
#define ELEVSIM_MDL_LABTEST_IMPL_H

#include <mdl/labtest.h>

#include <dem/dem.h>

/* Materials of a lab context: index of the particle and of the wall material. */
typedef struct {
    int mp, mw;
} lab_mats;

/* Check the set-up (names the bad field), create a dem_ctx with the two materials ("particle",
 * "wall": the set-up's names may coincide, as in a drop of ABS onto ABS), all three pairs, dt
 * fraction, seed and threads. The wall-wall pair is never in contact (parts do not collide). */
int lab_ctx_create(mdl_ctx *m, const mdl_lab_setup *s, double v_impact_m_s, dem_ctx **out,
                   lab_mats *mats);
/* Re-report a dem_* failure through the mdl_ctx with the test's name. */
int lab_dem_fail(mdl_ctx *m, dem_ctx *d, int rc, const char *test, const char *what);

#endif
