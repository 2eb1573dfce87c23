/* Empty elevator speed vs Table 8.1 (laser tachometer, 17 converter frequencies). The lightly
 * loaded motor runs near synchronous speed (1500/20 = 75 min^-1 at 50 Hz); the rig read 76. The
 * residual (model - measured) is printed per point and as RMS; asserted: every point within 3 %
 * (the rig runs up to 1.5 % above synchronous - a tachometer/drum-radius offset the declared
 * model has no parameter for; the sensor effect's speed_gain is there to fit it),
 * and the model not above synchronous beyond 1e-5 (it is not generating). The declared model of
 * the empty drive is nearly lossless (no bearing or air drag: those are effects; gear loss
 * ~ |torque|), so it runs at synchronous speed to ~2e-7, the sign set by integration noise (a slip
 * below synchronous would be a boot-drum drag: tests/drive/takeup_slip.c). Measured on this model: residual -1.5 ... +0.2 %,
 * RMS 1.0 %: the rig reads above synchronous speed from 25 Hz up, which no load can give. */
#include "drive_test.h"
#include "check.h"

#include <mdl/table81.h>

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_table81 tab;
    mdl_ctx_create(&m);
    if (mdl_table81_load(m, NULL, &tab)) return printf("%s\n", mdl_ctx_errmsg(m)), 1;
    mdl_ctx_free(&m);
    double f[MDL_TABLE81_MAX_ROWS], n1[MDL_TABLE81_MAX_ROWS];
    for (int i = 0; i < tab.n; i++) f[i] = tab.row[i].frequency_Hz, n1[i] = tab.row[i].drum_speed_rpm;
    EXPECT_TRUE(tab.n == 17, "Table 8.1 has the 17 frequencies");
    drive_params p = dt_machine();
    double rms = 0;
    for (int i = 0; i < tab.n; i++) {
        drive_ctx *c = NULL;
        drive_ctx_create(&p, &c);
        double n_sync = 60 * f[i] / (p.motor_poles / 2.0) / p.gear_ratio;
        drive_set_initial_speed(c, n_sync / 60 * 2 * M_PI * p.drum_radius_m);
        if (drive_ctx_init(c)) return printf("%s\n", drive_ctx_errmsg(c)), 1;
        double ts[1] = {0}, fs[1] = {f[i]};
        drive_set_schedule(c, 1, ts, fs);
        dt_advance(c, 0.2); /* started at synchronous speed: settles within ~0.1 s */
        double n = 0;
        for (int k = 1; k <= 10; k++) {
            dt_advance(c, 0.2 + 0.02 * k);
            drive_outputs o;
            drive_get_outputs(c, &o);
            n += o.head_speed_rad_s * 60 / (2 * M_PI) / 10;
        }
        double res = (n - n1[i]) / n1[i];
        rms += res * res / tab.n;
        char what[96];
        snprintf(what, sizeof what, "drum speed at %g Hz (min^-1), residual %+.2f %%", f[i], 100 * res);
        EXPECT_REL(n, n1[i], 0.03, what);
        EXPECT_TRUE(n < n_sync * (1 + 1e-5), "not above synchronous speed (1e-5: integration noise)");
        drive_ctx_free(&c);
    }
    printf("RMS residual model - Table 8.1: %.2f %%\n", 100 * sqrt(rms));
    return check_summary();
}
