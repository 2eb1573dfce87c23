/* The bulk materials library and the duty as a capacity (mdl/duty.h). */
#include <mdl/duty.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mdl/bucket.h>
#include <mdl/cfg.h>
#include <mdl/data.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>
#include <mdl/motor.h>

int mdl_bulk_material_find(mdl_ctx *ctx, const char *path, const char *name,
                           mdl_bulk_material *out)
{
    char def[4096];
    if (!path) {
        snprintf(def, sizeof def, "%s/bulk-materials.yaml", mdl_data_dir());
        path = def;
    }
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(ctx, path, &cfg);
    if (rc) return rc;
    mdl_node *ms = mdl_node_child(mdl_cfg_root(cfg), "materials");
    mdl_node *e = ms ? mdl_node_child(ms, name) : NULL;
    if (!e) {
        char known[512];
        mdl_node_keys(ms, known, sizeof known);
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

double mdl_duty_rated_slip(mdl_ctx *ctx, const char *machine_path)
{
    mdl_cfg *cfg = NULL;
    if (mdl_cfg_open(ctx, machine_path, &cfg)) return 0;
    mdl_nameplate np;
    int declared = 1;
    double s = 0;
    if (!mdl_machine_read_nameplate(ctx, mdl_cfg_root(cfg), &np, &declared) &&
        np.rated_speed_rpm > 0)
        s = mdl_nameplate_slip(&np);
    mdl_cfg_close(&cfg);
    return s > 0 && s < 1 ? s : 0;
}

int mdl_duty_read_load(mdl_ctx *m, mdl_node *ld, const char *mpath, const drive_params *P,
                       double v, drive_analytic_load *l, mdl_duty_info *info)
{
    char wb[512];
    int rc, df = 0;
    memset(info, 0, sizeof *info);
    memset(l, 0, sizeof *l);
    info->belt_speed_m_s = v;
    info->pitch_m = P->n_buckets > 0 ? P->belt_length_m / P->n_buckets : 0;
    /* the bucket: given, or the machine's parametric bucket to its rim */
    double Vk = MDL_REQUIRED;
    mdl_cfg *mc = NULL;
    mdl_bucket b;
    int shaped = 0;
    if (!(rc = mdl_cfg_open(m, mpath, &mc))) {
        mdl_node *bk = mdl_node_child(mdl_cfg_root(mc), "buckets");
        shaped = bk && mdl_node_child(bk, "shape");
        mdl_cfg_close(&mc);
        if (shaped && (rc = mdl_bucket_of_machine(m, mpath, &b))) return rc;
        if (shaped && !mdl_node_child(ld, "bucket_volume_m3") &&
            (rc = mdl_bucket_volumes(m, &b, NULL, &Vk)))
            return rc;
    }
    /* the material: given, or from the library */
    double rho = MDL_REQUIRED;
    const char *mat = "";
    if ((rc = mdl_node_get_string(m, ld, "material", "", &mat))) return rc;
    if (mat[0]) {
        mdl_bulk_material bm;
        if ((rc = mdl_bulk_material_find(m, NULL, mat, &bm))) {
            char msg[1024];
            snprintf(msg, sizeof msg, "%s", mdl_ctx_errmsg(m));
            return MDL_FAIL(m, rc, "%s: load.material: %s",
                            mdl_node_where(mdl_node_child(ld, "material"), wb, sizeof wb), msg);
        }
        rho = bm.bulk_density_kg_m3;
        snprintf(info->material, sizeof info->material, "%s", mat);
    }
    if ((rc = mdl_node_get_double(m, ld, "bucket_volume_m3", Vk, 1e-9, 10,
                                  &l->bucket_volume_m3)) ||
        (rc = mdl_node_get_double(m, ld, "bulk_density_kg_m3", rho, 1, 2e4,
                                  &l->bulk_density_kg_m3)) ||
        /* the feed inlet: where the machine's deflection probe is, unless given */
        (rc = mdl_node_get_double(m, ld, "feed_height_m",
                                  isnan(P->deflection_probe_z_m) ? MDL_REQUIRED
                                                                 : P->deflection_probe_z_m,
                                  0, 1e3, &l->feed_height_m)) ||
        (rc = mdl_node_get_double(m, ld, "drop_height_m", 0.1, 0, 100, &l->drop_height_m)) ||
        (rc = mdl_node_get_double(m, ld, "chute_angle_deg", 45, 0, 90, &l->chute_angle_deg)) ||
        (rc = mdl_node_get_bool(m, ld, "direct_flow", 0, &df)))
        return rc;
    l->direct_flow = df;
    mdl_node *q = mdl_node_child(ld, "mass_rate_t_h"), *k = mdl_node_child(ld, "filling_factor");
    if (q && k)
        return MDL_FAIL(m, MDL_E_INPUT, "%s: load: mass_rate_t_h and filling_factor both given "
                        "(give one: the capacity sets the filling factor)",
                        mdl_node_where(q, wb, sizeof wb));
    info->max_t_h = mdl_duty_capacity_t_h(1, l->bucket_volume_m3, info->pitch_m,
                                          l->bulk_density_kg_m3, v);
    if (q) {
        if ((rc = mdl_node_get_double(m, ld, "mass_rate_t_h", MDL_REQUIRED, 0, 1e5,
                                      &info->mass_rate_t_h)) ||
            (rc = mdl_duty_filling_factor(m, mdl_node_where(q, wb, sizeof wb),
                                          info->mass_rate_t_h, l->bucket_volume_m3,
                                          info->pitch_m, l->bulk_density_kg_m3, v,
                                          &l->filling_factor)))
            return rc;
        info->from_capacity = 1;
    } else {
        if ((rc = mdl_node_get_double(m, ld, "filling_factor", MDL_REQUIRED, 0, 1.5,
                                      &l->filling_factor)))
            return rc;
        info->mass_rate_t_h = mdl_duty_capacity_t_h(l->filling_factor, l->bucket_volume_m3,
                                                    info->pitch_m, l->bulk_density_kg_m3, v);
    }
    /* the content's lever arm on the belt: given, else the machine's parametric bucket filled
     * to k_phi (a bucket without a shape: 0, no moment) */
    if ((rc = mdl_node_get_double(m, ld, "content_offset_m",
                                  shaped ? mdl_bucket_content_offset(&b, l->filling_factor) : 0,
                                  -10, 10, &l->content_offset_m)))
        return rc;
    return mdl_node_check_known(m, ld, "load");
}
