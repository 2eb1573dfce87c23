/* Real data: Table 8.1 of Gelnar & Zegzulka (2019), drum speed of the empty validation rig at 17
 * converter frequencies (laser tachometer), as a recording (examples/calibrate/; checked here to
 * hold the readings of the data directory's table-8.1.yaml). The book's
 * point: the nameplate (1350 min^-1 / 20 = 67.5 min^-1 at 50 Hz) is far from the 76 min^-1
 * measured; the lightly loaded rig runs near synchronous speed (75 min^-1).
 * Checks: the declared model (the sheet's circuit, no load) runs within 0.1 rpm of synchronous
 * at 50 Hz, so its error there is ~1 rpm, not the nameplate's 8.5; over the 17 readings its RMSE
 * is below 1.2 rpm; readings above synchronous speed (50-100 Hz) cannot come from any loss, so a
 * tachometer gain (sensor) must be among the effects found; after the fix the residual RMS is
 * within twice the noise level estimated from the data (the readings' 0.1 rpm resolution and
 * scatter). The figures are printed for the report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mdl/calibrate.h>
#include <mdl/recording.h>
#include <mdl/table81.h>

#include "check.h"

int main(void)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/examples/calibrate/table-8.1-empty-rig.csv", src ? src : ".");
    mdl_ctx *ctx = NULL;
    mdl_ctx_create(&ctx);
    mdl_recording *rec = NULL;
    mdl_cal *cal = NULL;
    int rc = mdl_recording_open(ctx, path, &rec);
    if (!rc) rc = mdl_cal_create(ctx, NULL, &cal);
    if (!rc) rc = mdl_cal_add_recording(cal, rec, 1);
    if (!rc) rc = mdl_cal_run(cal);
    EXPECT_CODE(rc, MDL_OK, "calibrate Table 8.1");
    if (rc) {
        printf("%s\n", mdl_ctx_errmsg(ctx));
        return check_summary();
    }
    const mdl_cal_result *R = mdl_cal_get_result(cal);
    printf("verdict: %s\n", R->message);
    for (int j = 0; j < R->n_par; j++)
        printf("  %-40s %12.6g  [%.6g, %.6g]\n", R->par[j].name, R->par[j].value, R->par[j].ci_lo, R->par[j].ci_hi);
    size_t n;
    const double *t, *y, *b, *a;
    mdl_cal_get_series(cal, 0, "drum_speed_rpm", &n, &t, &y, &b, &a);
    const double *f = mdl_recording_get_column(rec, "vfd_frequency_Hz");
    printf("  f [Hz]  measured  declared  fixed [rpm]\n");
    for (size_t i = 0; i < n; i++) {
        if (isnan(y[i])) continue;
        printf("  %5.0f  %8.1f  %8.2f  %8.2f\n", f[i], y[i], b[i], a[i]);
        if (f[i] == 50) {
            EXPECT_ABS(b[i], 75.0, 0.1, "declared model at 50 Hz: near synchronous 75 rpm");
            EXPECT_ABS(y[i] - b[i], 1.0, 0.1, "error before at 50 Hz (nameplate slip: 8.5 rpm)");
        }
    }
    /* the recording is Table 8.1 of the data directory, reading for reading */
    mdl_table81 tab;
    EXPECT_CODE(mdl_table81_load(ctx, NULL, &tab), MDL_OK, "Table 8.1 of the data directory");
    int same = 0;
    for (size_t i = 0; i < n; i++)
        for (int k = 0; !isnan(y[i]) && k < tab.n; k++)
            same += tab.row[k].frequency_Hz == f[i] && tab.row[k].drum_speed_rpm == y[i];
    EXPECT_TRUE(same == tab.n, "the recording holds the 17 readings of table-8.1.yaml");
    const mdl_cal_channel *ch = &R->chan[0];
    printf("  RMSE before %.4g rpm (fit %.2f %%), after %.4g rpm (fit %.2f %%), noise %.3g rpm, floor %.2f %%\n",
           ch->rmse, ch->fit_pct, ch->rmse_after, ch->fit_pct_after, ch->noise, ch->fit_pct_floor);
    EXPECT_TRUE(ch->rmse < 1.2, "declared-model RMSE below 1.2 rpm");
    int sensor = 0;
    for (int j = 0; j < R->n_found; j++) sensor |= !strcmp(R->found[j], "sensor");
    EXPECT_TRUE(R->verdict != MDL_CAL_NONE_FOUND && sensor, "a tachometer gain is found (speed above synchronous)");
    EXPECT_TRUE(ch->rmse_after <= 2 * ch->noise, "after the fix: residual within twice the noise level");
    mdl_cal_free(&cal);
    mdl_recording_close(&rec);
    mdl_ctx_free(&ctx);
    return check_summary();
}
