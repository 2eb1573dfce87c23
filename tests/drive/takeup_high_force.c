/* High gravity take-up forces on the validation elevator (1.6 m centres, EA 1e5 N, N = 200),
 * against statics and the taut string, not against the code's own output.
 *
 * 1. Pre-strain and travel. Without gravity, at rest, the carriage balances the two legs,
 *    T = F/2 in every element, and the stretched belt fills the loop plus the two legs' extra
 *    length 2u: belt_length (1 + T/EA) = L + 2u, L = 2H + 2 pi r (the pitch line with the take-up
 *    at nominal), so u = (belt_length (1 + F/(2 EA)) - L) / 2. Checked at t = 0 and after 0.2 s
 *    at rest (an initial state out of equilibrium would move the carriage). The initial node
 *    placement used to march d_{i+1} from d_i in 5 sweeps, which diverged once 2u ~ l_ref:
 *    at F = 2250 N elements started at -2.8e7 N and 4.5e5 N (relative error 2.5e4; 2000 N:
 *    360, 200 N: 3.7e-4) and the run blew up. Tolerances: 1e-9 relative on the tensions
 *    (round-off of D / l0 - 1 at strain 1e-3 is ~1e-13), 1e-9 m on the travel.
 * 2. The first transverse frequency of the up leg at F = 5000 N, T = 2500 N:
 *    f_1 = 1/(2H) sqrt(T / rho') = 20.2 Hz (taut string; no gravity, no bucket mass, as in
 *    transverse_frequency.c; the 24-point grid is 0.07 % off). Tolerance 2 %.
 * 3. Running: empty at 50 Hz with gravity, 0.3 s, at 200, 2250 and 5000 N: completes; travel
 *    within 3e-4 m of the statics of 1. (the weight of belt and buckets, g rho_t (H + pi r / 2)
 *    = 17 N at the head, adds ~8.5 N to the mean tension: belt_length 8.5 / EA / 2 = 1.7e-4 m
 *    more travel); energy residual below 3e-4 of the electric input (the same at every force:
 *    8.2e-5 at 200 N, -9.8e-5 at 2250 N, -1.4e-4 at 5000 N).
 * 4. Beyond the travel: F = 6000 N needs u = 0.0598 m > travel_max 0.05 m; init refuses with
 *    DRIVE_E_INPUT naming the force and the travel. */
#include "drive_test.h"
#include "check.h"

static double travel_statics(const drive_params *p, double F)
{
    const double L = 2 * p->head_height_m + 2 * M_PI * p->drum_radius_m;
    return 0.5 * (p->belt_length_m * (1 + 0.5 * F / p->belt_EA_N) - L);
}

/* Largest |T_i - F/2| / (F/2) over the elements, and the take-up travel. */
static double tension_error(drive_ctx *c, double F, double *u)
{
    int n = 0;
    drive_get_tension(c, NULL, NULL, &n);
    double *T = malloc(n * sizeof *T), e = 0;
    drive_get_tension(c, NULL, T, &n);
    for (int i = 0; i < n; i++) e = fmax(e, fabs(T[i] - 0.5 * F) / (0.5 * F));
    free(T);
    drive_get_drum_state(c, NULL, NULL, u);
    return e;
}

static void prestrain_at_rest(double F)
{
    drive_params p = dt_machine();
    p.gravity_m_s2 = 0;
    p.takeup_force_N = F;
    drive_ctx *c = dt_create(&p);
    const double u_want = travel_statics(&p, F);
    char what[128];
    double u = 0;
    for (int k = 0; k < 2; k++) {
        if (k) dt_advance(c, 0.2);
        const double e = tension_error(c, F, &u);
        snprintf(what, sizeof what, "F = %g N, t = %g s: max |T - F/2| / (F/2)", F, k * 0.2);
        EXPECT_ABS(e, 0, 1e-9, what);
        snprintf(what, sizeof what, "F = %g N, t = %g s: take-up travel (m)", F, k * 0.2);
        EXPECT_ABS(u, u_want, 1e-9, what);
    }
    drive_ctx_free(&c);
}

