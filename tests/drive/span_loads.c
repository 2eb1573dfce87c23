/* Loads on the belt's free spans (drive_set_span_loads) act as a string and a belt carry them.
 * The coupled run feeds the particles' loads on the belt's leg parts (the belt between the
 * drums, in the DEM) to the drive through this call.
 *
 * The empty validation elevator at 60 Hz, every effect off, take-up 200 N, from synchronous
 * speed; 1 s to settle, then averaged over 0.4 s.
 *  - Along the belt (statics): a braking force F on a leg is carried by the belt to the head
 *    drum, so the head shaft supplies F r more torque (drum radius r): within 1 % for F = 3 N on
 *    the up and on the down leg; its work in external_J = -F v T over the window within 1 %.
 *  - Across (a taut string): a force P at one interior grid point z = a of the up leg deflects
 *    it by w(a) = P I1 I2 / (I1 + I2), I1 = int_0^a dz / T*(z), I2 = int_a^H dz / T*(z), with
 *    T* = T(z) - rho v^2 (the moving string's effective tension, rho the belt's mass per
 *    length) and T(z) linear between the leg's end tensions read from drive_get_tension:
 *    within 1 % for P = 5 N at grid point M / 2 (the belt's weight steps at the buckets make
 *    T(z) only nearly linear; the spans get transverse damping, about critical, to settle:
 *    the machine's are undamped). The other points of the leg follow the same Green's function
 *    (the shape: within 1 % at a / 2).
 *  - The drum under the span (drive_params.span_drum_stiffness_N_m): 40 N inward at the first
 *    grid point of the up leg (z = 64 mm) would put it 20 mm inward, inside the boot drum's
 *    pitch circle (by 3.6 mm with the penalty off); with the default penalty it stays on the
 *    circle to within the load / stiffness (0.4 mm) and outside it, and the energy balance
 *    (the penalty's energy counted as elastic) holds as below.
 *  - The energy balance over each run within 0.5 % of the electric input; a non-finite load
 *    and a leg other than 0, 1 are refused. */
#include "drive_test.h"
#include "check.h"

#include <math.h>
#include <string.h>

typedef struct {
    double torque, v, ext_window;
    double w[64], z[64]; /* up leg at the end */
    double T_bot, T_top;  /* up leg's end tensions */
} steady;

/* tension of the up leg at its ends: the node elements nearest the tangent points */
static void leg_tensions(drive_ctx *c, const drive_params *p, double *bot, double *top)
{
    int n = 0;
    drive_get_tension(c, NULL, NULL, &n);
    double *s = malloc(n * sizeof *s), *T = malloc(n * sizeof *T);
    drive_get_tension(c, s, T, &n);
    const double r = p->drum_radius_m, H = p->head_height_m, L = p->belt_length_m;
    const double a4 = L - 0.5 * M_PI * r, a3 = a4 - H; /* up leg: s in [a3, a4) */
    double db = 1e9, dt = 1e9;
    for (int i = 0; i < n; i++) {
        if (fabs(s[i] - a3) < db) db = fabs(s[i] - a3), *bot = T[i];
        if (fabs(s[i] - a4) < dt) dt = fabs(s[i] - a4), *top = T[i];
    }
    free(s), free(T);
}

static int run_k(const double along[2], int g_load, double P, double k_drum, steady *out)
{
    drive_params p = dt_machine();
    if (k_drum >= 0) p.span_drum_stiffness_N_m = k_drum;
    p.takeup = "gravity";
    p.takeup_force_N = 200;
    /* the machine's spans are undamped across; damping (about critical for the first mode,
     * 3.3 Hz) lets the deflection settle to its static shape, which it does not change */
    p.belt_transverse_damping_N_s_m2 = 30;
    drive_ctx *c = dt_empty_at_sync(&p, 60);
    const int M = p.n_span_points;
    double *fn = calloc(2 * M, sizeof *fn);
    if (g_load >= 1) fn[g_load - 1] = P; /* up leg, grid point g_load */
    if (drive_set_span_loads(c, along, fn)) {
        printf("set-up: %s\n", drive_ctx_errmsg(c));
        drive_ctx_free(&c);
        free(fn);
        return 1;
    }
    dt_advance(c, 1.0);
    memset(out, 0, sizeof *out);
    const drive_outputs o = dt_mean_outputs(c, 1.0, 40, 0.01, &out->ext_window);
    out->torque = o.head_shaft_torque_N_m, out->v = o.belt_speed_m_s;
    drive_energy e1;
    drive_get_energy(c, &e1);
    drive_get_span_state(c, 0, out->z, out->w, NULL, NULL);
    leg_tensions(c, &p, &out->T_bot, &out->T_top);
    const double stored = e1.kinetic_J + e1.potential_J + e1.elastic_J - e1.stored_initial_J;
    const double diss = e1.motor_loss_J + e1.gear_loss_J + e1.belt_damping_J + e1.slip_J +
                        e1.effects_J + e1.stop_J;
    EXPECT_ABS(e1.electric_J + e1.external_J - stored - diss, 0.0, 0.005 * e1.electric_J,
               "energy balance over the run (J)");
    const double bad[2] = {NAN, 0};
    EXPECT_TRUE(drive_set_span_loads(c, bad, NULL) == DRIVE_E_INPUT, "a non-finite load is refused");
    EXPECT_TRUE(drive_get_span_state(c, 2, NULL, NULL, NULL, NULL) == DRIVE_E_INPUT,
                "leg 2 is refused");
    drive_ctx_free(&c);
    free(fn);
    return 0;
}

