/* The replay model of the measurement loop: the declared drive train of drive/ reduced to one
 * mechanical degree of freedom (rigid belt), so that a recording is replayed in milliseconds and
 * a least-squares fit can afford hundreds of replays.
 *
 * Model. Motor: the same per-phase equivalent circuit as the drive (drive_motor_eval, quasi-
 * static) fed by the same V/f converter (drive_vfd_voltage). Gearbox: constant efficiency,
 * loss torque (1 - eta)|A| on the motor side with the drive's smoothing. Head drum, boot drum,
 * belt and buckets move rigidly with the head drum (belt strain waves and transverse span motion
 * are left out: a commissioning recording sampled at 10-100 Hz sees their mean only). Effects:
 * the effect library's own eval/sense functions (drive/effect.h), fed with the static belt
 * tensions of a gravity take-up: boot tension sum = F_A, head tension sum = F_A + 2 g H (rho +
 * m_b/t_k) (the weight of one leg of belt and buckets hangs on each head tangent point).
 * Belt creep / slip at the head drum: the drive's regularised Coulomb law integrated over the
 * 180 deg wrap at mean tension, dT = mu pi T_mean tanh(v_s / v_reg), solved for v_s.
 * Take-up travel: half the elastic elongation of the loop under that static tension profile.
 * Feed: the lift work of a direct feed, torque g H mdot / omega_head on the head shaft
 * (filling drag and spill need the DEM and are not modelled here).
 * Coupled recordings (particles scooped, filled, lifted, discharged: a load the rigid model
 * cannot predict): the recorded head-shaft torque is replayed as a known input instead
 * (cal_qs_inputs.shaft_torque_N_m): the gearbox must deliver it, n (A - L_g(A)) = T_shaft, and
 * the motor runs J_m w_m' = T_m - A. Everything behind the shaft (material, drums, belt and
 * their effects) is then inside the input; the motor, gearbox and sensor effects stay
 * identifiable, the drum-side ones are not (their sensitivities vanish and they rank last).
 * Departures from drive/: no belt dynamics, no take-up carriage dynamics; the numerics
 * (rigid vs n_nodes belt) is the "different belt discretisation" the synth/fit tests span. */
#include "cal_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <drive/motor.h>
#include <drive/takeup.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

const char *const cal_channel_names[NCH] = {"motor_power_W",   "motor_current_A", "drum_speed_rpm",
                                            "belt_speed_m_s",  "shaft_torque_Nm", "takeup_position_m"};
const char *const cal_state_names[NST] = {"motor_speed_rad_s", "tension_sum_N", "head_shaft_torque_N_m",
                                          "bearing_load_N", "feed_rate_kg_s",
                                          "head_drum_angle_rad"};

int cal_effect_index(const char *name)
{
    const drive_effect_type *const *ty = drive_effect_types();
    for (int e = 0; ty[e]; e++)
        if (!strcmp(ty[e]->name, name)) return e;
    return -1;
}

void cal_qs_model_init(cal_qs_model *m, const drive_params *p, double dt_s)
{
    memset(m, 0, sizeof *m);
    m->p = *p;
    m->dt_s = dt_s;
    const drive_effect_type *const *ty = drive_effect_types();
    for (int e = 0; ty[e] && e < CAL_MAX_EFF; e++)
        for (int k = 0; k < ty[e]->n_params; k++) m->eff_par[e][k] = ty[e]->params[k].def;
}

void cal_qs_model_set_effects(cal_qs_model *m, const mdl_machine_effects *e)
{
    for (int i = 0; e && i < e->n; i++) {
        int k = cal_effect_index(e->type[i]->name);
        if (k < 0 || k >= CAL_MAX_EFF) continue;
        m->eff_on[k] = 1;
        for (int j = 0; j < e->type[i]->n_params; j++) m->eff_par[k][j] = e->par[i][j];
    }
}

typedef struct {
    double f, feed, Fa;
    double theta; /* head-drum angle (for the synth-only ripple) */
    double A0;    /* start of the gear-torque Newton iteration (the last step's value) */
    double tsh;   /* recorded head-shaft torque as the known load (NaN: none) */
} qs_in;

