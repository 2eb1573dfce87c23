/* The drive-train model: right-hand side of the ODE integrated by CVODE.
 *
 * Belt (Lagrangian, along the belt): N nodes on the pitch line of a fixed reference path (the
 * loop with the take-up at nominal). Node i sits at arc length s_i = X + i l_ref + d_i, where X
 * is a rigid reference motion (X' = r w_head) and d_i the state; keeping d_i small keeps the
 * relative tolerance from swamping the strains. Element i joins nodes i and i+1 with length
 *   D_i = s_{i+1} - s_i + 2u (Phi(s_{i+1}) - Phi(s_i)),   strain e_i = D_i / l0 - 1,
 * where u is the take-up travel and Phi a smooth step (0 -> 1) across the boot wrap: the two legs'
 * extra length 2u is fed in at the boot drum, where the take-up acts. Kelvin-Voigt axial
 * element: T_i = EA (e_i + tau de_i/dt) (Kelvin-Voigt solid; e.g. Nordell & Ciozda 1984 for
 * conveyor belts). Gravity acts on the lumped node masses at their actual height: the point at
 * reference arc length s sits at real arc length s + 2u Phi(s) on the loop with the boot drum
 * lowered by u (drive_path_eval_u), the same map that gives the strains, so that elastic and
 * gravity energies belong to one geometry.
 * The equations are Lagrange's equations of kinetic energy sum m v^2/2 + ..., this potential,
 * the Kelvin-Voigt dissipation function and the friction forces, so the energy account closes.
 *
 * Drum contact: a node on a wrap (weighted by the share of its length l_ref lying on the wrap)
 * is pressed on the drum with N = (T - rho' v^2) l_ref / r + gravity's normal component - the
 * load's outward component (the discrete form of the belt equilibrium dN = T dtheta), and feels
 * Coulomb friction F = -mu N tanh(v_slip / v_reg) (regularised Coulomb). Summed over a fully
 * sliding wrap this gives dT/dtheta = mu T, i.e. Euler-Eytelwein T1/T2 = exp(mu theta); it is not
 * imposed anywhere.
 *
 * Free spans (transverse, Eulerian): M interior points per leg carry the x deflection w(z) of an
 * axially moving string: rho_t (w_tt + 2 V w_zt + V^2 w_zz) = (T w_z)_z + q - c w_t, V the belt
 * velocity along +z (Wickert & Mote 1990, J. Appl. Mech. 57, axially moving string), ends fixed at
 * the drum tangent points. rho_t smears the bucket masses over the loop (their attachment
 * points move through the grid). Tension along a span is linear between its end tensions.
 *
 * Head drum and motor are one rigid shaft through the gearbox (ratio n): motor J_m w_m' =
 * T_m - A, drum J_h w_h' = n (A - L_g(A)) + belt torque - load, with w_m = n w_h; A, the torque
 * into the gearbox, solves both (scalar Newton). The loss torque L_g = (1 - eta)|A| opposes
 * the motor's rotation: forward efficiency exactly eta; reverse power flow sees 1/(2 - eta).
 *
 * Take-up carriage (mass m_c, travel u positive down): m_c u'' = F_takeup - sum_i T_i 2 dPhi_i
 * + sum_j m_j g psi_j + end stops. F_takeup is constant (gravity: it includes the carriage
 * weight) or preload - k u (spring). */
#include "drive_impl.h"

#include <math.h>
#include <string.h>


double drive_frequency_at(const drive_ctx *ctx, double t)
{
    size_t n = ctx->sch_n;
    if (n == 0) return 0;
    if (t <= ctx->sch_t[0]) return ctx->sch_f[0];
    for (size_t i = 1; i < n; i++) {
        if (t < ctx->sch_t[i]) {
            double t0 = ctx->sch_t[i - 1], t1 = ctx->sch_t[i];
            if (t1 <= t0) return ctx->sch_f[i];
            return ctx->sch_f[i - 1] + (ctx->sch_f[i] - ctx->sch_f[i - 1]) * (t - t0) / (t1 - t0);
        }
    }
    return ctx->sch_f[n - 1];
}

