/* A pair's contact law in the pair YAML (pair_law.h). */
#include "pair_law.h"

#include <string.h>

int mdl_pair_law_read(mdl_ctx *m, mdl_node *it, const char *what, dem_pair *p)
{
    dem_law_info li;
    if (dem_contact_law_get(0, &li)) return MDL_FAIL(m, MDL_E_INTERNAL, "no contact law");
    const char *law;
    int rc = mdl_node_get_string(m, it, "contact_law", li.name, &law);
    if (rc) return rc;
    if (dem_contact_law_find(law, &li)) {
        char known[256] = "", where[512];
        dem_law_info k;
        for (int q = 0; !dem_contact_law_get(q, &k); q++)
            snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s", q ? ", " : "",
                     k.name);
        mdl_node_where(mdl_node_child(it, "contact_law"), where, sizeof where);
        return MDL_FAIL(m, MDL_E_INPUT, "%s: %s.contact_law: '%s' unknown (known: %s)", where,
                        what, law, known);
    }
    p->law = li.name; /* the registry's string, not the document's */
    for (int q = 0; q < li.n_params; q++) {
        const dem_law_param *lp = &li.params[q];
        if ((rc = mdl_node_get_double(m, it, lp->key, lp->def, lp->min, lp->max,
                                      &p->law_param[q])))
            return rc;
    }
    return MDL_OK;
}

void mdl_pair_law_write(FILE *o, const char *indent, const dem_pair *p)
{
    dem_law_info li, first;
    if (!p->law || dem_contact_law_find(p->law, &li) || dem_contact_law_get(0, &first) ||
        !strcmp(li.name, first.name))
        return;
    fprintf(o, "%scontact_law: %s\n", indent, li.name);
    for (int q = 0; q < li.n_params; q++)
        fprintf(o, "%s%s: %.6g\n", indent, li.params[q].key, p->law_param[q]);
}
