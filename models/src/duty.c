/* The bulk materials library and the duty as a capacity (mdl/duty.h). */
#include <mdl/duty.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mdl/cfg.h>

int mdl_bulk_material_find(mdl_ctx *ctx, const char *path, const char *name,
                           mdl_bulk_material *out)
{
    char def[4096];
    if (!path) {
        snprintf(def, sizeof def, "%s/bulk-materials.yaml", ELEVSIM_MODELS_DIR);
        path = def;
    }
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(ctx, path, &cfg);
    if (rc) return rc;
    mdl_node *ms = mdl_node_child(mdl_cfg_root(cfg), "materials");
    mdl_node *e = ms ? mdl_node_child(ms, name) : NULL;
    if (!e) {
        char known[512] = "";
        for (size_t i = 0; ms && i < mdl_node_len(ms); i++) {
            const char *k;
            mdl_node_at(ms, i, &k);
            snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", i ? ", " : "",
                     k);
        }
        mdl_cfg_close(&cfg);
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: no bulk material '%s' (known: %s)", path, name,
                        known);
    }
    memset(out, 0, sizeof *out);
    snprintf(out->name, sizeof out->name, "%s", name);
    rc = mdl_node_get_double(ctx, e, "bulk_density_kg_m3", MDL_REQUIRED, 1, 2e4,
                             &out->bulk_density_kg_m3);
    if (!rc) rc = mdl_node_get_double(ctx, e, "particle_density_kg_m3", MDL_REQUIRED, 1, 3e4,
                                      &out->particle_density_kg_m3);
    if (!rc) rc = mdl_node_get_double(ctx, e, "repose_angle_deg", MDL_REQUIRED, 0, 90,
                                      &out->repose_angle_deg);
    if (!rc) rc = mdl_node_get_double(ctx, e, "wall_friction_steel", MDL_REQUIRED, 0, 5,
                                      &out->wall_friction_steel);
    if (!rc) rc = mdl_node_get_bool(ctx, e, "abrasive", 0, &out->abrasive);
    if (!rc) rc = mdl_node_check_known(ctx, e, name);
    mdl_cfg_close(&cfg);
    return rc;
}

double mdl_duty_capacity_t_h(double k, double Vk, double pitch, double rho, double v)
{
    return 3.6 * k * Vk * rho * v / pitch;
}

int mdl_duty_filling_factor(mdl_ctx *ctx, const char *where, double Q, double Vk, double pitch,
                            double rho, double v, double *k)
{
    if (!(Vk > 0) || !(pitch > 0) || !(rho > 0) || !(v > 0))
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: mass_rate_t_h = %g: needs a bucket volume, pitch, "
                        "bulk density and belt speed > 0 (%g m3, %g m, %g kg/m3, %g m/s)",
                        where, Q, Vk, pitch, rho, v);
    if (!(Q >= 0) || !isfinite(Q))
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: mass_rate_t_h = %g: must be >= 0", where, Q);
    const double full = mdl_duty_capacity_t_h(1, Vk, pitch, rho, v);
    if (Q > full)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: mass_rate_t_h = %g: more than the buckets carry "
                        "at %.3g m/s: at most %.4g t/h (full buckets of %.4g L every %.4g m, "
                        "bulk density %g kg/m3; the filling factor would be %.3g)", where, Q, v,
                        full, 1e3 * Vk, pitch, rho, Q / full);
    *k = Q / full;
    return MDL_OK;
}

double mdl_duty_belt_speed(const drive_params *P, double f, double rated_slip)
{
    const double w_sync = 2 * M_PI * f / (0.5 * P->motor_poles);
    return w_sync * (1 - rated_slip) / P->gear_ratio * P->drum_radius_m;
}
