/* The virtual tilting plane recovers the rolling friction of type A (constant directional torque,
 * eq 2.15): a loose sphere on a plane stays at rest while tan a <= mu_r (torque balance R f =
 * mu_r R N with f = m g sin a, N = m g cos a) and rolls above it, for mu_r = 0.005 (glass),
 * 0.013 (steel) and 0.05 (rubber) of Table 6.2, within 2 %. The bisection resolves tan a to
 * 0.1 %; the slip detection's bias floor is 3.8e-5 in tan a (0.8 % of 0.005); the rest covers
 * the chatter of the constant torque about w = 0 (a sphere at rest creeps ~0.4 um/s). The
 * threshold must not depend on the sliding friction while mu_s > mu_r (no slip): checked at
 * mu_s = 0.2 and 0.73. Argument "plate" (ctest -L long) checks the book's set-up instead: a rigid
 * plate on 3 loose spheres, threshold tan a = mu_r whatever the load (virtual work, tilt.c), at
 * a 1 g load and dt = 0.05 T_R, within 2 %. (At the book's 1.1 kg the DEM's type-A torque
 * chatters and holds nothing: docs/material-calibration.md; not asserted, as it is the DEM's.) */
#include <mdl/labtest.h>

#include <stdio.h>
#include <string.h>

#include <mdl/ctx.h>

#include "check.h"
#include "lab_setup.h"

int main(int argc, char **argv)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_lab_setup s = lab_book_setup(m);
    mdl_lab_tilt_opts o = mdl_lab_tilt_default();
    if (argc > 1 && !strcmp(argv[1], "plate")) {
        s.dt_fraction = 0.05;
        o.tan_hi = 0.1;
        o.load_kg = 0.001;
        mdl_lab_tilt_result r;
        EXPECT_CODE(mdl_labtest_roll_eval(m, &s, &o, &r), MDL_OK, mdl_ctx_errmsg(m));
        EXPECT_REL(r.tan_angle, 0.013, 0.02, "plate of 1 g on 3 loose spheres, mu_r = 0.013");
        mdl_ctx_free(&m);
        return check_summary();
    }
    o.n_spheres = 1;
    o.tan_hi = 0.2;
    const double mur[] = {0.005, 0.013, 0.05};
    for (size_t i = 0; i < 3; i++) {
        s.pw.mu_r = mur[i];
        mdl_lab_tilt_result r;
        int rc = mdl_labtest_roll_eval(m, &s, &o, &r);
        EXPECT_CODE(rc, MDL_OK, mdl_ctx_errmsg(m));
        char what[96];
        snprintf(what, sizeof what, "rolling sphere, type A mu_r = %.3f: tan(angle)", mur[i]);
        EXPECT_REL(r.tan_angle, mur[i], 0.02, what);
        printf("     angle %.4f deg, +- %.2g in tan, %d runs\n", r.angle_rad * 57.29578,
               r.resolution, r.runs);
    }
    s.pw.mu_r = 0.013;
    const double mus[] = {0.2, 0.73};
    for (size_t i = 0; i < 2; i++) {
        s.pw.mu_s = mus[i];
        mdl_lab_tilt_result r;
        EXPECT_CODE(mdl_labtest_roll_eval(m, &s, &o, &r), MDL_OK, "roll at another mu_s");
        char what[96];
        snprintf(what, sizeof what, "rolling threshold independent of mu_s = %.2f", mus[i]);
        EXPECT_REL(r.tan_angle, 0.013, 0.02, what);
    }
    mdl_ctx_free(&m);
    return check_summary();
}
