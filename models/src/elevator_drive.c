/* The drive train of a coupled case (mdl/elevator.h, mdl_elevator_drive_create). */
#include <mdl/elevator.h>

#include <stdio.h>

#include <drive/ctx.h>

int mdl_elevator_drive_create(mdl_ctx *ctx, const mdl_elevator_settings *S,
                              const drive_params *P, double f_Hz, double v0_m_s, drive_ctx **out)
{
    drive_ctx *drv = NULL;
    /* a rigid bucket bolted to the belt tilts with the belt's chord over its back plate, not
     * with the span's slope at one point, which jumps at every grid point of the drive's span
     * (docs/analyses.md, Discharge, "1.87 m/s"); a machine that sets the plate keeps its own */
    drive_params Q = *P;
    if (Q.bucket_height_m <= 0 && S->parametric_bucket) Q.bucket_height_m = S->bucket.height_m;
    int rc = drive_ctx_create(&Q, &drv);
    const double t0[1] = {0}, f0[1] = {f_Hz};
    if (!rc) rc = drive_set_schedule(drv, 1, t0, f0);
    if (!rc && v0_m_s > 0) rc = drive_set_initial_speed(drv, v0_m_s);
    if (rc) {
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "drive: %s", drv ? drive_ctx_errmsg(drv) : "out of memory");
        drive_ctx_free(&drv);
        return rc;
    }
    /* the machine effects report through the models context */
    rc = mdl_machine_effects_apply(ctx, &S->machine_effects, drv);
    if (rc) {
        char why[1024];
        snprintf(why, sizeof why, "%s", mdl_ctx_errmsg(ctx));
        drive_ctx_free(&drv);
        return MDL_FAIL(ctx, rc, "drive: %s", why);
    }
    *out = drv;
    return MDL_OK;
}