typedef struct {
    double wm_dot, A;
    double T_shaft, S_head, S_boot, v_belt, Pw, I, feed;
} qs_eval;

/* The effect library's sum and the gear loss, as the drive evaluates them (drive/effect.h). */
static void effects(const cal_qs_model *m, const drive_effect_state *es, drive_effect_out *eo)
{
    drive_effects_eval(CAL_MAX_EFF, m->eff_on, m->eff_par, es, eo);
}

static double gear_loss(const drive_params *P, double A, double wm, double eff_loss)
{
    return drive_gear_loss(P->gear_efficiency, A, wm, eff_loss);
}

static void qs_rhs(const cal_qs_model *m, double wm, const qs_in *in, qs_eval *o)
{
    const drive_params *P = &m->p;
    double n = P->gear_ratio, r = P->drum_radius_m, H = P->head_height_m, g = P->gravity_m_s2;
    double wh = wm / n;
    double pitch = P->belt_length_m / (P->n_buckets > 0 ? P->n_buckets : 1);
    double w_leg = g * H * (P->belt_mass_kg_m + (P->n_buckets > 0 ? P->bucket_mass_kg / pitch : 0));
    double S_boot = in->Fa, S_head = in->Fa + 2 * w_leg;
    double J_out = P->head_inertia_kg_m2 + P->boot_inertia_kg_m2 +
                   (P->belt_mass_kg_m * P->belt_length_m + P->n_buckets * P->bucket_mass_kg) * r * r;
    double Jm = P->motor_inertia_kg_m2;
    drive_motor_point mp;
    double V = drive_vfd_voltage(P, in->f);
    drive_motor_eval(P, in->f, V, wm, &mp);
    /* direct-feed lift torque on the head shaft (speed floored: no infinite torque at rest) */
    double T_feed = g * H * in->feed / fmax(wh, 0.5) + (m->ripple_N_m != 0 ? m->ripple_N_m * sin(in->theta) : 0);
    drive_effect_state es = {wm, wh, wh, r * wh, 0, S_head, S_boot, S_head, S_boot, r * wh,
                             r, P->bucket_frontal_area_m2};
    drive_effect_out eo;
    /* Rigid train: Jm wm' = Tm - A ; J_out wm'/n = n (A - Lg(A)) - L_h. Solve for A by Newton
     * (Lg depends on A through |A| and the load-dependent effects), as drive/src/model.c does. */
    double A = isfinite(in->A0) ? in->A0 : mp.torque_N_m * 0.5, L_h = 0, Lg = 0;
    /* torque-driven replay (a recorded head-shaft torque tsh): the gearbox delivers tsh, so
     * n (A - Lg(A)) = tsh fixes A; the drums, belt and load behind the shaft are the recording's */
    const int driven = isfinite(in->tsh);
    for (int it = 0; driven && it < 30; it++) {
        es.gear_torque_N_m = A;
        effects(m, &es, &eo);
        double h0 = n * (A - gear_loss(P, A, wm, eo.gear_loss_torque_N_m)) - in->tsh;
        double dA = 1e-7 * (1 + fabs(A));
        es.gear_torque_N_m = A + dA;
        drive_effect_out eo2;
        effects(m, &es, &eo2);
        double h1 = n * (A + dA - gear_loss(P, A + dA, wm, eo2.gear_loss_torque_N_m)) - in->tsh;
        double step = -h0 * dA / (h1 - h0);
        A += step;
        if (fabs(step) <= 1e-13 * (1 + fabs(A))) break;
    }
    for (int it = 0; !driven && it < 30; it++) {
        es.gear_torque_N_m = A;
        effects(m, &es, &eo);
        L_h = T_feed - eo.head_torque_N_m - eo.boot_torque_N_m - P->n_buckets * eo.bucket_force_N * r;
        double h0 = n * (A - gear_loss(P, A, wm, eo.gear_loss_torque_N_m)) - L_h -
                    J_out * (mp.torque_N_m - A) / (n * Jm);
        double dA = 1e-7 * (1 + fabs(A));
        es.gear_torque_N_m = A + dA;
        drive_effect_out eo2;
        effects(m, &es, &eo2);
        double L2 = T_feed - eo2.head_torque_N_m - eo2.boot_torque_N_m - P->n_buckets * eo2.bucket_force_N * r;
        double h1 = n * (A + dA - gear_loss(P, A + dA, wm, eo2.gear_loss_torque_N_m)) - L2 -
                    J_out * (mp.torque_N_m - A - dA) / (n * Jm);
        double step = -h0 * dA / (h1 - h0);
        A += step;
        if (fabs(step) <= 1e-13 * (1 + fabs(A))) break;
    }
    es.gear_torque_N_m = A;
    effects(m, &es, &eo);
    Lg = gear_loss(P, A, wm, eo.gear_loss_torque_N_m);
    double T_shaft = driven ? in->tsh : n * (A - Lg);
    (void)L_h;
    /* slip/creep on the head wrap: dT = T_shaft / r carried by mu * pi * T_mean * tanh(vs/vreg) */
    double vreg = P->slip_velocity_m_s * eo.slip_velocity_factor;
    double cap = P->belt_drum_friction * M_PI * 0.5 * S_head;
    double q = cap > 0 ? T_shaft / r / cap : 0;
    if (q > 0.999) q = 0.999;
    if (q < -0.999) q = -0.999;
    double vs = vreg * atanh(q);
    o->wm_dot = (mp.torque_N_m - A) / Jm;
    o->A = A;
    o->T_shaft = T_shaft;
    o->S_head = S_head;
    o->S_boot = S_boot;
    o->v_belt = r * wh - vs;
    o->Pw = mp.power_W;
    o->I = mp.current_A;
    o->feed = in->feed;
}

