/* The take-up registry (X-macro list takeup_list.h). */
#include <drive/takeup.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../drive_impl.h"

#define DRIVE_TAKEUP(name) extern const drive_takeup_type drive_takeup_##name;
#include "takeup_list.h"
#undef DRIVE_TAKEUP

static const drive_takeup_type *const types[] = {
#define DRIVE_TAKEUP(name) &drive_takeup_##name,
#include "takeup_list.h"
#undef DRIVE_TAKEUP
    NULL};

const drive_takeup_type *const *drive_takeup_types(void) { return types; }

const drive_takeup_type *drive_takeup_type_find(const char *name)
{
    if (!name) return types[0];
    for (int i = 0; types[i]; i++)
        if (!strcmp(types[i]->name, name)) return types[i];
    return NULL;
}

double drive_takeup_force(const drive_params *p, double u)
{
    const drive_takeup_type *t = drive_takeup_type_find(p->takeup);
    return t ? t->force(p, u) : NAN;
}

/* p's take-up type with its parameters in range (the type's table) and its own check; on
 * failure the reason is in err and the result DRIVE_E_INPUT. */
int drive_takeup_resolve(const drive_params *p, const drive_takeup_type **out, char *err,
                         size_t errlen)
{
    const drive_takeup_type *t = drive_takeup_type_find(p->takeup);
    if (!t) {
        int n = snprintf(err, errlen, "take-up type '%s' unknown (known:", p->takeup);
        for (int i = 0; types[i] && n > 0 && (size_t)n < errlen; i++)
            n += snprintf(err + n, errlen - (size_t)n, " %s", types[i]->name);
        if (n > 0 && (size_t)n < errlen) snprintf(err + n, errlen - (size_t)n, ")");
        return DRIVE_E_INPUT;
    }
    for (int k = 0; k < t->n_params; k++) {
        const drive_takeup_param *q = &t->params[k];
        const double v = *(const double *)((const char *)p + q->offset);
        if (!(v >= q->min && v <= q->max)) {
            snprintf(err, errlen, "take-up %s: parameter %s = %g: must be in [%g, %g]", t->name,
                     q->flat, v, q->min, q->max);
            return DRIVE_E_INPUT;
        }
    }
    if (t->check && t->check(p, err, errlen)) return DRIVE_E_INPUT;
    *out = t;
    return DRIVE_OK;
}
