/* The equivalent circuit of an induction motor from its nameplate (mdl/motor.h). */
#include <mdl/motor.h>

#include <complex.h>
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>
#include <gsl/gsl_vector.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

double mdl_nameplate_slip(const mdl_nameplate *np)
{
    const double n_sync = 120 * np->rated_frequency_Hz / np->poles;
    return 1 - np->rated_speed_rpm / n_sync;
}

void mdl_motor_point_at(const mdl_nameplate *np, const mdl_motor_circuit *c, double s,
                        mdl_motor_point *o)
{
    const double complex V = np->rated_voltage_V / sqrt(3.0);
    const double complex Zr = c->Rr / s + I * c->Xlr;
    const double complex Yp = 1 / c->Rfe + 1 / (I * c->Xm) + 1 / Zr;
    const double complex Is = V / (c->Rs + I * c->Xls + 1 / Yp);
    const double complex E = Is / Yp, Ir = E / Zr;
    const double w_sync = 4 * M_PI * np->rated_frequency_Hz / np->poles;
    const double P_ag = 3 * creal(Ir * conj(Ir)) * c->Rr / s;
    o->slip = s;
    o->torque_N_m = P_ag / w_sync;
    o->current_A = cabs(Is);
    o->power_in_W = 3 * creal(V * conj(Is));
    o->power_factor = o->power_in_W / (3 * cabs(V) * o->current_A);
    o->power_out_W = P_ag * (1 - s);
    o->efficiency = o->power_in_W > 0 ? o->power_out_W / o->power_in_W : 0;
}

typedef struct {
    const mdl_nameplate *np;
    double s, P_in, Q_in, P_fe, I_st;
} fit;

static void unpack(const gsl_vector *x, mdl_motor_circuit *c, double share)
{
    const double Xl = exp(gsl_vector_get(x, 2));
    c->Rs = exp(gsl_vector_get(x, 0)), c->Rr = exp(gsl_vector_get(x, 1));
    c->Xls = share * Xl, c->Xlr = (1 - share) * Xl;
    c->Xm = exp(gsl_vector_get(x, 3)), c->Rfe = exp(gsl_vector_get(x, 4));
}

/* the five conditions, each relative to its target */
static int residual(const gsl_vector *x, void *user, gsl_vector *f)
{
    const fit *F = user;
    const mdl_nameplate *np = F->np;
    mdl_motor_circuit c;
    unpack(x, &c, np->stator_leakage_share);
    mdl_motor_point r, st;
    mdl_motor_point_at(np, &c, F->s, &r);
    mdl_motor_point_at(np, &c, 1, &st);
    const double complex V = np->rated_voltage_V / sqrt(3.0);
    const double complex Zr = c.Rr / F->s + I * c.Xlr;
    const double complex Yp = 1 / c.Rfe + 1 / (I * c.Xm) + 1 / Zr;
    const double complex Is = V / (c.Rs + I * c.Xls + 1 / Yp), E = Is / Yp;
    const double Q = 3 * cimag(V * conj(Is)), P_fe = 3 * creal(E * conj(E)) / c.Rfe;
    gsl_vector_set(f, 0, r.power_in_W / F->P_in - 1);
    gsl_vector_set(f, 1, Q / F->Q_in - 1);
    gsl_vector_set(f, 2, r.power_out_W / np->rated_power_W - 1);
    gsl_vector_set(f, 3, st.current_A / F->I_st - 1);
    gsl_vector_set(f, 4, P_fe / F->P_fe - 1);
    return GSL_SUCCESS;
}

