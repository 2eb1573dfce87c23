/* rolling.h: the rolling-resistance type. A model is a const table, one file per model
 * (dem/src/rolling/<name>.c), listed once in rolling_list.h; material.c selects it by name for
 * each material pair (dem_pair.rolling) and the contact laws call it through this table.
 *
 * A model turns the relative rotation of a contact into a torque that resists it. It sees the
 * contact's geometry (dem_cgeom: the relative angular velocity wrel, the radii Ri, Rj, R*, the
 * rolling inertia I_roll), the load L that the resistance scales with (the normal force for
 * Hertz-Mindlin, the adhesion-shifted load for JKR) and the contact radius a (sqrt(R* delta)
 * for Hertz; the normal stiffness is S_n = kn a).
 * force.c's SSE2 kernel carries a copy of the cdt model (hertz_mindlin.h's lanes); a pair with
 * any other model is evaluated by the scalar path. */
#ifndef ELEVSIM_DEM_ROLLING_H
#define ELEVSIM_DEM_ROLLING_H

#include "contact/law.h"

typedef struct dem_rolling_model {
    const char *name, *summary, *reference;
    int history; /* keeps state in the contact's DEM_H_MR slots (a law using them cannot take it) */
    int inertia; /* reads dem_cgeom.I_roll (the callers compute it only then) */
    /* Add the torque of contact g of radius a [m] carrying load L [N] to Ti, Tj over a step
     * dt, updating the history h (DEM_HIST doubles); returns the power it dissipates [W],
     * >= 0. NULL: the model exerts no torque ("none"). */
    double (*torque)(const dem_hm_coef *c, const dem_cgeom *g, double a, double L, double *h,
                     double dt, double Ti[3], double Tj[3]);
    /* Elastic energy it stores [J] in a contact of radius a. NULL: none. */
    double (*energy)(const dem_hm_coef *c, double a, double R_star, const double *h);
} dem_rolling_model;

#define DEM_ROLLING_MODEL(name) extern const dem_rolling_model dem_rolling_##name;
#include "rolling_list.h"
#undef DEM_ROLLING_MODEL

/* The model called name (NULL: the default, cdt), or NULL if unknown. */
const dem_rolling_model *dem_rolling_by_name(const char *name);

/* Position of m in rolling_list.h (the id a restart records), or -1. */
int dem_rolling_index(const dem_rolling_model *m);

/* The known names, comma-separated, into buf (for error messages). */
void dem_rolling_names(char *buf, size_t len);

#endif