static void transverse_frequency(double F)
{
    drive_params p = dt_machine();
    p.gravity_m_s2 = 0;
    p.bucket_mass_kg = 0;
    p.takeup_force_N = F;
    drive_ctx *c = dt_create(&p);
    const double H = p.head_height_m, M0[3] = {0, 0, 0};
    for (int k = 0; k < drive_get_n_buckets(c); k++) { /* a first-mode shaped side load */
        double pos[3];
        drive_get_bucket_pose(c, k, pos, NULL, NULL, NULL);
        if (pos[0] < -0.1 && pos[2] > 0 && pos[2] < H) {
            const double Fb[3] = {20.0 * sin(M_PI * pos[2] / H), 0, 0};
            drive_set_bucket_load(c, k, Fb, M0);
        }
    }
    const int n = 500; /* 10 periods at 20 Hz */
    const double dt = 1e-3;
    double *w = malloc(n * sizeof *w), mean = 0, first = -1, last = -1;
    for (int k = 0; k < n; k++) {
        dt_advance(c, (k + 1) * dt);
        drive_get_deflection(c, 0, 0.5 * H, &w[k]);
        mean += w[k] / n;
    }
    int cnt = 0;
    for (int k = 1; k < n; k++)
        if (w[k - 1] < mean && w[k] >= mean) {
            const double tc = (k + (mean - w[k - 1]) / (w[k] - w[k - 1])) * dt;
            if (first < 0) first = tc;
            last = tc, cnt++;
        }
    EXPECT_TRUE(cnt >= 5, "several periods seen");
    const double f_want = 1 / (2 * H) * sqrt(0.5 * F / p.belt_mass_kg_m);
    EXPECT_REL((cnt - 1) / (last - first), f_want, 0.02, "F = 5000 N: first transverse frequency (Hz)");
    free(w);
    drive_ctx_free(&c);
}

static void running(double F)
{
    drive_params p = dt_machine();
    p.takeup_force_N = F;
    drive_ctx *c = dt_empty_at_sync(&p, 50);
    dt_advance(c, 0.3);
    double u = 0;
    drive_get_drum_state(c, NULL, NULL, &u);
    char what[128];
    snprintf(what, sizeof what, "F = %g N running at 50 Hz: take-up travel (m)", F);
    EXPECT_ABS(u, travel_statics(&p, F), 3e-4, what);
    drive_energy e;
    drive_get_energy(c, &e);
    const double stored = e.kinetic_J + e.potential_J + e.elastic_J - e.stored_initial_J;
    const double res = e.electric_J + e.external_J - stored - e.motor_loss_J - e.gear_loss_J -
                       e.belt_damping_J - e.slip_J - e.effects_J - e.stop_J;
    printf("energy: electric %.6g J, stored %+.6g J, residual %.3g J\n", e.electric_J, stored, res);
    snprintf(what, sizeof what, "F = %g N running: energy residual / electric input", F);
    EXPECT_ABS(res / e.electric_J, 0, 3e-4, what);
    drive_ctx_free(&c);
}

static void beyond_travel(double F)
{
    drive_params p = dt_machine();
    p.takeup_force_N = F;
    char want[64];
    snprintf(want, sizeof want, "take-up travel %g m", travel_statics(&p, F));
    EXPECT_TRUE(travel_statics(&p, F) > p.takeup_travel_max_m, "F = 6000 N needs more travel");
    drive_ctx *c = NULL;
    int rc = drive_ctx_create(&p, &c);
    EXPECT_CODE(rc, DRIVE_OK, "create");
    if (!rc) {
        EXPECT_CODE(drive_ctx_init(c), DRIVE_E_INPUT, "F = 6000 N: init refuses");
        EXPECT_HAS(drive_ctx_errmsg(c), "take-up force 6000 N", "message names the force");
        EXPECT_HAS(drive_ctx_errmsg(c), want, "message names the travel");
    }
    drive_ctx_free(&c);
}

int main(void)
{
    const double F[] = {200, 2250, 4000, 5000};
    for (size_t k = 0; k < sizeof F / sizeof F[0]; k++) prestrain_at_rest(F[k]);
    transverse_frequency(5000);
    running(200);
    running(2250);
    running(5000);
    beyond_travel(6000);
    return check_summary();
}