/* Input value at time t: linear between samples, NaN samples skipped (last good value held). */
static double input_at(const double *t, const double *x, size_t n, size_t *k, double tt, double def)
{
    if (!x) return def;
    while (*k + 1 < n && t[*k + 1] <= tt) (*k)++;
    double x0 = x[*k];
    if (isnan(x0)) {
        for (size_t j = *k; j-- > 0;)
            if (!isnan(x[j])) { x0 = x[j]; break; }
        if (isnan(x0)) return def;
    }
    if (*k + 1 < n && tt > t[*k] && !isnan(x[*k + 1]))
        return x0 + (x[*k + 1] - x0) * (tt - t[*k]) / (t[*k + 1] - t[*k]);
    return x0;
}

static void sample(const cal_qs_model *m, double wm, const qs_in *in, cal_qs_outputs *out, size_t i)
{
    qs_eval e;
    qs_rhs(m, wm, in, &e);
    const drive_params *P = &m->p;
    drive_outputs o;
    memset(&o, 0, sizeof o);
    double wh = wm / P->gear_ratio;
    o.power_W = o.power_meas_W = e.Pw;
    o.current_A = o.current_meas_A = e.I;
    o.drum_speed_meas_rpm = wh * 60 / (2 * M_PI);
    const drive_effect_type *const *ty = drive_effect_types();
    for (int k = 0; ty[k] && k < CAL_MAX_EFF; k++)
        if (m->eff_on[k] && ty[k]->sense) ty[k]->sense(m->eff_par[k], &o);
    /* static tension profile (see the file comment): legs linear, wraps at their end tensions */
    double H = P->head_height_m, r = P->drum_radius_m;
    double w_leg = 0.5 * (e.S_head - e.S_boot);
    double stretch = (2 * H * (0.5 * e.S_boot + 0.5 * w_leg) + M_PI * r * 0.5 * e.S_boot +
                      M_PI * r * 0.5 * e.S_head) / P->belt_EA_N;
    double y[NCH] = {o.power_meas_W, o.current_meas_A, o.drum_speed_meas_rpm, e.v_belt, e.T_shaft,
                     0.5 * stretch};
    double st[NST] = {wm, e.S_head + e.S_boot, e.T_shaft, e.S_head, e.feed, in->theta};
    for (int c = 0; c < NCH; c++)
        if (out->y[c]) out->y[c][i] = y[c];
    for (int k = 0; k < NST; k++)
        if (out->st[k]) out->st[k][i] = st[k];
}

