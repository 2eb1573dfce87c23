/* Bearing friction on both drum axles: Coulomb torque proportional to the bearing load plus a
 * viscous part, T = -(mu_b d/2 F + c w) sign(w) (the SKF simplified friction model: M = mu P d/2,
 * SKF rolling bearings catalogue, "Friction"; viscous term for seal/grease drag). Smoothed sign
 * (tanh over 0.01 rad/s) so the integrator sees a continuous right-hand side. */
#include <drive/effect.h>

#include <math.h>

static void eval(const double *p, const drive_effect_state *s, drive_effect_out *o)
{
    double mu = p[0], d = p[1], c = p[2];
    o->head_torque_N_m -= (mu * 0.5 * d * fabs(s->head_bearing_load_N) * tanh(s->head_speed_rad_s / 0.01) +
                           c * s->head_speed_rad_s);
    o->boot_torque_N_m -= (mu * 0.5 * d * fabs(s->boot_bearing_load_N) * tanh(s->boot_speed_rad_s / 0.01) +
                           c * s->boot_speed_rad_s);
}

const drive_effect_type drive_effect_bearing_friction = {
    "bearing_friction", "drum bearings: Coulomb torque prop. to bearing load + viscous",
    "SKF rolling bearings catalogue, friction: M = mu P d/2", 3,
    {{"friction_coefficient", 0.0015, 0, 0.1, "bearing friction coefficient mu_b (dimensionless)"},
     {"bore_diameter_m", 0.025, 0.001, 1, "bearing bore diameter d"},
     {"viscous_N_m_s", 0.0, 0, 10, "viscous drag per drum c"}},
    eval, NULL, NULL};
