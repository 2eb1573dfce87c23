/* Gearbox no-load (churning and seal) loss: a speed-dependent loss torque on the input shaft,
 * T_0 + k w (load-independent losses, ISO/TR 14179-1 splits gear losses into load-dependent mesh
 * losses and load-independent churning, windage and seal losses). */
#include <drive/effect.h>

#include <math.h>

static void eval(const double *p, const drive_effect_state *s, drive_effect_out *o)
{
    o->gear_loss_torque_N_m += p[0] + p[1] * fabs(s->motor_speed_rad_s);
}

const drive_effect_type drive_effect_gear_churning = {
    "gear_churning", "gearbox no-load loss torque T_0 + k w, motor side",
    "ISO/TR 14179-1 (load-independent gear losses)", 2,
    {{"torque_N_m", 0.02, 0, 10, "constant no-load loss torque T_0"},
     {"viscous_N_m_s", 1e-4, 0, 1, "speed-proportional loss k"}},
    eval, NULL, NULL};
