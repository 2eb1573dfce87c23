/* motor_startup: start-up of the empty validation elevator with the quasi-static (equivalent
 * circuit) and the dq motor model side by side: converter ramp 0 -> 50 Hz in 0.5 s, a step to
 * 60 Hz at 0.8 s, 1.2 s in all, sampled every 1 ms.
 *   motor_startup [out-dir]     (default: .)
 * writes <out>/motor-startup.csv (time_s, then per model: motor_torque_N_m, current_A,
 * motor_speed_rad_s, power_W) and <out>/motor-startup.png (torque and current over time).
 * The dq model shows what the circuit leaves out: the flux build-up when the converter starts,
 * the torque and current oscillation at the supply frequency after the step, and the rotor-flux
 * lag (time constant (L_m + L_lr)/R_r ~ 28 ms) behind the ramp. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <plplot/plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <drive/drive.h>
#include <mdl/machine.h>
#include "atomic_file.h"

#define NT 1200
enum { TORQUE, CURRENT, SPEED, POWER, NCH };

static void die(const char *what, const char *msg)
{
    fprintf(stderr, "motor_startup: %s: %s\n", what, msg);
    exit(1);
}

static void run(drive_motor_model m, double out[NT][NCH])
{
    mdl_ctx *mc = NULL;
    mdl_ctx_create(&mc);
    char path[4096];
    drive_params p;
    if (mdl_machine_path(mc, "validation-elevator", path, sizeof path) || mdl_machine_load(mc, path, &p))
        die("machine", mdl_ctx_errmsg(mc));
    mdl_ctx_free(&mc);
    p.motor_model = m;
    drive_ctx *c = NULL;
    if (drive_ctx_create(&p, &c) || drive_ctx_init(c)) die("drive", c ? drive_ctx_errmsg(c) : "no memory");
    double ts[] = {0, 0.5, 0.8, 0.8}, fs[] = {0, 50, 50, 60};
    drive_set_schedule(c, 4, ts, fs);
    for (int k = 0; k < NT; k++) {
        if (drive_advance_to(c, 1e-3 * (k + 1))) die("advance", drive_ctx_errmsg(c));
        drive_outputs o;
        drive_get_outputs(c, &o);
        out[k][TORQUE] = o.motor_torque_N_m;
        out[k][CURRENT] = o.current_A;
        out[k][SPEED] = o.motor_speed_rad_s;
        out[k][POWER] = o.power_W;
    }
    drive_ctx_free(&c);
}

static void panel(const double *t, double (*a)[NCH], double (*b)[NCH], int ch, const char *ylab)
{
    static double ya[NT], yb[NT];
    double lo = 0, hi = 0;
    for (int k = 0; k < NT; k++) {
        ya[k] = a[k][ch];
        yb[k] = b[k][ch];
        lo = fmin(lo, fmin(ya[k], yb[k]));
        hi = fmax(hi, fmax(ya[k], yb[k]));
    }
    double d = hi - lo > 0 ? hi - lo : 1;
    plcol0(15);
    plenv(0, t[NT - 1], lo - 0.05 * d, hi + 0.1 * d, 0, 2);
    pllab("time [s]", ylab, "");
    plcol0(9);
    plline(NT, t, ya);
    plptex(0.02 * t[NT - 1], hi + 0.04 * d, 1, 0, 0, "quasi-static (circuit)");
    plcol0(1);
    plline(NT, t, yb);
    plptex(0.45 * t[NT - 1], hi + 0.04 * d, 1, 0, 0, "dq");
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : ".";
    static double a[NT][NCH], b[NT][NCH], t[NT];
    for (int k = 0; k < NT; k++) t[k] = 1e-3 * (k + 1);
    run(DRIVE_MOTOR_QUASI_STATIC, a);
    run(DRIVE_MOTOR_DQ, b);
    char path[4096], tmp[4200];
    snprintf(path, sizeof path, "%s/motor-startup.csv", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) die("cannot write", tmp);
    fprintf(f, "time_s,qs_motor_torque_N_m,qs_current_A,qs_motor_speed_rad_s,qs_power_W,"
               "dq_motor_torque_N_m,dq_current_A,dq_motor_speed_rad_s,dq_power_W\n");
    for (int k = 0; k < NT; k++)
        fprintf(f, "%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", t[k], a[k][0], a[k][1], a[k][2],
                a[k][3], b[k][0], b[k][1], b[k][2], b[k][3]);
    if (fclose(f) || atomic_file_commit(tmp, path, NULL, 0)) die("cannot write", path);
    printf("wrote %s\n", path);
    snprintf(path, sizeof path, "%s/motor-startup.png", dir);
    plsdev("pngcairo");
    plsfnam(path);
    plspage(0, 0, 1000, 900, 0, 0);
    plscolbg(255, 255, 255);
    plscol0(15, 0, 0, 0);
    plssub(1, 2);
    plinit();
    panel(t, a, b, TORQUE, "motor torque [N m]");
    panel(t, a, b, CURRENT, "line current [A]");
    plend();
    printf("wrote %s\n", path);
    /* figures for the docs: peak torque and current, speed at the end */
    double pa = 0, pb = 0, ia = 0, ib = 0;
    for (int k = 0; k < NT; k++) {
        pa = fmax(pa, a[k][TORQUE]), pb = fmax(pb, b[k][TORQUE]);
        ia = fmax(ia, a[k][CURRENT]), ib = fmax(ib, b[k][CURRENT]);
    }
    printf("peak torque: quasi-static %.3f N m, dq %.3f N m; peak current %.3f A, %.3f A; motor "
           "speed at %.1f s: %.3f, %.3f rad/s\n",
           pa, pb, ia, ib, t[NT - 1], a[NT - 1][SPEED], b[NT - 1][SPEED]);
    return 0;
}
