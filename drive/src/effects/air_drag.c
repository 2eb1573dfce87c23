/* Air (ventilation) drag on the buckets: F = -1/2 rho C_d A v|v| on each bucket, along the belt
 * (quadratic drag of a bluff body, Hoerner, Fluid-Dynamic Drag, 1965, ch. 3). A is the
 * parameter when given (> 0), else the machine's bucket face (drive_params); the drive refuses
 * the effect when neither is known. */
#include <drive/effect.h>

#include <math.h>
#include <stdio.h>

static void eval(const double *p, const drive_effect_state *s, drive_effect_out *o)
{
    double v = s->bucket_speed_m_s;
    double A = p[2] > 0 ? p[2] : s->bucket_frontal_area_m2;
    o->bucket_force_N -= 0.5 * p[0] * p[1] * A * v * fabs(v);
}

static int check(const double *p, const drive_params *P, char *why, size_t n)
{
    if (p[2] > 0 || P->bucket_frontal_area_m2 > 0) return 0;
    snprintf(why, n, "no frontal area: give frontal_area_m2 (the machine's bucket shape gives "
                     "none, as for an STL bucket)");
    return 1;
}

const drive_effect_type drive_effect_air_drag = {
    "air_drag", "quadratic air drag on each bucket along the belt",
    "Hoerner, Fluid-Dynamic Drag (1965), ch. 3", 3,
    {{"air_density_kg_m3", 1.2, 0, 10, "air density"},
     {"drag_coefficient", 1.2, 0, 5, "C_d of a bucket (open box, dimensionless)"},
     {"frontal_area_m2", 0, 0, 1, "bucket frontal area (0: the machine's bucket face)"}},
    eval, NULL, check};
