/* No rolling resistance: only the tangential force's torque turns the spheres (a pair with
 * mu_r = 0 has this model whatever it names). */
#include "rolling.h"

const dem_rolling_model dem_rolling_none = {
    "none", "no rolling resistance", "-", 0, 0, NULL, NULL};
