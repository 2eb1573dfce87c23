/* drive/takeup.h: take-up (tensioner) types on the boot drum axle, registered by name: one file
 * per type in drive/src/takeup/, one line in drive/src/takeup/takeup_list.h. Each type
 * describes itself (name, summary, reference, the machine-file keys of its parameters and
 * where they live in drive_params) and gives the force it exerts on the carriage at a travel
 * and the energy it stores, which the drive's right-hand side and energy account use. */
#ifndef ELEVSIM_DRIVE_TAKEUP_H
#define ELEVSIM_DRIVE_TAKEUP_H

#include <stddef.h>

#include <drive/params.h>

#ifdef __cplusplus
extern "C" {
#endif

/* One parameter: the key in the machine file's `takeup` section (unit in the name), its flat
 * name for overrides, the double it sets in drive_params (offsetof), range, required or the
 * default, one-line meaning. */
typedef struct {
    const char *key, *flat;
    size_t offset;
    double min, max;
    int required;
    double def;
    const char *doc;
} drive_takeup_param;

typedef struct drive_takeup_type {
    const char *name, *summary, *reference;
    int n_params;
    drive_takeup_param params[DRIVE_TAKEUP_MAX_PARAMS];
    /* Check p beyond its parameters' ranges (e.g. against the travel limits); 0, or write the
     * reason into err and return DRIVE_E_INPUT. NULL: nothing more to check. */
    int (*check)(const drive_params *p, char *err, size_t errlen);
    /* Force of the take-up on the carriage at travel u (positive down, from nominal) [N],
     * positive down (tensioning the belt). */
    double (*force)(const drive_params *p, double u);
    /* Potential energy of the take-up at travel u [J], V(0) = 0 and force = -dV/du. */
    double (*energy)(const drive_params *p, double u);
} drive_takeup_type;

/* The registered types, NULL-terminated, in registry order (the first is the default). */
const drive_takeup_type *const *drive_takeup_types(void);
/* The type called name (NULL: the default), or NULL if none has that name. */
const drive_takeup_type *drive_takeup_type_find(const char *name);
/* The static force of p's take-up at travel u [N] (NaN if p->takeup names no type). */
double drive_takeup_force(const drive_params *p, double u);

#ifdef __cplusplus
}
#endif
#endif
