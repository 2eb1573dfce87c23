/* Air-spring (pneumatic) take-up: a gas volume V_0 at absolute pressure p_0 at the nominal
 * position pushes the carriage down through a piston or bellows of effective area A. Moving
 * the carriage by u (positive down) changes the volume to V = V_0 + A u; with a polytropic
 * change p V^n = p_0 V_0^n (n = 1 isothermal, n = 1.4 adiabatic air),
 *   F(u) = A [p_0 (V_0 / (V_0 + A u))^n - p_a]
 * with p_a the ambient pressure on the other side (x = -u is the stroke into the spring:
 * F = p_0 A (V_0/(V_0 - A x))^n - p_a A). The potential is V(u) = -int_0^u F du':
 *   n != 1: -[p_0 V_0^n ((V_0 + A u)^(1-n) - V_0^(1-n)) / (1 - n) - p_a A u]
 *   n  = 1: -[p_0 V_0 ln((V_0 + A u) / V_0) - p_a A u]
 * (the polytropic work of an ideal gas). The check requires gas left at the upper travel
 * limit, V_0 + A u_min > 0;
 * beyond it (inside the end stop) the volume is held at 1e-3 V_0 so that the force stays
 * finite while the stop pushes the carriage back. */
#include <drive/status.h>
#include <drive/takeup.h>

#include <math.h>
#include <stdio.h>

enum { P0, AREA, VOL, NPOLY, PAMB };

static double volume(const double *q, double u)
{
    return fmax(q[VOL] + q[AREA] * u, 1e-3 * q[VOL]);
}

static double force(const drive_params *p, double u)
{
    const double *q = p->takeup_par;
    return q[AREA] * (q[P0] * pow(q[VOL] / volume(q, u), q[NPOLY]) - q[PAMB]);
}

static double energy(const drive_params *p, double u)
{
    const double *q = p->takeup_par, V = volume(q, u), n = q[NPOLY];
    const double W = n == 1.0 ? q[P0] * q[VOL] * log(V / q[VOL])
                              : q[P0] * pow(q[VOL], n) * (pow(V, 1 - n) - pow(q[VOL], 1 - n)) /
                                    (1 - n);
    return -(W - q[PAMB] * q[AREA] * u);
}

static int check(const drive_params *p, char *err, size_t errlen)
{
    const double *q = p->takeup_par;
    if (q[VOL] + q[AREA] * p->takeup_travel_min_m > 0) return DRIVE_OK;
    snprintf(err, errlen, "air_spring: volume_m3 = %g + area_m2 = %g x travel_min_m = %g leaves no "
             "gas at the upper travel limit", q[VOL], q[AREA], p->takeup_travel_min_m);
    return DRIVE_E_INPUT;
}

#define PAR(k) offsetof(drive_params, takeup_par) + (k) * sizeof(double)
const drive_takeup_type drive_takeup_air_spring = {
    "air_spring", "gas spring: F = A (p0 (V0 / (V0 + A u))^n - p_a), polytropic",
    "polytropic gas spring, p V^n = const", 5,
    {{"pressure_Pa", "takeup_pressure_Pa", PAR(P0), 0, 1e8, 1, 0,
      "absolute gas pressure at the nominal position"},
     {"area_m2", "takeup_area_m2", PAR(AREA), 1e-6, 10, 1, 0, "effective piston area"},
     {"volume_m3", "takeup_volume_m3", PAR(VOL), 1e-9, 100, 1, 0,
      "gas volume at the nominal position"},
     {"polytropic_index", "takeup_polytropic_index", PAR(NPOLY), 1, 1.67, 0, 1.4,
      "n of p V^n = const: 1 isothermal, 1.4 adiabatic air"},
     {"ambient_pressure_Pa", "takeup_ambient_pressure_Pa", PAR(PAMB), 0, 1e6, 0, 101325,
      "pressure on the outside of the piston"}},
    check, force, energy};