/* Signed distance of node i from path position p, wrapped into [-L/2, L/2). */
static double node_rel(const drive_ctx *ctx, const double *y, double X, int i, double p)
{
    double L = ctx->path.L;
    double d = fmod(X + i * ctx->l_ref + SV(y, ctx->N, i) - p, L);
    if (d >= 0.5 * L) d -= L;
    if (d < -0.5 * L) d += L;
    return d;
}

/* Tension of the element that contains path position p (its start node at or before p); e and w
 * receive the two elements interpolated between and their weights (for the Jacobian). */
static double tension_at(const drive_ctx *ctx, const double *y, double X, double p, int e[2], double w[2])
{
    int N = ctx->N;
    double L = ctx->path.L;
    double rel = fmod(p - X, L);
    if (rel < 0) rel += L;
    int i = (int)floor(rel / ctx->l_ref) % N;
    /* nodes deviate from the even grid by d_i, small against l_ref: a few steps at most */
    for (int it = 0; it < N && node_rel(ctx, y, X, i, p) > 0; it++) i = (i + N - 1) % N;
    for (int it = 0; it < N && node_rel(ctx, y, X, (i + 1) % N, p) <= 0; it++) i = (i + 1) % N;
    /* interpolate between element midpoints, so that the value is continuous as nodes pass p
     * (a piecewise-constant read-out would put jumps into the span equations) */
    int ip = (i + 1) % N, im = (i + N - 1) % N;
    double ri = node_rel(ctx, y, X, i, p), rn = node_rel(ctx, y, X, ip, p);
    double mid = 0.5 * (ri + rn); /* element i's midpoint relative to p */
    if (mid <= 0) { /* p beyond the midpoint: towards element i+1 */
        double rnn = node_rel(ctx, y, X, (ip + 1) % N, p), midn = 0.5 * (rn + rnn);
        double a = midn > mid ? -mid / (midn - mid) : 0;
        e[0] = i, e[1] = ip, w[0] = 1 - a, w[1] = a;
        return (1 - a) * ctx->T_tot[i] + a * ctx->T_tot[ip];
    }
    double midp = 0.5 * (node_rel(ctx, y, X, im, p) + ri);
    double a = mid > midp ? mid / (mid - midp) : 0;
    e[0] = i, e[1] = im, w[0] = 1 - a, w[1] = a;
    return (1 - a) * ctx->T_tot[i] + a * ctx->T_tot[im];
}

/* Gear loss torque, motor side, for gear input torque A at motor speed wm (drive/effect.h). */
static double gear_loss(const drive_ctx *ctx, double A, double wm, double eff_loss)
{
    return drive_gear_loss(ctx->p.gear_efficiency, A, wm, eff_loss);
}

static void effects_eval(const drive_ctx *ctx, const drive_effect_state *es, drive_effect_out *eo)
{
    drive_effects_eval(DRIVE_MAX_EFFECTS, ctx->eff_on, ctx->eff_par, es, eo);
}

