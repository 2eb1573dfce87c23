/* An independent model of the empty validation elevator on its rig (rig_model.h says how and
 * why it differs from the calibration replay). */
#include "rig_model.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <mdl/calibrate.h>
#include <mdl/ctx.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

enum { Y_WM, Y_WL, Y_TWIST, Y_THETA, Y_PM, Y_IM, Y_NM, NY };

typedef struct {
    drive_params p;         /* the sheet, with the rig's structural differences applied */
    rig_effects e;
    double takeup_N;
    double J_motor, J_load; /* motor side (rotor + gearbox input), load side (drums, belt, buckets) */
    double k_shaft, c_shaft;
    double dV_deadtime;
    double tau_meter;
    double eta;
} rig;

void rig_effects_none(rig_effects *e)
{
    memset(e, 0, sizeof *e);
    e->bearing_bore_m = 0.025;
    e->power_gain = 1;
    e->tach_gain = 1;
}

/* The protocol: 17 levels 20..100 Hz held 10 s, 2 Hz/s ramps; each ramp follows its plateau. */
#define N_LEVELS 17
#define HOLD_S 10.0
#define RAMP_HZ_S 2.0
static double level(int k) { return 20.0 + 5.0 * k; }
static double ramp_s(void) { return 5.0 / RAMP_HZ_S; }
static double protocol_length_s(void) { return N_LEVELS * HOLD_S + (N_LEVELS - 1) * ramp_s(); }

static double freq_at(double t)
{
    double seg = HOLD_S + ramp_s();
    int k = (int)floor(t / seg);
    if (k >= N_LEVELS - 1) return level(N_LEVELS - 1);
    if (k < 0) return level(0);
    double tau = t - k * seg;
    if (tau <= HOLD_S) return level(k);
    return level(k) + RAMP_HZ_S * (tau - HOLD_S);
}

/* Motor torque, stator current and electric input power from the Thevenin equivalent seen by
 * the rotor: V_th = V Z_m / (Z_s + Z_m), Z_th = Z_s || Z_m, I_r = V_th / (Z_th + R_r/s + j X_lr). */
static void motor(const rig *g, double f, double wm, double *T, double *Is_abs, double *P)
{
    const drive_params *p = &g->p;
    *T = *Is_abs = *P = 0;
    if (f <= 0) return;
    double Vl = p->vfd_boost_V + (p->vfd_V_rated_V - p->vfd_boost_V) * fmin(f / p->vfd_f_rated_Hz, 1.0);
    Vl -= g->dV_deadtime;
    double complex V = Vl / sqrt(3.0);
    double k = f / p->motor_f_rated_Hz, ws = 2 * M_PI * f / (0.5 * p->motor_poles);
    double s = (ws - wm) / ws;
    double complex Zs = p->motor_Rs_ohm + I * k * p->motor_Xls_ohm;
    double complex Zm = 1.0 / (1.0 / p->motor_Rfe_ohm + 1.0 / (I * k * p->motor_Xm_ohm));
    double complex Vth = V * Zm / (Zs + Zm), Zth = Zs * Zm / (Zs + Zm);
    if (fabs(s) < 1e-12) s = 1e-12;
    double complex Zr = p->motor_Rr_ohm / s + I * k * p->motor_Xlr_ohm;
    double complex Ir = Vth / (Zth + Zr);
    *T = 3 * creal(Ir * conj(Ir)) * p->motor_Rr_ohm / s / ws;
    double complex Is = V / (Zs + Zm * Zr / (Zm + Zr));
    *Is_abs = cabs(Is);
    *P = 3 * creal(V * conj(Is));
}

