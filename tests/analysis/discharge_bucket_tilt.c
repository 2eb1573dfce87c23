/* The bucket's pose on a belt leg is continuous as it moves through the drive's span grid, and
 * its reported rates are the rates of its pose (drive/ctx.h drive_get_bucket_pose with
 * drive_params.bucket_height_m, the back plate's length along the belt).
 *
 * Why (docs/analyses.md, Discharge, 1.87 m/s): the span deflection w(z) is piecewise linear on a
 * grid of spacing h = H / (M + 1) = 0.064 m; a bucket that tilts with the slope at its attachment
 * point tilts by a jump each time it crosses a grid point, and a loaded bucket bends the string
 * locally (its moment is a couple on the grid), so the jump is of the order of M_b / (h T). In
 * the coupled discharge run those jumps moved the bucket's walls by ~1 mm within one DEM step
 * and shook the bed. With the plate, the bucket follows the chord of the span over its plate:
 * continuous in its position.
 *
 * The run: the validation elevator's drive alone at 95 Hz (1.87 m/s), bucket 12 loaded as by its
 * 150 g content (weight 1.47 N down, moment -0.06 N m about +y: the content 4 cm out from the
 * belt), observed every 0.25 ms while it climbs z = 0.6 ... 1.45 m (13 grid crossings).
 * Asserted, with the plate (0.070 m):
 *   - no tilt jump: max |d angle| per 0.25 ms below 0.05 deg (a smooth pose changes by
 *     |omega| dt; the span's vibration gives |omega| < 1 rad/s: 0.014 deg), while the legacy
 *     point slope is shown to jump (printed; asserted > 0.05 deg, so the check can fail);
 *   - omega is the tilt's rate: the RMS of omega + d angle/dt (finite difference, central)
 *     below 10 % of the RMS of omega plus 0.02 rad/s;
 *   - vel_x is the attachment point's rate: RMS of vel_x - d x/dt below 2 mm/s.
 * The test reads the machine file models/data/validation-elevator.yaml. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <drive/ctx.h>
#include <drive/params.h>
#include <mdl/ctx.h>
#include <mdl/machine.h>

#include "check.h"

#define DEG (180.0 / M_PI)

typedef struct {
    double max_jump_deg, om_err_rms, om_rms, vx_err_rms;
    int n, crossings;
} stats;

static int run(double plate_m, stats *st)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char path[4096];
    drive_params p;
    if (mdl_machine_path(m, "validation-elevator", path, sizeof path) ||
        mdl_machine_load(m, path, &p)) {
        printf("machine: %s\n", mdl_ctx_errmsg(m));
        mdl_ctx_free(&m);
        return 1;
    }
    mdl_ctx_free(&m);
    p.bucket_height_m = plate_m;
    drive_ctx *d = NULL;
    const double t0[1] = {0}, f0[1] = {95};
    const int k = 12;
    const double F[3] = {0, 0, -0.150 * 9.81}, M[3] = {0, -0.06, 0};
    if (drive_ctx_create(&p, &d) || drive_set_schedule(d, 1, t0, f0) ||
        drive_set_initial_speed(d, 1.87) || drive_ctx_init(d) ||
        drive_set_bucket_load(d, k, F, M)) {
        printf("drive: %s\n", d ? drive_ctx_errmsg(d) : "");
        drive_ctx_free(&d);
        return 1;
    }
    const double dt = 2.5e-4;
    const int nmax = 4000;
    double *a = malloc(nmax * sizeof *a), *om = malloc(nmax * sizeof *om);
    double *x = malloc(nmax * sizeof *x), *vx = malloc(nmax * sizeof *vx);
    double *z = malloc(nmax * sizeof *z);
    int n = 0, rc = 0;
    for (; n < nmax; n++) {
        double pos[3], vel[3];
        if (drive_advance_to(d, (n + 1) * dt) ||
            drive_get_bucket_pose(d, k, pos, &a[n], vel, &om[n])) {
            rc = 1;
            break;
        }
        x[n] = pos[0], vx[n] = vel[0], z[n] = pos[2];
        if (pos[2] > 1.45) break;
    }
    *st = (stats){0};
    const double h = p.head_height_m / (p.n_span_points + 1);
    double se = 0, so = 0, sv = 0;
    for (int i = 1; i + 1 < n; i++) {
        if (z[i] < 0.6 || x[i] > 0) continue;
        st->max_jump_deg = fmax(st->max_jump_deg, fabs(a[i] - a[i - 1]) * DEG);
        const double dadt = (a[i + 1] - a[i - 1]) / (2 * dt), dxdt = (x[i + 1] - x[i - 1]) / (2 * dt);
        se += (om[i] + dadt) * (om[i] + dadt), so += om[i] * om[i];
        sv += (vx[i] - dxdt) * (vx[i] - dxdt);
        st->n++;
        if (floor(z[i] / h) != floor(z[i - 1] / h)) st->crossings++;
    }
    if (st->n) {
        st->om_err_rms = sqrt(se / st->n), st->om_rms = sqrt(so / st->n);
        st->vx_err_rms = sqrt(sv / st->n);
    }
    free(a), free(om), free(x), free(vx), free(z);
    drive_ctx_free(&d);
    return rc;
}

int main(void)
{
    stats s0, s1;
    EXPECT_TRUE(run(0.0, &s0) == 0, "drive run, legacy point slope");
    EXPECT_TRUE(run(0.070, &s1) == 0, "drive run, 0.070 m back plate");
    printf("     point slope: max tilt step %.4f deg, omega err rms %.4f of %.4f rad/s, vx err "
           "rms %.5f m/s (%d looks, %d grid crossings)\n", s0.max_jump_deg, s0.om_err_rms,
           s0.om_rms, s0.vx_err_rms, s0.n, s0.crossings);
    printf("     back plate:  max tilt step %.4f deg, omega err rms %.4f of %.4f rad/s, vx err "
           "rms %.5f m/s (%d looks, %d grid crossings)\n", s1.max_jump_deg, s1.om_err_rms,
           s1.om_rms, s1.vx_err_rms, s1.n, s1.crossings);
    EXPECT_TRUE(s1.crossings >= 10, "the bucket crosses >= 10 span grid points");
    EXPECT_TRUE(s0.max_jump_deg > 0.05, "the point slope jumps at grid points (the defect)");
    EXPECT_TRUE(s1.max_jump_deg < 0.05, "the back plate's tilt has no jump (< 0.05 deg per 0.25 ms)");
    EXPECT_TRUE(s1.om_err_rms < 0.1 * s1.om_rms + 0.02, "omega is the tilt's rate");
    EXPECT_TRUE(s1.vx_err_rms < 2e-3, "vel_x is the attachment point's rate");
    return check_summary();
}
