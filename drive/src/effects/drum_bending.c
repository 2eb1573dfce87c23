/* Belt bending/hysteresis loss at the drums: the belt is bent on and off each drum; its
 * hysteresis costs a resisting force per drum proportional to the tension sum and a per-drum
 * constant, F = c_T (T_in + T_out) + F_0, as a torque -F r on the drum of pitch radius r (the
 * form of the DIN 22101 / ISO 5048 secondary resistance for belt bending at pulleys,
 * simplified). The lever arm is the machine's drum radius, from the drive's own parameters. */
#include <drive/effect.h>

#include <math.h>

static void eval(const double *p, const drive_effect_state *s, drive_effect_out *o)
{
    double cT = p[0], F0 = p[1], r = s->drum_radius_m;
    double sh = tanh(s->head_speed_rad_s / 0.01), sb = tanh(s->boot_speed_rad_s / 0.01);
    o->head_torque_N_m -= (cT * s->head_tension_sum_N + F0) * r * sh;
    o->boot_torque_N_m -= (cT * s->boot_tension_sum_N + F0) * r * sb;
}

const drive_effect_type drive_effect_drum_bending = {
    "drum_bending", "belt bending hysteresis at each drum: force c_T (T_in + T_out) + F_0",
    "DIN 22101 / ISO 5048 pulley bending resistance (simplified)", 2,
    {{"tension_coefficient", 0.002, 0, 0.2, "resisting force per tension sum (dimensionless)"},
     {"constant_force_N", 0.0, 0, 100, "resisting force per drum at zero tension"}},
    eval, NULL, NULL};
