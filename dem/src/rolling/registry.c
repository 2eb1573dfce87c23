/* The rolling-model registry (X-macro list rolling_list.h). */
#include <stdio.h>
#include <string.h>

#include <dem/material.h>

#include "rolling.h"

static const dem_rolling_model *const models[] = {
#define DEM_ROLLING_MODEL(name) &dem_rolling_##name,
#include "rolling_list.h"
#undef DEM_ROLLING_MODEL
    NULL};

const dem_rolling_model *dem_rolling_by_name(const char *name)
{
    if (!name) return &dem_rolling_cdt; /* the default: dem/material.h */
    for (int k = 0; models[k]; k++)
        if (!strcmp(models[k]->name, name)) return models[k];
    return NULL;
}

int dem_rolling_index(const dem_rolling_model *m)
{
    for (int k = 0; models[k]; k++)
        if (models[k] == m) return k;
    return -1;
}

void dem_rolling_names(char *buf, size_t len)
{
    if (!len) return;
    buf[0] = '\0';
    for (int k = 0; models[k]; k++) {
        size_t u = strlen(buf);
        snprintf(buf + u, len - u, "%s%s", k ? ", " : "", models[k]->name);
    }
}

const char *dem_rolling_model_name(const char *name)
{
    const dem_rolling_model *m = name ? dem_rolling_by_name(name) : NULL;
    return m ? m->name : NULL;
}