/* Drum-side loss torque of the hidden effects at head speed w (drum angle th). */
static double load_losses(const rig *g, double w, double th)
{
    const drive_params *p = &g->p;
    const rig_effects *e = &g->e;
    double r = p->drum_radius_m, H = p->head_height_m, gr = p->gravity_m_s2;
    double pitch = p->belt_length_m / p->n_buckets;
    double S_boot = g->takeup_N, S_head = g->takeup_N + 2 * gr * H * (p->belt_mass_kg_m + p->bucket_mass_kg / pitch);
    double sg = tanh(w / 0.01), v = r * w;
    double T = 0;
    T += (e->bearing_mu * 0.5 * e->bearing_bore_m * (S_head + S_boot)) * sg + 2 * e->bearing_c_N_m_s * w;
    T += (e->bend_cT * (S_head + S_boot) + 2 * e->bend_F0_N) * r * sg;
    T += p->n_buckets * 0.5 * 1.2 * e->air_Cd * 0.007 * v * fabs(v) * r;
    T += e->stribeck_N * exp(-(v / 1.0) * (v / 1.0)) * r * sg;
    T += e->ripple_N_m * sin(th);
    return T;
}

static int rhs(double t, const double y[], double dy[], void *params)
{
    const rig *g = params;
    double f = freq_at(t), n = g->p.gear_ratio;
    double Tm, Is, P;
    motor(g, f, y[Y_WM], &Tm, &Is, &P);
    double rel = y[Y_WM] / n - y[Y_WL];
    double Ts = g->k_shaft * y[Y_TWIST] + g->c_shaft * rel; /* gearbox output shaft torque */
    /* power flow through the gearbox: motoring T_in = T_s / (n eta), generating T_s eta / n */
    double Tin = Ts / n * pow(g->eta, -tanh(Ts / 0.05));
    double churn = g->e.churn_T0_N_m * tanh(y[Y_WM] / 0.1) + g->e.churn_k_N_m_s * y[Y_WM];
    dy[Y_WM] = (Tm - Tin - churn) / g->J_motor;
    dy[Y_WL] = (Ts - load_losses(g, y[Y_WL], y[Y_THETA])) / g->J_load;
    dy[Y_TWIST] = rel;
    dy[Y_THETA] = y[Y_WL];
    dy[Y_PM] = (P - y[Y_PM]) / g->tau_meter;
    dy[Y_IM] = (Is - y[Y_IM]) / g->tau_meter;
    dy[Y_NM] = (y[Y_WL] * 60 / (2 * M_PI) - y[Y_NM]) / g->tau_meter;
    return GSL_SUCCESS;
}

static void rig_setup(rig *g, const drive_params *sheet, const rig_effects *e, const rig_run *r)
{
    memset(g, 0, sizeof *g);
    g->p = *sheet;
    g->e = *e;
    g->takeup_N = r->takeup_force_N;
    drive_params *p = &g->p;
    double d = r->structural ? 1 : 0;
    p->motor_Rs_ohm *= 1 + 0.06 * d;
    p->motor_Rr_ohm *= 1 + 0.04 * d;
    p->motor_Xm_ohm *= 1 - 0.03 * d;
    p->belt_mass_kg_m *= 1 + 0.05 * d;
    g->dV_deadtime = 3 * d;
    g->eta = p->gear_efficiency + 0.01 * d;
    g->J_motor = p->motor_inertia_kg_m2 + 1e-4 * d;
    double rr = p->drum_radius_m, rb = rr + 0.035 * d;
    double on_wraps = 2 * M_PI * rr / p->belt_length_m; /* share of the buckets on the wraps */
    g->J_load = p->head_inertia_kg_m2 + p->boot_inertia_kg_m2 + p->belt_mass_kg_m * p->belt_length_m * rr * rr +
                p->n_buckets * p->bucket_mass_kg * ((1 - on_wraps) * rr * rr + on_wraps * rb * rb);
    /* output shaft and belt compliance: a 15 Hz torsional mode, damping ratio 0.3 */
    double Jm_out = g->J_motor * p->gear_ratio * p->gear_ratio;
    double Jred = Jm_out * g->J_load / (Jm_out + g->J_load), wn = 2 * M_PI * 15;
    g->k_shaft = wn * wn * Jred;
    g->c_shaft = 2 * 0.3 * sqrt(g->k_shaft * Jred);
    g->tau_meter = r->structural ? 0.025 : 1e-3; /* the reading averages over its 50 ms sample */
}

