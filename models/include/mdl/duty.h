/* mdl/duty.h: what an elevator carries. The bulk materials library (bulk-materials.yaml in
 * the data directory, mdl/data.h), the duty given as a capacity (t/h) turned into the buckets'
 * filling factor, and the belt speed a drive gives at a converter frequency. */
#ifndef ELEVSIM_MDL_DUTY_H
#define ELEVSIM_MDL_DUTY_H

#include <drive/load.h>
#include <drive/params.h>
#include <mdl/cfg.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A bulk material of the library (docs/case-format.md, "Bulk materials"). */
typedef struct {
    char name[64];
    double bulk_density_kg_m3;     /* loose, as it lies in a bucket */
    double particle_density_kg_m3; /* of one grain (a DEM model's particle density) */
    double repose_angle_deg;
    double wall_friction_steel;    /* Coulomb coefficient on steel */
    int abrasive;
} mdl_bulk_material;

/* Look up `name` in the library file at path (NULL: the shipped bulk-materials.yaml in the
 * data directory, mdl/data.h: ELEVSIM_DATA, share/elevsim or models/data). MDL_E_INPUT names
 * the file and lists the known materials. */
int mdl_bulk_material_find(mdl_ctx *ctx, const char *path, const char *name,
                           mdl_bulk_material *out);

/* The filling factor that carries mass_rate_t_h at belt speed v_m_s with buckets of volume
 * bucket_volume_m3 (to the rim) at pitch pitch_m and bulk density rho: k = Q / (3.6 V_k rho
 * v / t_k). A capacity above what full buckets carry (k > 1) is refused: MDL_E_INPUT, the
 * message starting with `where` (file:line of the key) and giving the largest capacity at that
 * speed. */
int mdl_duty_filling_factor(mdl_ctx *ctx, const char *where, double mass_rate_t_h,
                            double bucket_volume_m3, double pitch_m, double bulk_density_kg_m3,
                            double v_m_s, double *filling_factor);

/* The capacity [t/h] of buckets filled to k at belt speed v (the inverse of the above). */
double mdl_duty_capacity_t_h(double filling_factor, double bucket_volume_m3, double pitch_m,
                             double bulk_density_kg_m3, double v_m_s);

/* Belt speed at converter frequency f of drive P: the head drum's pitch speed at the motor's
 * synchronous speed less its rated slip (rated_slip: 1 - rated speed / synchronous speed at
 * the rated frequency; 0 when unknown). */
double mdl_duty_belt_speed(const drive_params *P, double f_Hz, double rated_slip);

/* What mdl_duty_read_load worked out, for the report. */
typedef struct {
    int from_capacity;        /* 1: the filling factor follows from mass_rate_t_h */
    double mass_rate_t_h;     /* the duty (from_capacity), else what the filling factor carries */
    double max_t_h;           /* full buckets at that speed */
    double belt_speed_m_s;    /* the speed the capacity is reckoned at */
    double pitch_m;
    char material[64];        /* the library material named, "" if none */
} mdl_duty_info;

/* Read a `load:` section (docs/machine-format.md, "Drive cases") for the machine at
 * machine_path (drive train P) running at belt speed v_m_s: the filling factor, or the capacity
 * mass_rate_t_h; the bucket volume (default: the machine's parametric bucket to the rim); the
 * bulk density, or a library `material:`; the feed height (default: the machine's deflection
 * probe), drop height and chute angle. Errors name file, line and key. */
int mdl_duty_read_load(mdl_ctx *ctx, mdl_node *load, const char *machine_path,
                       const drive_params *P, double v_m_s, drive_analytic_load *out,
                       mdl_duty_info *info);

/* The machine's rated slip from its nameplate (0 when the plate gives no speed). */
double mdl_duty_rated_slip(mdl_ctx *ctx, const char *machine_path);

#ifdef __cplusplus
}
#endif
#endif
