/* Screw take-up with a spring: the screw sets the preload F_0 at the nominal position and the
 * spring of stiffness k relaxes as the carriage moves down, F = F_0 - k u (u positive down),
 * V = -(F_0 u - k u^2 / 2). */
#include <drive/takeup.h>

static double force(const drive_params *p, double u)
{
    return p->takeup_preload_N - p->takeup_stiffness_N_m * u;
}

static double energy(const drive_params *p, double u)
{
    return -(p->takeup_preload_N * u - 0.5 * p->takeup_stiffness_N_m * u * u);
}

const drive_takeup_type drive_takeup_spring = {
    "spring", "screw take-up with a spring: F = preload - stiffness * travel",
    "Hooke's law of a linear spring", 2,
    {{"stiffness_N_m", "takeup_stiffness_N_m", offsetof(drive_params, takeup_stiffness_N_m), 0,
      1e12, 1, 0, "spring stiffness"},
     {"preload_N", "takeup_preload_N", offsetof(drive_params, takeup_preload_N), 0, 1e9, 1, 0,
      "force at the nominal position"}},
    NULL, force, energy};
