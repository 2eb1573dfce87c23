/* How results change with the exchange interval m (measure, do not assume): the
 * fixture's coupled run (60 spheres in a bucket on the up leg, G scaled by 0.01, 0.79 m/s) with
 * m = 1, 10, 100 DEM steps. Printed: the filled bucket's mean load over [0.05, 0.25] s, the
 * exchange energy error, the belt speed and the wall time per DEM step in DEM and drive.
 * Asserted: m = 10 gives the m = 1 mean load within 2 % and an exchange error within 2 % of
 * the bucket work, and the mean F_z equals the content's weight within 1 %; m = 100 (2.9 ms, a quarter of the belt's first axial period) is reported. */
#include <string.h>

#include "check.h"
#include "fix_series.h"

int main(void)
{
    const int ms[3] = {1, 10, 100};
    fix_result r[3];
    for (int i = 0; i < 3; i++) {
        fix_opts o = fix_defaults();
        o.exchange_every = ms[i];
        if (fix_run(&o, 0.05, 0.25, 0.01, &r[i])) {
            EXPECT_TRUE(0, "run completes");
            return check_summary();
        }
        const double n = (double)r[i].tm.n_dem_steps;
        printf("m = %3d: mean F = (%.5f, %.5f, %.5f) N, M_y = %.6f N m, belt %.5f m/s, "
               "exchange error %.3g J of bucket work %.4g J (%.2g), wall/step: dem %.1f us, "
               "drive %.1f us, exchange %.1f us\n",
               ms[i], r[i].F[0], r[i].F[1], r[i].F[2], r[i].M[1], r[i].v_belt, r[i].e.exchange_J,
               r[i].e.bucket_work_J, r[i].e.exchange_J / r[i].e.bucket_work_J,
               1e6 * r[i].tm.dem_s / n, 1e6 * r[i].tm.drive_s / n, 1e6 * r[i].tm.exchange_s / n);
    }
    for (int i = 1; i < 3; i++) {
        double d = 0, ref = 0;
        for (int q = 0; q < 3; q++) {
            d += (r[i].F[q] - r[0].F[q]) * (r[i].F[q] - r[0].F[q]);
            ref += r[0].F[q] * r[0].F[q];
        }
        char what[128];
        snprintf(what, sizeof what, "m = %d: |mean F - mean F(m=1)| / |mean F(m=1)|", ms[i]);
        if (i == 1) EXPECT_ABS(sqrt(d / ref), 0, 0.02, what);
        else printf("info %s: %.4g\n", what, sqrt(d / ref));
        snprintf(what, sizeof what, "m = %d: M_y vs m = 1", ms[i]);
        if (i == 1) EXPECT_REL(r[i].M[1], r[0].M[1], 0.02, what);
        else printf("info %s: %.4g\n", what, r[i].M[1] / r[0].M[1] - 1);
    }
    /* physics: on the up leg at constant speed the bucket carries its content's weight */
    const double mp = 1780 * 4.0 / 3.0 * M_PI * 0.003 * 0.003 * 0.003 * 60;
    EXPECT_REL(-r[0].F[2], mp * 9.80665, 0.01, "m = 1: mean F_z = -(content mass) g [N]");
    EXPECT_ABS(r[1].e.exchange_J / r[1].e.bucket_work_J, 0, 0.02,
               "m = 10: exchange error / bucket work");
    for (int i = 0; i < 3; i++) free(r[i].Fz);
    return check_summary();
}
