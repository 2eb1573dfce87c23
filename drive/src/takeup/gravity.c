/* Gravity take-up: a counterweight hangs on the boot drum carriage, so the force on the axle is
 * constant over the travel, F = F_0, and its potential is V = -F_0 u (u positive down). */
#include <drive/takeup.h>

static double force(const drive_params *p, double u)
{
    (void)u;
    return p->takeup_force_N;
}

static double energy(const drive_params *p, double u) { return -(p->takeup_force_N * u); }

const drive_takeup_type drive_takeup_gravity = {
    "gravity", "constant force of a counterweight on the boot drum carriage",
    "statics of a hanging weight", 1,
    {{"force_N", "takeup_force_N", offsetof(drive_params, takeup_force_N), 0, 1e9, 1, 0,
      "total downward force on the axle"}},
    NULL, force, energy};