int drive_model_eval(drive_ctx *ctx, double t, const double *y, double *ydot, double *q,
                     drive_outputs *out)
{
    const drive_params *P = &ctx->p;
    const drive_path *pa = &ctx->path;
    int N = ctx->N, M = ctx->M;
    double r = pa->r, H = pa->H, lr = ctx->l_ref, l0 = ctx->l0, g = P->gravity_m_s2;
    double EA = P->belt_EA_N, tau = P->belt_retardation_s, rho = P->belt_mass_kg_m;
    const double *sc = y + ctx->off_s;
    double wm = sc[S_WM], wb = sc[S_WB], u = sc[S_U], ud = sc[S_UD], X = sc[S_X];
    double n = P->gear_ratio, wh = wm / n;
    double *Phi = ctx->Phi, *dPhi = ctx->dPhi, *Tel = ctx->T_el, *T = ctx->T_tot;
    double *fx = ctx->fx, *fz = ctx->fz, *fq = ctx->fq;
    double Pw[NQ] = {0};
    ctx->n_rhs++;

    /* mean belt speed */
    double vbar = 0;
    for (int i = 0; i < N; i++) vbar += VV(y, N, i);
    vbar /= N;

    /* effects that do not depend on the gear torque are evaluated with A from the last pass;
     * the gear-dependent ones are re-evaluated inside the Newton iteration below. */
    for (int i = 0; i < N; i++) {
        double s = X + i * lr + SV(y, N, i);
        drive_phi_eval(pa, s, &Phi[i], &dPhi[i]);
        fx[i] = fz[i] = 0;
    }
    for (int j = 0; j < 2 * M; j++) fq[j] = 0;
    /* element strains and tensions */
    double Fu_belt = 0;
    for (int i = 0; i < N; i++) {
        int j = (i + 1) % N;
        double si = SV(y, N, i);
        double Phj = Phi[j] + (j == 0 ? 1.0 : 0.0); /* Phi(s_0 + L) = Phi(s_0) + 1 */
        /* s_j - s_i = l_ref + d_j - d_i for every element, the seam included (L = N l_ref) */
        double D = lr + (SV(y, N, j) - si) + 2 * u * (Phj - Phi[i]);
        double vi = VV(y, N, i), vj = VV(y, N, j);
        double e = D / l0 - 1;
        double edot = (vj - vi + 2 * ud * (Phj - Phi[i]) + 2 * u * (dPhi[j] * vj - dPhi[i] * vi)) / l0;
        Tel[i] = EA * e;
        T[i] = EA * (e + tau * edot);
        Pw[Q_DAMP] += EA * tau * l0 * edot * edot;
        ctx->c_fu[i] = -2 * T[i] * (Phj - Phi[i]);
        Fu_belt += ctx->c_fu[i];
    }

    /* bucket loads onto node force accumulators (x, z) and the transverse grid (bucket.c) */
    const double h = H / (M + 1);
    drive_bucket_loads_spread(ctx, y, X, u, fx, fz, fq);

    /* loads on the free spans from outside (drive_set_span_loads): along each leg spread evenly
     * over its nodes (they move together to within the belt's strain rate), across at the grid
     * points; their work is external, as the buckets' */
    if (ctx->span_along_N[0] != 0 || ctx->span_along_N[1] != 0) {
        int n_leg[2] = {0, 0};
        for (int i = 0; i < N; i++) {
            const int lg = drive_node_leg(pa, X + i * lr + SV(y, N, i));
            if (lg >= 0) n_leg[lg]++;
        }
        for (int i = 0; i < N; i++) {
            const int lg = drive_node_leg(pa, X + i * lr + SV(y, N, i));
            if (lg >= 0) fx[i] -= ctx->span_along_N[lg] / n_leg[lg];
        }
    }
    for (int j = 0; j < 2 * M; j++) fq[j] += ctx->span_normal_N[j];

    /* nodes: gravity, tension, friction */
    double vreg = P->slip_velocity_m_s, mu = P->belt_drum_friction;
    double tq_head = 0, tq_boot = 0, Fu_grav = 0, slip_h = 0, wsum_h = 0;
    drive_effect_state es = {wm, wh, wb, vbar, 0, 0, 0, 0, 0, vbar, P->drum_radius_m,
                             P->bucket_frontal_area_m2};
    drive_effect_out eo;
    effects_eval(ctx, &es, &eo);
    vreg *= eo.slip_velocity_factor;
    for (int i = 0; i < N; i++) {
        int im = (i + N - 1) % N;
        double s = drive_path_reduce(pa, X + i * lr + SV(y, N, i)), v = VV(y, N, i), m = ctx->m_node[i];
        drive_path_pt pt;
        drive_path_eval_u(pa, s, u, &pt);
        double F = (T[i] - T[im]) * (1 + 2 * u * dPhi[i]) - m * g * pt.dzds + fx[i];
        Fu_grav -= m * g * pt.dzdu;
        ctx->c_fu[i] -= m * g * pt.dzdu;
        ctx->c_head[i] = ctx->c_boot[i] = 0;
        Pw[Q_EXT] += fx[i] * v;
        double Tn = 0.5 * (T[i] + T[im]);
        for (int w = 0; w < 2; w++) {
            double sh = drive_wrap_share(pa, s, lr, w);
            if (sh <= 0) continue;
            double Nn = (Tn - rho * v * v) * lr / r + m * g * pt.nz - fz[i];
            Nn = sh * fmax(Nn, 0.0);
            /* Slip speed of the belt on the drum surface. The material point at reference s
             * sits at real arc length s + 2u Phi(s) (the take-up's extra length is fed in
             * across the boot wrap), so in steady running it passes the boot drum at
             * v (1 + 2u Phi'), and the reference nodes crowd in the window so that this real
             * speed is the same as on the legs. The slip is that minus r w_b; v - r w_b made a
             * steady belt creep on the idle boot drum and drag the head shaft (~F_takeup^2.3:
             * 0.134 N m at 300 N, tests/drive/takeup_slip.c). Virtual work of F_f along the
             * real arc gives the node the force F_f (1 + 2u Phi'), so the friction power is
             * F_f v_slip. Left out on purpose: the term u' (2 Phi - 1) of the same map. It is
             * an artifact of where the map puts the extra length (a real belt on the drum moves
             * with the drum as the carriage moves, the legs stretch), and with it the stuck
             * wrap would lock the carriage (mu N / v_reg is stiff). On the head wrap Phi is
             * constant and the map the identity. */
            double Jv = w == 1 ? 1 + 2 * u * dPhi[i] : 1;
            double vs = v * Jv - r * (w == 0 ? wh : wb);
            double Ff = -mu * Nn * tanh(vs / vreg);
            F += Ff * Jv;
            Pw[Q_SLIP] -= Ff * vs;
            if (w == 0) {
                tq_head -= Ff * r;
                ctx->c_head[i] = -Ff * r;
                slip_h += sh * vs;
                wsum_h += sh;
            } else {
                tq_boot -= Ff * r;
                ctx->c_boot[i] = -Ff * r;
            }
        }
        if (ydot) {
            ydot[2 * drive_slot(N, i)] = v - r * wh;
            ydot[2 * drive_slot(N, i) + 1] = F / m;
        }
    }

    /* tangent-point tensions (head: up leg end a4 = tight, down leg start a1 = slack) */
    double T1 = tension_at(ctx, y, X, pa->a4, ctx->tk_e[0], ctx->tk_w[0]);
    double T2 = tension_at(ctx, y, X, pa->a1, ctx->tk_e[1], ctx->tk_w[1]);
    double T3 = tension_at(ctx, y, X, pa->a2, ctx->tk_e[2], ctx->tk_w[2]);
    double T4 = tension_at(ctx, y, X, pa->a3, ctx->tk_e[3], ctx->tk_w[3]);
    es.head_tension_sum_N = T1 + T2;
    es.boot_tension_sum_N = T3 + T4;
    es.head_bearing_load_N = T1 + T2;
    es.boot_bearing_load_N = T3 + T4;

    /* motor + gear + head drum */
    double f = drive_frequency_at(ctx, t), V = drive_vfd_voltage(P, f);
    drive_motor_point mp;
    if (ctx->n_m) { /* dq: the fluxes are states */
        double dl[DRIVE_MOTOR_DQ_STATES];
        drive_motor_dq_eval(P, f, V, wm, y + ctx->off_m, dl, &mp);
        if (ydot) memcpy(ydot + ctx->off_m, dl, sizeof dl);
    } else
        drive_motor_eval(P, f, V, wm, &mp);
    double Jm = P->motor_inertia_kg_m2, Jh = P->head_inertia_kg_m2;
    /* the resisting torques on the head shaft from outside: the analytic head load and the
     * load on the head drum's surface (drive_set_drum_loads) */
    const double Lh = ctx->head_load_N_m + ctx->drum_load_N_m[0];
    double A = (Jh * mp.torque_N_m + n * Jm * (tq_head - Lh)) / (Jh + n * n * Jm);
    double B = 0, Lg = 0, Leff = 0;
    for (int it = 0; it < 20; it++) {
        es.gear_torque_N_m = A;
        effects_eval(ctx, &es, &eo);
        B = tq_head - Lh + eo.head_torque_N_m;
        double hA = Jh * (mp.torque_N_m - A) - n * Jm * (n * (A - gear_loss(ctx, A, wm, eo.gear_loss_torque_N_m)) + B);
        double dA = 1e-7 * (1 + fabs(A));
        es.gear_torque_N_m = A + dA;
        drive_effect_out eo2;
        effects_eval(ctx, &es, &eo2);
        double hB = Jh * (mp.torque_N_m - A - dA) -
                    n * Jm * (n * (A + dA - gear_loss(ctx, A + dA, wm, eo2.gear_loss_torque_N_m)) + B);
        double hprime = (hB - hA) / dA, step = -hA / hprime;
        /* h(A, B) = 0 with dh/dB = -n Jm: dA/dB = n Jm / h', and wm' = (T_m - A) / Jm */
        ctx->dwm_dB = -n / hprime;
        A += step;
        if (fabs(step) <= 1e-13 * (1 + fabs(A))) break;
    }
    es.gear_torque_N_m = A;
    effects_eval(ctx, &es, &eo);
    Lg = gear_loss(ctx, A, wm, 0);
    Leff = gear_loss(ctx, A, wm, eo.gear_loss_torque_N_m) - Lg;
    B = tq_head - Lh + eo.head_torque_N_m;
    double wm_dot = (mp.torque_N_m - A) / Jm;
    double Tshaft = n * (A - Lg - Leff);

    /* effects acting on the buckets along the belt: spread on the attachment nodes */
    if (eo.bucket_force_N != 0) {
        for (int k = 0; k < P->n_buckets; k++) {
            int j = ctx->bucket_j[k], j1 = (j + 1) % N;
            double a = ctx->bucket_a[k];
            if (ydot) {
                ydot[2 * drive_slot(N, j) + 1] += (1 - a) * eo.bucket_force_N / ctx->m_node[j];
                ydot[2 * drive_slot(N, j1) + 1] += a * eo.bucket_force_N / ctx->m_node[j1];
            }
            Pw[Q_EFF] -= eo.bucket_force_N * ((1 - a) * VV(y, N, j) + a * VV(y, N, j1));
        }
    }

    /* take-up carriage */
    double Ftu = ctx->takeup->force(P, u);
    double pen = u > P->takeup_travel_max_m ? u - P->takeup_travel_max_m
                 : u < P->takeup_travel_min_m ? u - P->takeup_travel_min_m : 0;
    double ks = P->takeup_stop_stiffness_N_m;
    double cs = 2 * sqrt(ks * P->takeup_mass_kg) * fmin(1.0, fabs(pen) / 1e-4);
    double Fstop = -ks * pen - cs * ud;
    Pw[Q_STOP] = cs * ud * ud;
    /* transverse spans; the drums under them (drive_span_drum_contact) also push on the
     * take-up (Fu_span) */
    double Fu_span = 0;
    double Tspan[2][2] = {{T4, T1}, {T3, T2}}; /* [leg][bottom, top] */
    memcpy(ctx->Tsp, Tspan, sizeof Tspan);
    ctx->vbar = vbar;
    const double *yw = y + ctx->off_w;
    double ct = P->belt_transverse_damping_N_s_m2, rt = ctx->rho_t;
    for (int leg = 0; leg < 2; leg++) {
        double Vz = leg == 0 ? vbar : -vbar;
        for (int jj = 0; jj < M; jj++) {
            int idx = leg * M + jj;
            double w = yw[2 * idx], wd = yw[2 * idx + 1];
            double wl = jj > 0 ? yw[2 * (idx - 1)] : 0, wr = jj < M - 1 ? yw[2 * (idx + 1)] : 0;
            double wdl = jj > 0 ? yw[2 * (idx - 1) + 1] : 0, wdr = jj < M - 1 ? yw[2 * (idx + 1) + 1] : 0;
            double zl = (jj + 0.5) * h, zr = (jj + 1.5) * h;
            double Tl = Tspan[leg][0] + (Tspan[leg][1] - Tspan[leg][0]) * zl / H;
            double Tr = Tspan[leg][0] + (Tspan[leg][1] - Tspan[leg][0]) * zr / H;
            double acc = (Tr * (wr - w) - Tl * (w - wl)) / (h * h) -
                         rho * Vz * Vz * (wr - 2 * w + wl) / (h * h) -
                         2 * rho * Vz * (wdr - wdl) / (2 * h) + fq[idx] / h - ct * wd;
            double fw, fu, e, dfw;
            if (P->span_drum_stiffness_N_m > 0 &&
                drive_span_drum_contact(ctx, leg, jj, w, u, &fw, &fu, &e, &dfw))
                acc += fw / h, Fu_span += fu;
            if (ydot) {
                ydot[ctx->off_w + 2 * idx] = wd;
                ydot[ctx->off_w + 2 * idx + 1] = acc / rt;
            }
            Pw[Q_EXT] += fq[idx] * wd;
            Pw[Q_DAMP] += ct * wd * wd * h;
        }
    }
    const double udd = (Ftu + Fu_belt + Fu_grav + Fstop + Fu_span) / P->takeup_mass_kg;

    if (ydot) {
        double *sd = ydot + ctx->off_s;
        sd[S_WM] = wm_dot;
        sd[S_WB] = (tq_boot + eo.boot_torque_N_m - ctx->drum_load_N_m[1]) / P->boot_inertia_kg_m2;
        sd[S_U] = ud;
        sd[S_UD] = udd;
        sd[S_X] = r * wh;
    }
    Pw[Q_ELEC] = mp.power_W;
    Pw[Q_MOTOR] = mp.loss_stator_W + mp.loss_rotor_W + mp.loss_iron_W;
    Pw[Q_GEAR] = Lg * wm;
    Pw[Q_EFF] += Leff * wm - eo.head_torque_N_m * wh - eo.boot_torque_N_m * wb;
    Pw[Q_EXT] -= Lh * wh + ctx->drum_load_N_m[1] * wb;
    if (q) memcpy(q, Pw, sizeof Pw);
    /* the energy flows are integrated with the state (not as CVODES quadratures, which cost one
     * more rhs evaluation per step) */
    if (ydot) memcpy(ydot + ctx->off_q, Pw, sizeof Pw);

    if (out) {
        out->time_s = t;
        out->vfd_frequency_Hz = f;
        out->vfd_voltage_V = V;
        out->power_W = mp.power_W;
        out->current_A = mp.current_A;
        out->power_factor = mp.power_factor;
        out->motor_torque_N_m = mp.torque_N_m;
        out->motor_speed_rad_s = wm;
        out->motor_slip = mp.slip;
        out->head_shaft_torque_N_m = Tshaft;
        out->head_speed_rad_s = wh;
        out->boot_speed_rad_s = wb;
        out->belt_speed_m_s = vbar;
        out->tension_tight_N = T1;
        out->tension_slack_N = T2;
        out->takeup_force_N = -(Fu_belt + Fu_grav);
        out->takeup_travel_m = u;
        out->head_slip_m_s = wsum_h > 0 ? slip_h / wsum_h : 0;
        double mt = P->belt_drum_friction * M_PI;
        out->slip_margin = (T1 > 0 && T2 > 0) ? 1 - fabs(log(T1 / T2)) / mt : 0;
        /* up leg deflection */
        const double zp = P->deflection_probe_z_m;
        double wmax = 0, zf = isnan(zp) ? 0.5 * P->head_height_m : zp, ff = zf / h;
        int g0 = (int)floor(ff);
        double fr = ff - g0, wa = g0 >= 1 && g0 <= M ? yw[2 * (g0 - 1)] : 0,
               wb2 = g0 + 1 >= 1 && g0 + 1 <= M ? yw[2 * g0] : 0;
        out->deflection_feed_m = (1 - fr) * wa + fr * wb2;
        for (int jj = 0; jj < M; jj++)
            if (fabs(yw[2 * jj]) > fabs(wmax)) wmax = yw[2 * jj];
        out->deflection_max_m = wmax;
        out->power_meas_W = out->power_W;
        out->current_meas_A = out->current_A;
        out->drum_speed_meas_rpm = wh * 60 / (2 * M_PI);
        const drive_effect_type *const *ty = drive_effect_types();
        for (int e = 0; ty[e]; e++)
            if (ctx->eff_on[e] && ty[e]->sense) ty[e]->sense(ctx->eff_par[e], out);
    }
    if (ydot)
        for (int i = 0; i < ctx->n_state; i++)
            if (!isfinite(ydot[i])) return 1;
    return 0;
}

