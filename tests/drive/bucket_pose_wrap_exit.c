/* A bucket's tilt is continuous where it leaves the head wrap onto a deflected down leg, and the
 * moment's load on the drive matches that tilt.
 *
 * Why: on a leg the bucket's back plate follows the chord of the span from its attachment to
 * one plate length Lb on (drive_get_bucket_pose). At the tangent point the chord starts at
 * w = 0 and ends at w(z1), so a bucket that followed the drum's tangent on the wrap would turn
 * by w(z1) / Lb in one step; in the coupled 1.58 m/s scooping run (the discharge stream
 * deflects the down leg near the head) such a turn moves a lip 6 mm and crushes a sphere. So
 * the plate tilts by w(z1) / Lb already on the wrap once its leading end is on the span, and
 * the moment's share t_z M / Lb acts on the span there (model.c), as on the leg.
 *
 * Check: the validation elevator's drive alone at 80 Hz (1.58 m/s), every effect off, the down
 * leg pushed outward by 12 N at its top grid point (z = 1.536 m; deflection there printed and
 * asserted > 3 mm, so a jump would be > 0.04 rad), transverse damping 30 N s/m2 so that
 * the span holds still. Bucket 0 is followed every 0.1 ms from the head wrap's top onto the
 * down leg. At every look:
 *   - angle step <= 1.05 |omega| dt + 2e-5 rad (no jump; the defect: 0.06 rad in one look);
 * and over the crossing the turn equals -integral omega dt (trapezoids) within 2e-3 rad: the
 * pose's rate is its angle's (the coupling moves the part by one and finds contact velocities
 * from the other; the rate has kinks where the plate's ends pass the tangent point and grid
 * points, the angle none).
 * The work of a held moment M_y = 0.5 N m on bucket 0, from the pose (integral of M omega dt)
 * and as the drive counts it (external_J, minus the span load's work counted the same way
 * in a run without the moment), agree within 2 % over the crossing. */
#include "drive_test.h"
#include "check.h"

#include <math.h>
#include <stdlib.h>

typedef struct {
    int looks, bad_step, crossed;
    double max_step, turn, rate_err, w_top, pose_work, drive_work;
} crossing;

static int follow(double My, crossing *out)
{
    drive_params p = dt_machine();
    p.bucket_height_m = 0.070;
    p.belt_transverse_damping_N_s_m2 = 30;
    drive_ctx *c = dt_empty_at_sync(&p, 80);
    const int M = p.n_span_points;
    double *fn = calloc(2 * M, sizeof *fn), along[2] = {0, 0};
    if (fn) fn[2 * M - 1] = 12.0; /* down leg, grid point M: z = M h, next to the head */
    if (!fn || drive_set_span_loads(c, along, fn)) {
        free(fn);
        drive_ctx_free(&c);
        return 1;
    }
    free(fn);
    double t = 0.5, pos[3], vel[3], ang, om;
    dt_advance(c, t); /* the span takes its static shape */
    double *w = malloc((M + 2) * sizeof *w);
    drive_get_span_state(c, 1, NULL, w, NULL, NULL);
    out->w_top = w[M];
    free(w);
    /* bucket 0 to the top of the head wrap (x just below 0 on the wrap), then follow it */
    drive_get_bucket_pose(c, 0, pos, &ang, vel, &om);
    const double dt = 1e-4;
    int guard = 0;
    while (!(pos[2] > p.head_height_m + 0.1 && pos[0] > -0.05 && pos[0] < 0) && guard++ < 100000) {
        t += 5 * dt;
        dt_advance(c, t);
        drive_get_bucket_pose(c, 0, pos, &ang, vel, &om);
    }
    const double Mv[3] = {0, My, 0}, F0[3] = {0, 0, 0};
    drive_set_bucket_load(c, 0, F0, Mv);
    drive_energy e0, e1;
    drive_get_energy(c, &e0);
    double pw = 0, turn = 0, om_int = 0;
    int n = 0;
    out->crossed = 0;
    while (n < 200000) {
        const double a0 = ang, om0 = om;
        t += dt;
        dt_advance(c, t);
        drive_get_bucket_pose(c, 0, pos, &ang, vel, &om);
        n++;
        pw += My * 0.5 * (om0 + om) * dt;
        const double da = fabs(remainder(ang - a0, 2 * M_PI));
        const double wmax = fmax(fabs(om0), fabs(om));
        if (da > out->max_step) out->max_step = da;
        if (da > 1.05 * wmax * dt + 2e-5) out->bad_step++;
        turn += remainder(ang - a0, 2 * M_PI);
        om_int += 0.5 * (om0 + om) * dt;
        if (pos[0] > 0 && pos[2] < p.head_height_m) out->crossed = 1;
        if (pos[0] > 0 && pos[2] < p.head_height_m - 0.15) break;
    }
    drive_get_energy(c, &e1);
    out->looks = n;
    out->turn = turn;
    out->rate_err = turn + om_int;
    out->pose_work = pw;
    out->drive_work = e1.external_J - e0.external_J;
    drive_ctx_free(&c);
    return 0;
}

int main(void)
{
    crossing with = {0}, without = {0};
    if (follow(0.5, &with) || follow(0.0, &without)) {
        EXPECT_TRUE(0, "drive set-up");
        return check_summary();
    }
    const double moment_work = with.drive_work - without.drive_work;
    printf("down leg deflection at the top grid point %.2f mm; %d looks, largest angle step "
           "%.3e rad, turn %.4f rad, turn + integral of omega dt %.2e rad; moment's work: pose %.6f J, "
           "drive %.6f J (%.3f %%)\n",
           1e3 * with.w_top, with.looks, with.max_step, with.turn, with.rate_err, with.pose_work,
           moment_work, 100 * (moment_work / with.pose_work - 1));
    EXPECT_TRUE(with.w_top > 3e-3, "the span is deflected > 3 mm at its top grid point");
    EXPECT_TRUE(with.crossed, "the bucket crossed onto the down leg");
    EXPECT_TRUE(with.bad_step == 0 && without.bad_step == 0,
                "no angle jump: |d angle| <= 1.05 |omega| dt + 2e-5 rad at every look");
    EXPECT_ABS(with.rate_err, 0.0, 2e-3,
               "the pose's omega integrates to its turn: -integral omega dt = turn (2e-3 rad)");
    EXPECT_REL(moment_work, with.pose_work, 0.02,
                "the drive counts the moment's work as the pose does (2 %)");
    return check_summary();
}