int rig_write_recording(const rig_effects *e, const rig_run *r, const char *path, char *err, size_t errlen)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return snprintf(err, errlen, "no memory"), -1;
    char mpath[4096];
    drive_params sheet;
    int rc = mdl_machine_path(ctx, "validation-elevator", mpath, sizeof mpath);
    if (!rc) rc = mdl_machine_load(ctx, mpath, &sheet);
    if (rc) {
        snprintf(err, errlen, "%s", mdl_ctx_errmsg(ctx));
        mdl_ctx_free(&ctx);
        return -1;
    }
    rig g;
    rig_setup(&g, &sheet, e, r);
    const double dt = 0.05, T = protocol_length_s();
    size_t n = (size_t)floor(T / dt) + 1;
    double *t = malloc(n * sizeof *t), *f = malloc(n * sizeof *f), *y[6] = {0};
    for (int c = 0; c < 3; c++) y[c] = malloc(n * sizeof(double));
    if (!t || !f || !y[0] || !y[1] || !y[2]) {
        rc = -1;
        snprintf(err, errlen, "no memory");
        goto out;
    }
    gsl_odeiv2_system sys = {rhs, NULL, NY, &g};
    gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, 1e-9, 1e-9);
    /* steady running at the first level: start at synchronous speed, settle 8 s before t = 0 */
    double ws = 2 * M_PI * level(0) / (0.5 * g.p.motor_poles), st[NY] = {ws, ws / g.p.gear_ratio, 0, 0, 0, 0, 0};
    double tt = -8;
    st[Y_NM] = st[Y_WL] * 60 / (2 * M_PI);
    rc = 0;
    {
        /* the settling runs at the first level: shift time so freq_at sees t < 0 as level 0 */
        int s1 = gsl_odeiv2_driver_apply(drv, &tt, 0.0, st);
        if (s1 != GSL_SUCCESS) rc = -1;
    }
    for (size_t i = 0; i < n && !rc; i++) {
        double ti = i * dt;
        if (ti > tt && gsl_odeiv2_driver_apply(drv, &tt, ti, st) != GSL_SUCCESS) rc = -1;
        t[i] = ti;
        f[i] = freq_at(ti);
        y[0][i] = e->power_gain * st[Y_PM] + e->power_offset_W;
        y[1][i] = st[Y_IM];
        y[2][i] = e->tach_gain * st[Y_NM];
    }
    gsl_odeiv2_driver_free(drv);
    if (rc) {
        snprintf(err, errlen, "rig integration failed");
        goto out;
    }
    mdl_synth_spec s;
    mdl_synth_spec_default(&s);
    s.takeup_force_N = r->takeup_force_N;
    memset(s.channels, 0, sizeof s.channels);
    s.channels[0] = s.channels[1] = s.channels[2] = 1;
    for (int c = 0; c < 3; c++) s.noise[c] = r->noise[c];
    s.seed = r->seed;
    snprintf(s.note, sizeof s.note, "rig commissioning run, 17 levels 20-100 Hz, take-up %.0f N", r->takeup_force_N);
    const double *yy[6] = {y[0], y[1], y[2], NULL, NULL, NULL};
    if (mdl_synth_write_series(ctx, &s, "none", n, t, f, NULL, yy, path)) {
        snprintf(err, errlen, "%s", mdl_ctx_errmsg(ctx));
        rc = -1;
    }
out:
    free(t);
    free(f);
    for (int c = 0; c < 3; c++) free(y[c]);
    mdl_ctx_free(&ctx);
    return rc;
}
