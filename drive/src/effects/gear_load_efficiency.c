/* Load-dependent gear efficiency: the mesh loss grows faster than the transmitted torque
 * (friction coefficient rising with load and temperature): extra loss torque k A^2 / T_ref on top
 * of the declared constant efficiency, so eta(A) = eta - k A / T_ref (ISO/TR 14179-1, load-
 * dependent mesh loss, linearised). */
#include <drive/effect.h>

#include <math.h>

static void eval(const double *p, const drive_effect_state *s, drive_effect_out *o)
{
    double A = s->gear_torque_N_m;
    o->gear_loss_torque_N_m += p[0] * A * A / p[1];
}

const drive_effect_type drive_effect_gear_load_efficiency = {
    "gear_load_efficiency", "efficiency falling with load: eta(A) = eta - k A / T_ref",
    "ISO/TR 14179-1 (load-dependent mesh losses)", 2,
    {{"slope", 0.05, 0, 0.5, "efficiency drop per reference torque k (dimensionless)"},
     {"reference_torque_N_m", 1.31, 0.01, 1000, "reference input torque T_ref"}},
    eval, NULL, NULL};
