/* Consistency check: with a very stiff belt (EA x 100 = 1e7 N: strain ~1e-5 at the
 * belt tensions; x 1000 makes CVODE fail steps and crawl) the coupled run's bucket loads
 * equal those of a DEM run with prescribed bucket kinematics (the rigid nominal path at the
 * coupled run's mean belt speed) within 2 %. 60 spheres (G scaled by 0.01) in a bucket that
 * starts at z = 1.13 m on the up leg, passes the head drum and throws its content: the window
 * [0.45, 1.05] s covers the approach, the wrap and the discharge, where the load depends on the
 * bucket's path, speed and rotation. Asserted: the window-mean force and moment; printed: the
 * mean load over 0.1 s sub-windows of both runs. */
#include <string.h>

#include "check.h"
#include "fix_series.h"

int main(void)
{
    fix_opts o = fix_defaults();
    o.fill_bucket = 15;
    o.EA_scale = 100;
    fix_result c, p;
    const double t0 = 0.45, t1 = 1.05, ds = 0.1;
    if (fix_run(&o, t0, t1, ds, &c)) {
        EXPECT_TRUE(0, "coupled run completes");
        return check_summary();
    }
    fix_opts op = o;
    op.prescribed = 1;
    op.v0_m_s = c.v_belt;
    if (fix_run(&op, t0, t1, ds, &p)) {
        EXPECT_TRUE(0, "prescribed run completes");
        return check_summary();
    }
    printf("belt speed (coupled mean) %.5f m/s\n", c.v_belt);
    printf("window means: coupled F = (%.5f, %.5f) N, M_y = %.6f; prescribed F = (%.5f, %.5f), "
           "M_y = %.6f\n", c.F[0], c.F[2], c.M[1], p.F[0], p.F[2], p.M[1]);
    for (int i = 0; i < c.n; i++)
        printf("  [%.2f, %.2f] s: F_z(end sample) coupled %.5f prescribed %.5f N\n", t0 + i * ds,
               t0 + (i + 1) * ds, c.Fz[i], p.Fz[i]);
    const double d = hypot(c.F[0] - p.F[0], c.F[2] - p.F[2]), ref = hypot(p.F[0], p.F[2]);
    EXPECT_ABS(d / ref, 0, 0.02, "|mean F coupled - prescribed| / |mean F prescribed|");
    EXPECT_REL(c.M[1], p.M[1], 0.02, "mean M_y coupled vs prescribed");
    free(c.Fz);
    free(p.Fz);
    return check_summary();
}
