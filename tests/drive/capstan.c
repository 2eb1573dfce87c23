/* Slip on the drive drum: the motor runs at 50 Hz while a brake on an up-leg bucket (a force
 * against the running direction, F = F0 + C v, applied every 0.5 ms) holds the belt back harder
 * than friction can drive it. The belt then slides on the whole head wrap and the tangent
 * tensions obey Euler-Eytelwein, T1/T2 = exp(mu theta), theta = pi. Nothing in the model imposes
 * this: it emerges from the per-node Coulomb friction with normal force T dtheta. Verification
 * setting, stated: no gravity (the capstan law is for a weightless belt; the belt's weight on
 * the wrap would shift the ratio by ~1 %). T1 and T2 are read on the free legs two node lengths
 * off the tangent points (without gravity the leg tension is uniform): a node touching the wrap
 * already takes its share of friction, so the tension right at the tangent point is ~0.5 % past
 * the contact's start. Tolerance 2 %. */
#include "drive_test.h"
#include "check.h"

int main(void)
{
    drive_params p = dt_machine();
    p.gravity_m_s2 = 0;
    drive_ctx *c = NULL;
    drive_ctx_create(&p, &c);
    drive_set_initial_speed(c, 0.98);
    if (drive_ctx_init(c)) return printf("%s\n", drive_ctx_errmsg(c)), 1;
    double ts[1] = {0}, fs[1] = {50};
    drive_set_schedule(c, 1, ts, fs);
    int kb = 13; /* on the up leg */
    int n = p.n_nodes;
    double *S = malloc(n * sizeof *S), *T = malloc(n * sizeof *T);
    double r = p.drum_radius_m, H = p.head_height_m, a1 = 0.5 * M_PI * r, a4 = 1.5 * M_PI * r + 2 * H;
    double l = (2 * H + 2 * M_PI * r) / n;
    double F0 = 100, C = 200, M0[3] = {0, 0, 0}, dt = 5e-4;
    double ratio = 0, slip = 0, vb = 0;
    int nav = 0;
    for (int k = 1; k <= 3000; k++) {
        double vel[3];
        drive_get_bucket_pose(c, kb, NULL, NULL, vel, NULL);
        double F[3] = {0, 0, -(F0 + C * vel[2])}; /* up leg: running direction +z */
        drive_set_bucket_load(c, kb, F, M0);
        dt_advance(c, k * dt);
        if (k > 2000) {
            drive_outputs o;
            drive_get_outputs(c, &o);
            drive_get_tension(c, S, T, &n);
            double T1 = 0, T2 = 0, d1 = 1e9, d2 = 1e9;
            for (int i = 0; i < n; i++) {
                double sm = S[i] + 0.5 * l; /* element midpoint */
                if (fabs(sm - (a4 - 2 * l)) < d1) d1 = fabs(sm - (a4 - 2 * l)), T1 = T[i];
                if (fabs(sm - (a1 + 2 * l)) < d2) d2 = fabs(sm - (a1 + 2 * l)), T2 = T[i];
            }
            ratio += T1 / T2;
            slip += o.head_slip_m_s;
            vb += o.belt_speed_m_s;
            nav++;
        }
    }
    ratio /= nav;
    slip /= nav;
    vb /= nav;
    printf("belt speed %g m/s, mean slip on the head wrap %g m/s\n", vb, slip);
    EXPECT_TRUE(fabs(slip) > 50 * p.slip_velocity_m_s, "belt slides on the head drum");
    EXPECT_REL(ratio, exp(p.belt_drum_friction * M_PI), 0.02, "T1/T2 at slip vs exp(mu theta)");
    free(S);
    free(T);
    drive_ctx_free(&c);
    return check_summary();
}
