/* Axial wave speed in a straight span: a step force on the up leg starts a front that reaches a
 * node 1.0 m higher after d / sqrt(EA/rho'). Arrival = first time that node's speed reaches half
 * the plateau F/(2 rho' c) (the middle of the front; a lumped lattice spreads it by
 * ~(l^2 d)^(1/3), about 1 % of d for l = 1 cm). Verification settings, stated: retardation 0 (a
 * damped front would be smeared over c tau = 0.8 m), no bucket mass and no gravity (so that rho'
 * is the belt's), 400 nodes. Tolerance 2 %. */
#include "drive_test.h"
#include "check.h"

int main(void)
{
    drive_params p = dt_machine();
    p.belt_retardation_s = 0;
    p.bucket_mass_kg = 0;
    p.gravity_m_s2 = 0;
    p.n_nodes = 400;
    p.max_step_s = 2e-6;
    p.rtol = 1e-6;
    p.atol_m = 1e-10;
    drive_ctx *c = dt_create(&p);
    double r = p.drum_radius_m, H = p.head_height_m, L = 2 * H + 2 * M_PI * r;
    double a3 = 1.5 * M_PI * r + H;
    /* load point: bucket 11 (on the up leg, z ~ 0.25 m) */
    int kb = 11;
    double pos[3];
    drive_get_bucket_pose(c, kb, pos, NULL, NULL, NULL);
    double d = 1.0, F = 50.0;
    /* the node 1.0 m above the load point */
    int obs = -1;
    for (int i = 0; i < p.n_nodes; i++) {
        double s;
        drive_get_node(c, i, &s, NULL);
        if (fabs(s - (a3 + pos[2] + d)) < 0.5 * L / p.n_nodes) obs = i;
    }
    EXPECT_TRUE(obs >= 0, "observation node found");
    double Fv[3] = {0, 0, F}, M0[3] = {0, 0, 0};
    drive_set_bucket_load(c, kb, Fv, M0);
    double c_want = sqrt(p.belt_EA_N / p.belt_mass_kg_m), half = 0.5 * F / (2 * p.belt_mass_kg_m * c_want);
    double t_prev = 0, v_prev = 0, t_arr = -1, dt = 5e-6;
    for (int k = 1; k <= 1200 && t_arr < 0; k++) {
        double t = k * dt, v;
        dt_advance(c, t);
        drive_get_node(c, obs, NULL, &v);
        if (v >= half) t_arr = t_prev + (half - v_prev) / (v - v_prev) * (t - t_prev);
        t_prev = t;
        v_prev = v;
    }
    EXPECT_TRUE(t_arr > 0, "front arrived");
    /* the observed node is d away from the bucket's attachment point to within half a node */
    double s_obs, s_b = a3 + pos[2];
    drive_get_node(c, obs, &s_obs, NULL);
    double c_got = (s_obs - s_b) / t_arr;
    EXPECT_REL(c_got, c_want, 0.02, "axial wave speed m/s");
    drive_ctx_free(&c);
    return check_summary();
}