/* Do the inputs present keep the value of sample k until time t1? */
static int column_holds(const double *t_s, const double *x, size_t n, size_t k, double t1)
{
    if (!x) return 1;
    for (size_t j = k + 1; j < n; j++) {
        if (!(x[j] == x[k])) return 0;
        if (t_s[j] >= t1) return 1;
    }
    return 1;
}

static int inputs_hold(const cal_qs_inputs *in, size_t kf, size_t kq, size_t ka, double t1)
{
    return column_holds(in->t_s, in->f_Hz, in->n, kf, t1) && column_holds(in->t_s, in->feed_kg_s, in->n, kq, t1) &&
           column_holds(in->t_s, in->takeup_N, in->n, ka, t1);
}

/* Sample i of a held state: the outputs of sample i - 1, the drum angle moved on. */
static void copy_sample(cal_qs_outputs *out, size_t i, double theta)
{
    for (int c = 0; c < NCH; c++)
        if (out->y[c]) out->y[c][i] = out->y[c][i - 1];
    for (int k = 0; k < NST; k++)
        if (out->st[k]) out->st[k][i] = k == ST_ANGLE ? theta : out->st[k][i - 1];
}

int cal_qs_replay(const cal_qs_model *m, const cal_qs_inputs *in, const double *ts, size_t ns,
                  cal_qs_outputs *out)
{
    const drive_params *P = &m->p;
    if (!ts) ts = in->t_s, ns = in->n;
    size_t n = in->n, kf = 0, kq = 0, ka = 0, kt = 0;
    double Fa0 = drive_takeup_force(P, 0.0);
    double t = in->t_s[0];
    qs_in u = {input_at(in->t_s, in->f_Hz, n, &kf, t, 0), input_at(in->t_s, in->feed_kg_s, n, &kq, t, 0),
               input_at(in->t_s, in->takeup_N, n, &ka, t, Fa0), 0, NAN, NAN};
    u.tsh = input_at(in->t_s, in->shaft_torque_N_m, n, &kt, t, NAN);
    /* start in steady running at the first input (the drive's drive_set_initial_speed): run
     * 3 s of the constant first input before t0 */
    double pp = 0.5 * P->motor_poles, wm = 2 * M_PI * u.f / pp, h = m->dt_s;
    for (int s = 0; s < (int)(3.0 / h); s++) {
        qs_eval e;
        qs_rhs(m, wm, &u, &e);
        double k1 = e.wm_dot;
        u.A0 = e.A;
        qs_rhs(m, wm + 0.5 * h * k1, &u, &e);
        wm += h * e.wm_dot; /* midpoint (RK2): the motor mode (~8 ms) is well resolved at 1 ms */
        u.A0 = e.A;
    }
    kf = kq = ka = kt = 0;
    double theta = 0, Aprev = u.A0;
    /* Step size. The motor's mechanical mode (~8 ms on the validation rig) needs dt_s through
     * a fast frequency ramp and the transient after it; where the converter frequency changes
     * slowly (<= 10 Hz/s, as on a rig's plateaus and 2 Hz/s ramps) the state follows the input
     * quasi-statically and dt_slow_s keeps the midpoint rule stable (lambda h ~ 1) and within
     * the sensor noise. The choice depends on the inputs only, never on the parameters, so the
     * finite-difference Jacobian of a fit stays smooth. A recorded torque input varies at every
     * sample: dt_s throughout. */
    const int coarse_ok = m->dt_slow_s > h && !in->shaft_torque_N_m;
    /* Steady running: where the inputs hold still until the next sample and the state has
     * settled (|w'| h below 1e-13 |w|: the midpoint rule's fixed point, reached geometrically
     * after a change), the state does not move and the step is skipped, and a sample equal in
     * state and inputs to the one before copies its outputs. The error is that 1e-13, far
     * below a fit's difference step (1e-4 of a parameter's scale). */
    const int skip_ok = coarse_ok && m->ripple_N_m == 0;
    double fast_until = -INFINITY, wdot = INFINITY;
    for (size_t i = 0; i < ns; i++) {
        double ti = ts[i];
        int held = 0, stepped = 0;
        while (t < ti) {
            if (skip_ok && fabs(wdot) * m->dt_slow_s <= 1e-13 * fabs(wm) && inputs_hold(in, kf, kq, ka, ti)) {
                theta += (ti - t) * wm / P->gear_ratio;
                t = ti;
                input_at(in->t_s, in->f_Hz, n, &kf, t, 0);
                input_at(in->t_s, in->feed_kg_s, n, &kq, t, 0);
                input_at(in->t_s, in->takeup_N, n, &ka, t, Fa0);
                held = 1;
                break;
            }
            double hstep = h;
            if (coarse_ok) {
                if (kf + 1 < n && in->f_Hz && fabs(in->f_Hz[kf + 1] - in->f_Hz[kf]) >
                                                  10.0 * (in->t_s[kf + 1] - in->t_s[kf]))
                    fast_until = fmax(fast_until, in->t_s[kf + 1] + 0.3);
                if (t >= fast_until) hstep = m->dt_slow_s;
            }
            double hh = fmin(hstep, ti - t);
            size_t a = kf, b = kq, c = ka, d = kt;
            qs_in u0 = {input_at(in->t_s, in->f_Hz, n, &a, t, 0), input_at(in->t_s, in->feed_kg_s, n, &b, t, 0),
                        input_at(in->t_s, in->takeup_N, n, &c, t, Fa0), 0, NAN,
                        input_at(in->t_s, in->shaft_torque_N_m, n, &d, t, NAN)};
            a = kf, b = kq, c = ka, d = kt;
            double tm = t + 0.5 * hh;
            qs_in um = {input_at(in->t_s, in->f_Hz, n, &a, tm, 0), input_at(in->t_s, in->feed_kg_s, n, &b, tm, 0),
                        input_at(in->t_s, in->takeup_N, n, &c, tm, Fa0), 0, NAN,
                        input_at(in->t_s, in->shaft_torque_N_m, n, &d, tm, NAN)};
            u0.theta = theta;
            um.theta = theta + 0.5 * hh * wm / P->gear_ratio;
            u0.A0 = Aprev;
            qs_eval e;
            qs_rhs(m, wm, &u0, &e);
            um.A0 = e.A;
            double wmid = wm + 0.5 * hh * e.wm_dot;
            qs_rhs(m, wmid, &um, &e);
            theta += hh * wmid / P->gear_ratio;
            wm += hh * e.wm_dot;
            wdot = e.wm_dot;
            stepped = 1;
            Aprev = e.A;
            t += hh;
            /* advance the input cursors monotonically */
            input_at(in->t_s, in->f_Hz, n, &kf, t, 0);
            input_at(in->t_s, in->feed_kg_s, n, &kq, t, 0);
            input_at(in->t_s, in->takeup_N, n, &ka, t, Fa0);
            input_at(in->t_s, in->shaft_torque_N_m, n, &kt, t, NAN);
            if (!isfinite(wm)) return -1;
        }
        size_t a = kf, b = kq, c = ka, d = kt;
        qs_in ui = {input_at(in->t_s, in->f_Hz, n, &a, t, 0), input_at(in->t_s, in->feed_kg_s, n, &b, t, 0),
                    input_at(in->t_s, in->takeup_N, n, &c, t, Fa0), theta, Aprev,
                    input_at(in->t_s, in->shaft_torque_N_m, n, &d, t, NAN)};
        /* a copy only where the state has not moved since the sample before */
        if (held && !stepped && i > 0 && ts == in->t_s) copy_sample(out, i, theta);
        else sample(m, wm, &ui, out, i);
    }
    /* the readings' response time: y_i = y_{i-1} + (1 - exp(-dt_i / tau)) (x_i - y_{i-1}), the
     * exact response of a first-order lag to an input held over each interval */
    if (m->lag_s > 1e-9)
        for (int c = 0; c < NCH; c++) {
            if (!out->y[c]) continue;
            for (size_t i = 1; i < ns; i++) {
                double a = -expm1(-(ts[i] - ts[i - 1]) / m->lag_s);
                out->y[c][i] = out->y[c][i - 1] + a * (out->y[c][i] - out->y[c][i - 1]);
            }
        }
    return 0;
}
