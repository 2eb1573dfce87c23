/* Which extra measurement would tell two confounded candidates apart (docs/calibrate.md,
 * "Verdicts"): both fitted models are run on experiments the recordings do not contain, and their
 * predictions compared in units of the noise the measurement would have. The experiments: a head-
 * shaft torque sensor, a belt-speed sensor, the same runs at another take-up force (x0.5, x1.5),
 * and a speed step 20 -> 100 Hz. Sensor noise for channels not recorded is assumed: 0.01 N m for
 * a torque transducer, 1 mm/s for a belt tachometer (typical catalogue resolutions). */
#include "cal_priv.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static double rms_diff(const double *a, const double *b, size_t n)
{
    double s = 0;
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(a[i]) && isfinite(b[i])) { s += (a[i] - b[i]) * (a[i] - b[i]); m++; }
    return m ? sqrt(s / m) : 0;
}

/* Largest noise-scaled difference of two runs over channels ch_mask, noise from rec 0. */
static double run_pair(mdl_cal *cal, int i, const cal_space *sa, const double *xa, const cal_space *sb,
                       const double *xb, const cal_qs_inputs *in, int ch, double noise)
{
    size_t n = in->n;
    double *ya[NCH] = {0}, *yb[NCH] = {0};
    double d = 0;
    for (int c = 0; c < NCH; c++) {
        int want = ch >= 0 ? c == ch : cal->r[i].y[c] != NULL;
        if (!want) continue;
        ya[c] = malloc(n * sizeof(double));
        yb[c] = malloc(n * sizeof(double));
    }
    int ok = 1;
    for (int c = 0; c < NCH; c++) ok &= !(ya[c] == NULL) == !(yb[c] == NULL);
    if (ok && !cal_replay_rec(cal, i, sa, xa, ya, in) && !cal_replay_rec(cal, i, sb, xb, yb, in))
        for (int c = 0; c < NCH; c++) {
            if (!ya[c] || !yb[c]) continue;
            double s = ch >= 0 ? noise : cal->r[i].noise[c];
            double v = rms_diff(ya[c], yb[c], n) / s;
            if (v > d) d = v;
        }
    for (int c = 0; c < NCH; c++) {
        free(ya[c]);
        free(yb[c]);
    }
    return d;
}

void cal_discriminate(mdl_cal *cal, const cal_space *sa, const double *xa, const cal_space *sb,
                      const double *xb, char *buf, size_t len)
{
    int i0 = 0;
    while (i0 < cal->nrec && !cal->r[i0].fit) i0++;
    cal_rec *r = &cal->r[i0];
    int have_torque = 0, have_belt = 0;
    for (int i = 0; i < cal->nrec; i++) {
        have_torque |= cal->r[i].y[CH_TORQUE] != NULL;
        have_belt |= cal->r[i].y[CH_BELT] != NULL;
    }
    const char *what[4] = {"a head-shaft torque sensor (shaft_torque_Nm)",
                           "a belt-speed sensor (belt_speed_m_s)",
                           "the same run at another take-up force (x0.5 or x1.5)",
                           "a speed step (20 -> 100 Hz)"};
    double D[4] = {0, 0, 0, 0};
    if (!have_torque) D[0] = run_pair(cal, i0, sa, xa, sb, xb, &r->in, CH_TORQUE, 0.01);
    if (!have_belt) D[1] = run_pair(cal, i0, sa, xa, sb, xb, &r->in, CH_BELT, 0.001);
    /* another take-up force: a constant take-up force input at 0.5 and 1.5 times the header's */
    double *tu = malloc(r->n * sizeof *tu);
    if (tu) {
        double F = drive_takeup_force(&r->p, 0.0);
        for (int k = 0; k < 2; k++) {
            for (size_t j = 0; j < r->n; j++) tu[j] = F * (k ? 1.5 : 0.5);
            cal_qs_inputs in = r->in;
            in.takeup_N = tu;
            double d = run_pair(cal, i0, sa, xa, sb, xb, &in, -1, 0);
            if (d > D[2]) D[2] = d;
        }
        free(tu);
    }
    /* speed step: 5 s at 20 Hz, 5 s at 100 Hz, sampled at 100 Hz */
    enum { NS = 1000 };
    double *t = malloc(NS * sizeof *t), *f = malloc(NS * sizeof *f);
    if (t && f) {
        for (int j = 0; j < NS; j++) {
            t[j] = 0.01 * j;
            f[j] = t[j] < 5 ? 20 : 100;
        }
        cal_qs_inputs in = {NS, t, f, NULL, NULL, NULL};
        D[3] = run_pair(cal, i0, sa, xa, sb, xb, &in, -1, 0);
    }
    free(t);
    free(f);
    int best = 0;
    for (int k = 1; k < 4; k++)
        if (D[k] > D[best]) best = k;
    if (D[best] >= 3)
        snprintf(buf, len, "to tell them apart: %s (the two fits then differ by %.1f x noise; "
                 "torque sensor %.1f, belt speed %.1f, take-up force %.1f, speed step %.1f)",
                 what[best], D[best], D[0], D[1], D[2], D[3]);
    else
        snprintf(buf, len, "no listed measurement tells them apart in this model (best: %s, %.1f x "
                 "noise): they act as nearly the same function of the operating point; a measurement "
                 "at one of the two components (a run-down with it disconnected, a torque or "
                 "temperature reading there) would", what[best], D[best]);
}