static int run(const double along[2], int g_load, double P, steady *out)
{
    return run_k(along, g_load, P, -1, out);
}

/* int dz / (T(z) - rho v^2) over [z0, z1], T linear from Tb at 0 to Tt at H (exact) */
static double flex(double z0, double z1, double Tb, double Tt, double H, double rv2)
{
    const double k = (Tt - Tb) / H, a = Tb - rv2;
    return fabs(k) < 1e-12 ? (z1 - z0) / a : log((a + k * z1) / (a + k * z0)) / k;
}

int main(void)
{
    const double F = 3, P = 5, zero[2] = {0, 0}, up[2] = {F, 0}, down[2] = {0, F};
    const drive_params p = dt_machine();
    const int M = p.n_span_points, g = M / 2;
    steady s0, su, sd, sn;
    if (run(zero, 0, 0, &s0) || run(up, 0, 0, &su) || run(down, 0, 0, &sd) ||
        run(zero, g, P, &sn)) {
        EXPECT_TRUE(0, "drive runs");
        return check_summary();
    }
    const double r = p.drum_radius_m, H = p.head_height_m, T = 0.4;
    printf("head-shaft torque [N m]: empty %.5f, %g N on the up leg %.5f, on the down leg %.5f\n",
           s0.torque, F, su.torque, sd.torque);
    EXPECT_REL(su.torque - s0.torque, F * r, 0.01, "torque rise, brake on the up leg (N m)");
    EXPECT_REL(sd.torque - s0.torque, F * r, 0.01, "torque rise, brake on the down leg (N m)");
    EXPECT_REL(su.ext_window, -F * su.v * T, 0.01, "up-leg load's work in external_J (J)");
    EXPECT_REL(sd.ext_window, -F * sd.v * T, 0.01, "down-leg load's work in external_J (J)");
    /* the string: deflection by the load alone (the empty run's own deflection subtracted) */
    const double rv2 = p.belt_mass_kg_m * sn.v * sn.v, a = sn.z[g];
    const double I1 = flex(0, a, sn.T_bot, sn.T_top, H, rv2);
    const double I2 = flex(a, H, sn.T_bot, sn.T_top, H, rv2);
    const double w_an = P * I1 * I2 / (I1 + I2);
    const double w_half_an = w_an * flex(0, 0.5 * a, sn.T_bot, sn.T_top, H, rv2) / I1;
    const int gh = g / 2;
    printf("up leg: tensions %.2f .. %.2f N; load %g N at z = %.4f m: w = %.4f mm (string %.4f mm); "
           "at z = %.4f m %.4f mm (string %.4f mm)\n", sn.T_bot, sn.T_top, P, a,
           1e3 * (sn.w[g] - s0.w[g]), 1e3 * w_an, sn.z[gh], 1e3 * (sn.w[gh] - s0.w[gh]),
           1e3 * w_half_an);
    EXPECT_REL(sn.w[g] - s0.w[g], w_an, 0.01, "deflection under a point load vs taut string (m)");
    EXPECT_REL(sn.w[gh] - s0.w[gh], w_half_an, 0.01,
               "deflection half way to the load vs taut string (m)");
    /* the drum under the span: the first grid point of the up leg pushed inward */
    steady sp, so;
    if (run_k(zero, 1, 40, -1, &sp) || run_k(zero, 1, 40, 0, &so)) {
        EXPECT_TRUE(0, "drive runs, drum under the span");
        return check_summary();
    }
    double u = 0; /* the boot axis sits u below z = 0; u is ~2 mm, read as the drive reports it */
    {
        drive_params q = p;
        q.takeup = "gravity", q.takeup_force_N = 200;
        drive_ctx *c = dt_empty_at_sync(&q, 60);
        dt_advance(c, 0.5);
        drive_get_drum_state(c, NULL, NULL, &u);
        drive_ctx_free(&c);
    }
    const double dp = hypot(-r + sp.w[1], sp.z[1] + u), d0 = hypot(-r + so.w[1], so.z[1] + u);
    printf("40 N inward at z = %.3f m on the up leg: w = %.2f mm, %.3f mm from the boot axis "
           "(pitch radius %.3f mm); penalty off: w = %.2f mm, %.3f mm\n", sp.z[1], 1e3 * sp.w[1],
           1e3 * dp, 1e3 * r, 1e3 * so.w[1], 1e3 * d0);
    EXPECT_TRUE(d0 < r - 0.002, "without the drum the span point goes > 2 mm inside the drum");
    EXPECT_ABS(dp, r, 40 / p.span_drum_stiffness_N_m * 1.5,
               "with the drum it stays on the drum's pitch circle (m)");
    return check_summary();
}
