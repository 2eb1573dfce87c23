/* Inserter region "cylinder": a right circular cylinder given by the centre of one end disc,
 * an axis direction, a radius and a length; spheres are placed wholly inside it. Centres are
 * uniform in the shrunk cylinder (radius R - r, length L - 2r): radial position sqrt(u)(R - r)
 * so that the density per unit area is uniform. */
#include <math.h>
#include <stdio.h>

#include "insert_impl.h"

static int cyl_init(dem_region_geo *g, const dem_region *in, char *err, size_t len)
{
    double n = sqrt(dem_v3_dot(in->axis, in->axis));
    if (!isfinite(n) || n == 0.0) {
        snprintf(err, len, "cylinder: axis = (%g, %g, %g): need a finite non-zero vector",
                 in->axis[0], in->axis[1], in->axis[2]);
        return DEM_E_INPUT;
    }
    if (!(in->radius_m > 0) || !isfinite(in->radius_m) || !(in->length_m > 0) ||
        !isfinite(in->length_m)) {
        snprintf(err, len, "cylinder: radius_m = %g, length_m = %g: both must be > 0",
                 in->radius_m, in->length_m);
        return DEM_E_INPUT;
    }
    for (int a = 0; a < 3; a++)
        if (!isfinite(in->base_m[a])) {
            snprintf(err, len, "cylinder: base_m must be finite");
            return DEM_E_INPUT;
        }
    for (int a = 0; a < 3; a++) g->w[a] = in->axis[a] / n;
    /* u: any unit vector normal to w (cross with the axis least aligned with w) */
    double e[3] = {0, 0, 0};
    int k = fabs(g->w[0]) < fabs(g->w[1]) ? (fabs(g->w[0]) < fabs(g->w[2]) ? 0 : 2)
                                          : (fabs(g->w[1]) < fabs(g->w[2]) ? 1 : 2);
    e[k] = 1.0;
    double u[3] = {g->w[1] * e[2] - g->w[2] * e[1], g->w[2] * e[0] - g->w[0] * e[2],
                   g->w[0] * e[1] - g->w[1] * e[0]};
    double un = sqrt(dem_v3_dot(u, u));
    for (int a = 0; a < 3; a++) g->u[a] = u[a] / un;
    g->v[0] = g->w[1] * g->u[2] - g->w[2] * g->u[1];
    g->v[1] = g->w[2] * g->u[0] - g->w[0] * g->u[2];
    g->v[2] = g->w[0] * g->u[1] - g->w[1] * g->u[0];
    g->measure = M_PI * in->radius_m * in->radius_m * in->length_m;
    return DEM_OK;
}

static void cyl_bbox(const dem_region_geo *g, double lo[3], double hi[3])
{
    /* the end discs' extents: centre +- R sqrt(1 - w_a^2) per axis */
    for (int a = 0; a < 3; a++) {
        double c0 = g->in.base_m[a], c1 = c0 + g->in.length_m * g->w[a];
        double ext = g->in.radius_m * sqrt(fmax(0.0, 1.0 - g->w[a] * g->w[a]));
        lo[a] = fmin(c0, c1) - ext;
        hi[a] = fmax(c0, c1) + ext;
    }
}

static double cyl_max_radius(const dem_region_geo *g)
{
    return fmin(g->in.radius_m, 0.5 * g->in.length_m);
}

static void cyl_sample(const dem_region_geo *g, double r, gsl_rng *rng, double x[3])
{
    const double rho = sqrt(gsl_rng_uniform(rng)) * (g->in.radius_m - r);
    const double phi = 2.0 * M_PI * gsl_rng_uniform(rng);
    const double h = r + (g->in.length_m - 2.0 * r) * gsl_rng_uniform(rng);
    const double cu = rho * cos(phi), cv = rho * sin(phi);
    for (int a = 0; a < 3; a++) x[a] = g->in.base_m[a] + h * g->w[a] + cu * g->u[a] + cv * g->v[a];
}

/* Axial position t in [r, L - r] and distance from the axis <= R - r. */
static int cyl_contains(const dem_region_geo *g, const double x[3], double r)
{
    const double *b = g->in.base_m, *w = g->w;
    const double d[3] = {x[0] - b[0], x[1] - b[1], x[2] - b[2]};
    const double t = d[0] * w[0] + d[1] * w[1] + d[2] * w[2];
    if (t < r || t > g->in.length_m - r) return 0;
    const double p[3] = {d[0] - t * w[0], d[1] - t * w[1], d[2] - t * w[2]};
    return sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) <= g->in.radius_m - r;
}

const dem_region_type dem_region_cylinder = {
    .name = "cylinder",
    .summary = "cylinder (base_m, axis, radius_m, length_m); spheres wholly inside",
    .dim = 3,
    .init = cyl_init,
    .bbox = cyl_bbox,
    .max_radius = cyl_max_radius,
    .sample = cyl_sample,
    .contains = cyl_contains,
};
