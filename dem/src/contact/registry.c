/* The contact-law registry (X-macro list law_list.h) and its public description. */
#include <string.h>

#include "law.h"

static const dem_contact_law *const laws[] = {
#define DEM_CONTACT_LAW(name) &dem_contact_law_##name,
#include "law_list.h"
#undef DEM_CONTACT_LAW
    NULL};

enum { N_LAWS = sizeof laws / sizeof laws[0] - 1 };

const dem_contact_law *dem_contact_law_by_name(const char *name)
{
    if (!name) return laws[0];
    for (int k = 0; laws[k]; k++)
        if (!strcmp(laws[k]->name, name)) return laws[k];
    return NULL;
}

int dem_contact_law_count(void) { return N_LAWS; }

static void describe(const dem_contact_law *l, dem_law_info *out)
{
    out->name = l->name;
    out->summary = l->summary;
    out->reference = l->reference;
    out->n_params = l->n_params;
    out->params = l->params;
}

int dem_contact_law_get(int k, dem_law_info *out)
{
    if (k < 0 || k >= N_LAWS) return DEM_E_INPUT;
    describe(laws[k], out);
    return DEM_OK;
}

int dem_contact_law_find(const char *name, dem_law_info *out)
{
    const dem_contact_law *l = name ? dem_contact_law_by_name(name) : NULL;
    if (!l) return DEM_E_INPUT;
    describe(l, out);
    return DEM_OK;
}
