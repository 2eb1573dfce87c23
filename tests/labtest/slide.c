/* The virtual tilting plane recovers the sliding friction: a plate of 3 glued spheres (a rigid,
 * non-rotating group) on a plane starts to slide at tan a = mu_s (Coulomb), for mu_s = 0.30,
 * 0.44 (ABS on steel, Table 6.2) and 0.73 (ABS on rubber), within 1 %. The bisection resolves
 * tan a to 0.1 % and the slip detection's bias floor is 3.8e-4 in tan a (tilt.c); 1 % leaves
 * room for the Hertz-Mindlin tangential spring's creep at the limit. A single glued sphere gives
 * the same threshold (Coulomb friction does not depend on the load), and a plate that rolls
 * (the constraint off) would start at a far smaller tilt: that is what the constraint is for. */
#include <mdl/labtest.h>

#include <stdio.h>

#include <mdl/ctx.h>

#include "check.h"
#include "lab_setup.h"

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_lab_setup s = lab_book_setup(m);
    mdl_lab_tilt_opts o = mdl_lab_tilt_default();
    const double mus[] = {0.30, 0.44, 0.73};
    for (size_t i = 0; i < 3; i++) {
        s.pw.mu_s = mus[i];
        mdl_lab_tilt_result r;
        int rc = mdl_labtest_slide_eval(m, &s, &o, &r);
        EXPECT_CODE(rc, MDL_OK, mdl_ctx_errmsg(m));
        char what[96];
        snprintf(what, sizeof what, "sliding plate of 3 spheres, mu_s = %.2f: tan(angle)", mus[i]);
        EXPECT_REL(r.tan_angle, mus[i], 0.01, what);
        printf("     angle %.3f deg, +- %.2g in tan, %d runs\n", r.angle_rad * 57.29578,
               r.resolution, r.runs);
    }
    /* one glued sphere: the same threshold */
    s.pw.mu_s = 0.44;
    o.n_spheres = 1;
    mdl_lab_tilt_result r1;
    EXPECT_CODE(mdl_labtest_slide_eval(m, &s, &o, &r1), MDL_OK, "one sphere");
    EXPECT_REL(r1.tan_angle, 0.44, 0.01, "sliding single glued sphere, mu_s = 0.44: tan(angle)");
    /* a bracket that does not hold is refused */
    o.tan_lo = 0.6;
    EXPECT_CODE(mdl_labtest_slide_eval(m, &s, &o, &r1), MDL_E_INPUT, "plate moving at tan_lo");
    EXPECT_HAS(mdl_ctx_errmsg(m), "already moves at tan = 0.6", "message gives the tilt");
    mdl_ctx_free(&m);
    return check_summary();
}
