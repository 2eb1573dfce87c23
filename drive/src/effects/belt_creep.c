/* Belt creep: elastic creep of the belt over a drum makes the belt slip by a small speed even
 * below the Coulomb limit (Reynolds 1874; Johnson, Contact Mechanics, 1985, sec. 8.5). Modelled by
 * widening the friction regularisation: the stick-slip transition velocity is multiplied by a
 * factor, so the creep speed grows in proportion to the transmitted force. */
#include <drive/effect.h>

static void eval(const double *p, const drive_effect_state *s, drive_effect_out *o)
{
    (void)s;
    o->slip_velocity_factor *= p[0];
}

const drive_effect_type drive_effect_belt_creep = {
    "belt_creep", "creep below the slip limit: friction regularisation speed x factor",
    "Johnson, Contact Mechanics (1985), sec. 8.5 (belt creep)", 1,
    {{"factor", 10, 1, 1000, "multiplier of slip_velocity_m_s (dimensionless)"}},
    eval, NULL, NULL};
