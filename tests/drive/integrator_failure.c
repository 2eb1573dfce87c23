/* Robustness: an integrator failure reports time, a state summary and the CVODE flag, and
 * leaves the state at the last good time; a failed write leaves no file behind. */
#include "drive_test.h"
#include "check.h"

#include <unistd.h>

int main(void)
{
    drive_params p = dt_machine();
    drive_ctx *c = dt_create(&p);
    double ts[2] = {0, 1}, fs[2] = {0, 50};
    drive_set_schedule(c, 2, ts, fs);
    drive_set_max_steps(c, 5);
    int rc = drive_advance_to(c, 0.5);
    EXPECT_CODE(rc, DRIVE_E_NOCONV, "step budget exhausted is a failure");
    const char *msg = drive_ctx_errmsg(c);
    EXPECT_HAS(msg, "CV_TOO_MUCH_WORK", "message names the CVODE flag");
    EXPECT_HAS(msg, "failed at t = ", "message names the time");
    EXPECT_HAS(msg, "belt speed", "message summarises the state");
    EXPECT_TRUE(drive_get_time(c) < 0.5, "time stays at the last good state");
    /* bad bucket index and non-finite loads are refused with the numbers */
    double F[3] = {0, 0, __builtin_nan("")}, M[3] = {0, 0, 0};
    EXPECT_CODE(drive_set_bucket_load(c, 3, F, M), DRIVE_E_INPUT, "NaN load refused");
    EXPECT_HAS(drive_ctx_errmsg(c), "bucket 3 load", "NaN load message");
    EXPECT_CODE(drive_set_bucket_load(c, 99, M, M), DRIVE_E_INPUT, "bucket index refused");
    EXPECT_CODE(drive_advance_to(c, -1), DRIVE_E_INPUT, "going back in time refused");
    /* nothing half-written: a write into a missing directory fails and leaves no file */
    drive_record *r = NULL;
    drive_record_create(c, &r);
    drive_record_sample(r, c);
    char err[512] = "";
    EXPECT_CODE(drive_record_write_h5(r, "no-such-dir/out.h5", err, sizeof err), DRIVE_E_IO, "h5 write fails");
    EXPECT_HAS(err, "no-such-dir/out.h5", "h5 error names the path");
    EXPECT_TRUE(access("no-such-dir/out.h5.tmp", F_OK) != 0, "no temporary left");
    EXPECT_CODE(drive_record_write_h5(r, "ok.h5", err, sizeof err), DRIVE_OK, "h5 write works");
    EXPECT_TRUE(access("ok.h5", F_OK) == 0 && access("ok.h5.tmp", F_OK) != 0, "renamed into place");
    EXPECT_CODE(drive_record_write_csv(r, "ok.csv", "validation-elevator", NULL, err, sizeof err), DRIVE_OK, "csv write works");
    drive_record_free(&r);
    drive_ctx_free(&c);
    return check_summary();
}
