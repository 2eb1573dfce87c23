/* Time step: the Rayleigh critical step and the Hertz contact duration.
 *
 * Rayleigh step (Gelnar & Zegzulka 2019, eq 2.14; Li et al. 2005):
 *   T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
 * the time a Rayleigh surface wave needs to cross a particle. EDEM users run at 20-40 % of it.
 * Hertz contact duration of two spheres meeting at speed v (Johnson 1985, eq 11.24):
 *   t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5)
 * A step must resolve the contact: init refuses fewer than 10 steps per t_c at the largest
 * expected impact speed, and any fraction of T_R above 1. */
#include <math.h>
#include <string.h>

#include "contact/law.h"
#include "dem_impl.h"
#include "insert/insert_query.h"

double dem_rayleigh_dt(double R, double rho, double G, double nu)
{
    return M_PI * R * sqrt(rho / G) / (0.1631 * nu + 0.8766);
}

double dem_hertz_contact_time(double m_star, double R_star, double E_star, double v)
{
    return 2.87 * pow(m_star * m_star / (R_star * E_star * E_star * v), 0.2);
}

/* Materials particles can have: those of the particles present and of the inserters. A
 * material only parts use (steel walls) never forms a particle: its Rayleigh step and its self
 * pair do not limit dt. With no particle and no inserter yet, every material counts. */
int dem_particle_materials(const dem_ctx *ctx, unsigned char used[DEM_MAX_MATERIALS])
{
    memset(used, 0, DEM_MAX_MATERIALS);
    for (size_t i = 0; i < ctx->p.n; i++) used[ctx->p.mat[i]] = 1;
    dem_inserts_materials(ctx, used);
    int any = 0;
    for (int a = 0; a < ctx->nmat; a++) any |= used[a];
    if (!any) memset(used, 1, DEM_MAX_MATERIALS);
    return any;
}

/* The largest reach beyond touching of the laws of the pairs particles can form, at the
 * largest radius (R* <= r_max; every reach here grows with R*). The pair loop and the
 * neighbour list widen their cut-off by it. */
static double contact_reach(const dem_ctx *ctx, const unsigned char *used, double rmax)
{
    double reach = 0.0;
    for (int a = 0; a < ctx->nmat; a++)
        for (int b = 0; b < ctx->nmat; b++) {
            const dem_pair_rec *pp = &ctx->pair[a * DEM_MAX_MATERIALS + b];
            const dem_contact_law *l = dem_pair_law(pp);
            if (!used[a] || !used[b] || !pp->set || !l->reach) continue;
            dem_contact_coef c;
            l->coef(pp, &c);
            const double q = l->reach(&c, rmax);
            if (q > reach) reach = q;
        }
    return reach;
}

int dem_timestep_check(dem_ctx *ctx)
{
    double rmin, rmax;
    dem_radius_range(ctx, &rmin, &rmax);
    if (!isfinite(rmin) || rmin <= 0)
        return DEM_FAIL(ctx, DEM_E_INPUT, "no particle and no inserter: the time step needs the "
                        "smallest radius (set radius_range_m)");
    unsigned char used[DEM_MAX_MATERIALS];
    dem_particle_materials(ctx, used);
    /* smallest Rayleigh step over the particle materials, at the smallest radius */
    double tr = INFINITY;
    int worst = 0;
    for (int a = 0; a < ctx->nmat; a++) {
        if (!used[a]) continue;
        double t = dem_rayleigh_dt(rmin, ctx->mat[a].rho, ctx->mat[a].G, ctx->mat[a].nu);
        if (t < tr) {
            tr = t;
            worst = a;
        }
    }
    ctx->t_rayleigh = tr;
    double dt = ctx->dt_user > 0 ? ctx->dt_user : ctx->dt_fraction * tr;
    if (dt > tr)
        return DEM_FAIL(ctx, DEM_E_UNSTABLE,
                        "dt_s = %g is %.2f x the Rayleigh step T_R = %g s (material '%s', "
                        "radius %g m): fraction > 1 is unstable", dt, dt / tr, tr,
                        ctx->mat[worst].name, rmin);
    /* shortest Hertz contact of the smallest particle of material a: against a particle of
     * material b (m* = m_a m_b/(m_a+m_b), R* = r/2) if b forms particles, and against a rigid
     * part of material b (m* = m_a, R* = r) */
    const double vol = 4.0 / 3.0 * M_PI * rmin * rmin * rmin;
    for (int a = 0; a < ctx->nmat; a++) {
        if (!used[a]) continue;
        for (int b = 0; b < ctx->nmat; b++) {
            const dem_pair_rec *pp = dem_pair_of(ctx, a, b);
            double ma = ctx->mat[a].rho * vol, mb = ctx->mat[b].rho * vol;
            double mstar[2] = {ma, ma * mb / (ma + mb)}, rstar[2] = {rmin, 0.5 * rmin};
            for (int k = 0; k < (used[b] ? 2 : 1); k++) {
                double tc = dem_pair_law(pp)->contact_time(pp, mstar[k], rstar[k],
                                                           ctx->v_impact_max);
                if (tc < 10.0 * dt)
                    return DEM_FAIL(ctx, DEM_E_UNSTABLE,
                                    "dt_s = %g gives %.1f steps per Hertz contact (t_c = %g s, "
                                    "%s %s %s, radius %g m, impact %g m/s): need >= 10",
                                    dt, tc / dt, tc, ctx->mat[a].name,
                                    k ? "sphere on sphere of" : "sphere on part of",
                                    ctx->mat[b].name, rmin, ctx->v_impact_max);
            }
        }
    }
    ctx->dt = dt;
    ctx->skin = ctx->skin_user > 0 ? ctx->skin_user : 0.4 * rmin;
    ctx->contact_reach = contact_reach(ctx, used, rmax);
    return DEM_OK;
}
