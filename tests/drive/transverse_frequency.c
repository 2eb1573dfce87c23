/* First transverse natural frequency of the up-leg span under tension T: (1/2L) sqrt(T/rho').
 * A side load shaped like the first mode (forces ~ sin(pi z/L) on the up-leg buckets) is switched
 * on at t = 0; the mid-span deflection then oscillates about its static value at the first
 * natural frequency (higher modes get little of a sine-shaped load). Period from the crossings of
 * the mean over ~8 periods. Verification settings, stated: no gravity (uniform tension F_A/2 on
 * the span) and no bucket mass (rho' is the belt's; with buckets rho_t = rho' + m_b/t_k). Tolerance
 * 2 %; the 24-point grid itself is off by (pi/25)^2/24 = 0.07 %. */
#include "drive_test.h"
#include "check.h"

int main(void)
{
    drive_params p = dt_machine();
    p.gravity_m_s2 = 0;
    p.bucket_mass_kg = 0;
    drive_ctx *c = dt_create(&p);
    double H = p.head_height_m;
    double F0[3] = {0, 0, 0}, M0[3] = {0, 0, 0};
    for (int k = 0; k < drive_get_n_buckets(c); k++) {
        double pos[3];
        drive_get_bucket_pose(c, k, pos, NULL, NULL, NULL);
        if (pos[0] < -0.1 && pos[2] > 0 && pos[2] < H) {
            double F[3] = {2.0 * sin(M_PI * pos[2] / H), 0, 0};
            drive_set_bucket_load(c, k, F, M0);
        }
    }
    (void)F0;
    drive_outputs o;
    drive_get_outputs(c, &o);
    double T = 0.5 * (o.tension_tight_N + o.tension_slack_N);
    int n = 1400; /* 5.6 periods */
    double dt = 1e-3, *w = malloc(n * sizeof *w), mean = 0;
    for (int k = 0; k < n; k++) {
        dt_advance(c, (k + 1) * dt);
        drive_get_deflection(c, 0, 0.5 * H, &w[k]);
        mean += w[k] / n;
    }
    double first = -1, last = -1;
    int cnt = 0;
    for (int k = 1; k < n; k++)
        if (w[k - 1] < mean && w[k] >= mean) {
            double tc = (k + (mean - w[k - 1]) / (w[k] - w[k - 1])) * dt;
            if (first < 0) first = tc;
            last = tc;
            cnt++;
        }
    EXPECT_TRUE(cnt >= 5, "several periods seen");
    double f_got = (cnt - 1) / (last - first);
    double f_want = 1 / (2 * H) * sqrt(T / p.belt_mass_kg_m);
    printf("span tension %g N, static mid-span deflection %g m\n", T, mean);
    EXPECT_REL(f_got, f_want, 0.02, "first transverse frequency Hz");
    free(w);
    drive_ctx_free(&c);
    return check_summary();
}