void drive_model_energy(const drive_ctx *ctx, const double *y, double *kin, double *pot, double *el)
{
    const drive_params *P = &ctx->p;
    const drive_path *pa = &ctx->path;
    int N = ctx->N, M = ctx->M;
    double lr = ctx->l_ref, l0 = ctx->l0, g = P->gravity_m_s2;
    const double *sc = y + ctx->off_s;
    double wm = sc[S_WM], wb = sc[S_WB], u = sc[S_U], ud = sc[S_UD], X = sc[S_X];
    double wh = wm / P->gear_ratio;
    double K = 0.5 * P->motor_inertia_kg_m2 * wm * wm + 0.5 * P->head_inertia_kg_m2 * wh * wh +
               0.5 * P->boot_inertia_kg_m2 * wb * wb + 0.5 * P->takeup_mass_kg * ud * ud;
    double U = 0, E = 0;
    for (int i = 0; i < N; i++) {
        double v = VV(y, N, i), s = X + i * lr + SV(y, N, i);
        K += 0.5 * ctx->m_node[i] * v * v;
        drive_path_pt pt;
        drive_path_eval_u(pa, s, u, &pt);
        U += ctx->m_node[i] * g * pt.z;
        int j = (i + 1) % N;
        double Pi, dPi, Pj, dPj;
        drive_phi_eval(pa, s, &Pi, &dPi);
        drive_phi_eval(pa, X + j * lr + SV(y, N, j), &Pj, &dPj);
        if (j == 0) Pj += 1;
        double D = lr + SV(y, N, j) - SV(y, N, i) + 2 * u * (Pj - Pi);
        double e = D / l0 - 1;
        E += 0.5 * P->belt_EA_N * l0 * e * e;
    }
    U += ctx->takeup->energy(P, u);
    double pen = u > P->takeup_travel_max_m ? u - P->takeup_travel_max_m
                 : u < P->takeup_travel_min_m ? u - P->takeup_travel_min_m : 0;
    E += 0.5 * P->takeup_stop_stiffness_N_m * pen * pen;
    const double *yw = y + ctx->off_w;
    double h = pa->H / (M + 1);
    /* the spans' strain energy as strings: (T - rho V^2) w'^2 / 2 over each grid interval (T
     * linear between the span's end tensions, rho V^2 of the moving belt, both from the last
     * model evaluation), the ends fixed; without it the work of transverse loads had nowhere to
     * go (0.43 J of a 40 N point load in the drive's balance) */
    for (int leg = 0; leg < 2; leg++) {
        const double Tb = ctx->Tsp[leg][0], Tt = ctx->Tsp[leg][1];
        const double rv2 = P->belt_mass_kg_m * ctx->vbar * ctx->vbar;
        for (int jj = 0; jj <= M; jj++) {
            const double wl = jj > 0 ? yw[2 * (leg * M + jj - 1)] : 0;
            const double wr = jj < M ? yw[2 * (leg * M + jj)] : 0;
            const double Ti = Tb + (Tt - Tb) * (jj + 0.5) * h / pa->H;
            E += 0.5 * (Ti - rv2) * (wr - wl) * (wr - wl) / h;
        }
    }
    for (int idx = 0; idx < 2 * M; idx++) {
        K += 0.5 * ctx->rho_t * h * yw[2 * idx + 1] * yw[2 * idx + 1];
        double fw, fu, e, dfw;
        if (drive_span_drum_contact(ctx, idx / M, idx % M, yw[2 * idx], u, &fw, &fu, &e, &dfw))
            E += e;
    }
    if (ctx->n_m) E += drive_motor_dq_energy(P, y + ctx->off_m); /* magnetic, dq motor */
    *kin = K;
    *pot = U;
    *el = E;
}