int mdl_motor_estimate(mdl_ctx *ctx, const mdl_nameplate *np, mdl_motor_circuit *out)
{
    const struct { const char *k; double v, lo, hi; } in[] = {
        {"rated_power_W", np->rated_power_W, 1, 1e8},
        {"rated_voltage_V", np->rated_voltage_V, 1, 1e5},
        {"rated_frequency_Hz", np->rated_frequency_Hz, 1, 1e4},
        {"power_factor", np->power_factor, 0.05, 0.99},
        {"efficiency", np->efficiency, 0.05, 0.995},
        {"starting_current_ratio", np->starting_current_ratio, 1.5, 15},
        {"iron_loss_fraction", np->iron_loss_fraction, 0.01, 0.8},
        {"stator_leakage_share", np->stator_leakage_share, 0.1, 0.9}};
    for (size_t i = 0; i < sizeof in / sizeof in[0]; i++)
        if (!(in[i].v >= in[i].lo && in[i].v <= in[i].hi))
            return MDL_FAIL(ctx, MDL_E_INPUT, "motor nameplate: %s = %g: must be in [%g, %g]",
                            in[i].k, in[i].v, in[i].lo, in[i].hi);
    const double s = mdl_nameplate_slip(np);
    if (!(np->poles >= 2) || !(s > 0 && s < 0.5))
        return MDL_FAIL(ctx, MDL_E_INPUT, "motor nameplate: rated_speed_rpm = %g: the rated slip "
                        "%g must be in (0, 0.5) for %d poles at %g Hz (synchronous %g rpm)",
                        np->rated_speed_rpm, s, np->poles, np->rated_frequency_Hz,
                        120 * np->rated_frequency_Hz / np->poles);
    const double P_in = np->rated_power_W / np->efficiency, loss = P_in - np->rated_power_W;
    const double V = np->rated_voltage_V / sqrt(3.0), In = P_in / (3 * V * np->power_factor);
    fit F = {np, s, P_in, P_in * tan(acos(np->power_factor)), np->iron_loss_fraction * loss,
             np->starting_current_ratio *
                 (np->rated_current_A > 0 ? np->rated_current_A : In)};
    /* start: the rotor carries the active current, the stator resistance is as large, the
     * leakage is what limits the starting current, the magnetising current is the reactive */
    const double Ia = In * np->power_factor, Irr = In * sin(acos(np->power_factor));
    const double Rr0 = np->rated_power_W * s / (3 * Ia * Ia * (1 - s));
    const double Zst = V / F.I_st, X0 = sqrt(fmax(Zst * Zst - 4 * Rr0 * Rr0, 0.1 * Zst * Zst));
    const double x0[5] = {log(Rr0), log(Rr0), log(X0), log(V / (0.8 * Irr)),
                          log(3 * V * V / F.P_fe)};
    gsl_vector *x = gsl_vector_alloc(5);
    gsl_multiroot_fsolver *sv = gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 5);
    if (!x || !sv) {
        gsl_vector_free(x);
        if (sv) gsl_multiroot_fsolver_free(sv);
        return MDL_FAIL(ctx, MDL_E_NOMEM, "motor estimate");
    }
    for (int i = 0; i < 5; i++) gsl_vector_set(x, i, x0[i]);
    gsl_multiroot_function fn = {residual, 5, &F};
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int st = gsl_multiroot_fsolver_set(sv, &fn, x), it = 0;
    while (!st && it++ < 200) {
        st = gsl_multiroot_fsolver_iterate(sv);
        if (st) break;
        st = gsl_multiroot_test_residual(sv->f, 1e-12);
        if (st != GSL_CONTINUE) break;
        st = 0;
    }
    double worst = 0;
    for (int i = 0; i < 5; i++) worst = fmax(worst, fabs(gsl_vector_get(sv->f, i)));
    unpack(sv->x, out, np->stator_leakage_share);
    gsl_set_error_handler(old);
    gsl_multiroot_fsolver_free(sv);
    gsl_vector_free(x);
    if (!(worst < 1e-8))
        return MDL_FAIL(ctx, MDL_E_NOCONV, "motor nameplate: no circuit meets the rated point "
                        "and the starting current (worst relative residual %.3g): check "
                        "power_factor, efficiency and starting_current_ratio", worst);
    return MDL_OK;
}
