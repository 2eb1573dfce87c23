/* dem/material.h: materials (elastic constants, density) and the interaction of each pair of
 * materials (restitution, friction, rolling resistance model). Values of the source book's
 * Tables 6.1/6.2 ship in models/data/materials.yaml. */
#ifndef ELEVSIM_DEM_MATERIAL_H
#define ELEVSIM_DEM_MATERIAL_H

#include <dem/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A material. Give E or G (the other is 0 and follows from nu: E = 2G(1+nu)). */
typedef struct {
    const char *name;      /* copied */
    double density_kg_m3;  /* > 0 */
    double E_Pa;           /* Young's modulus, or 0 */
    double G_Pa;           /* shear modulus, or 0 */
    double nu;             /* Poisson ratio, dimensionless, in (-1, 0.5) */
} dem_material;

/* Contact laws are types registered by name (dem/src/contact/law_list.h). A law may take up to
 * DEM_LAW_MAX_PARAMS parameters of its own, each with a key (the pair-YAML key, SI unit in
 * the name), a default and a range. */
#define DEM_LAW_MAX_PARAMS 4

typedef struct {
    const char *key;      /* e.g. "surface_energy_J_m2" */
    double def, min, max; /* default and closed range */
    const char *doc;
} dem_law_param;

typedef struct {
    const char *name, *summary, *reference;
    int n_params;
    const dem_law_param *params; /* n_params entries, in the order of dem_pair.law_param */
} dem_law_info;

/* The registered laws: k in [0, dem_contact_law_count()). */
int dem_contact_law_count(void);
/* Description of law k (DEM_E_INPUT if out of range). */
int dem_contact_law_get(int k, dem_law_info *out);
/* Description of the law called name; DEM_E_INPUT if no law has that name. */
int dem_contact_law_find(const char *name, dem_law_info *out);

/* Rolling resistance models (selected by name: "none", "cdt" = EDEM type A constant directional
 * torque, "epsd" = type C elastic-plastic spring-dashpot; Ai et al. 2011). */
typedef struct {
    double restitution;     /* e in (0, 1], dimensionless */
    double mu_s;            /* static (Coulomb) friction, >= 0 */
    double mu_r;            /* rolling friction, >= 0 */
    const char *rolling;    /* "none", "cdt" or "epsd"; NULL = "cdt" */
    double rolling_damping; /* EPSD viscous damping ratio eta_r (Ai et al. 2011), default 0.3 */
    const char *damping;    /* "exact" (default): normal damping solved so that the Hertz contact
                               restitutes exactly e; "tsuji": the closed form beta of EDEM */
    const char *law;        /* contact law by name; NULL = "hertz_mindlin" */
    double law_param[DEM_LAW_MAX_PARAMS]; /* the law's own parameters, in its order */
} dem_pair;

/* Defaults: e 0.5, mu_s 0.5, mu_r 0, rolling "cdt", eta_r 0.3, damping "exact", law
 * "hertz_mindlin". */
dem_pair dem_pair_default(void);

/* The library's own string for a rolling model's or a damping mode's name (a dem_pair may
 * borrow it beyond the life of the caller's string), or NULL when there is none by that name
 * (the rolling models are the registry of dem/src/rolling/; the damping modes exact, tsuji). */
const char *dem_rolling_model_name(const char *name);
const char *dem_damping_mode_name(const char *name);

/* Add a material; *id gets its index. DEM_E_INPUT names the bad field. */
int dem_material_add(dem_ctx *ctx, const dem_material *m, int *id);
/* Index of a material by name, or DEM_E_INPUT listing the known names. */
int dem_material_find(const dem_ctx *ctx, const char *name, int *id);
int dem_material_count(const dem_ctx *ctx);
int dem_material_get(const dem_ctx *ctx, int id, dem_material *out);
/* Interaction of materials a and b (symmetric). Every pair used must be set before init. */
int dem_pair_set(dem_ctx *ctx, int a, int b, const dem_pair *p);

/* The normal-damping ratio beta (< 0) that the chosen damping mode uses for restitution e:
 * "tsuji": beta = ln e / sqrt(ln^2 e + pi^2); "exact": solved numerically (see contact). */
int dem_damping_beta(const char *mode, double restitution, double *beta);

#ifdef __cplusplus
}
#endif
#endif
