/* The effect registry (X-macro list effect_list.h) and the by-name setters. */
#include "../drive_impl.h"

#include <stdio.h>
#include <string.h>

#define DRIVE_EFFECT(name) extern const drive_effect_type drive_effect_##name;
#include "effect_list.h"
#undef DRIVE_EFFECT

static const drive_effect_type *const types[] = {
#define DRIVE_EFFECT(name) &drive_effect_##name,
#include "effect_list.h"
#undef DRIVE_EFFECT
    NULL};

const drive_effect_type *const *drive_effect_types(void) { return types; }

void drive_effects_eval(int n, const int *on, const double (*par)[DRIVE_EFFECT_MAX_PARAMS],
                        const drive_effect_state *s, drive_effect_out *out)
{
    *out = (drive_effect_out){0, 0, 0, 0, 1};
    for (int e = 0; types[e] && e < n; e++)
        if (on[e] && types[e]->eval) types[e]->eval(par[e], s, out);
}

const drive_effect_type *drive_effect_type_find(const char *name)
{
    for (int i = 0; types[i]; i++)
        if (!strcmp(types[i]->name, name)) return types[i];
    return NULL;
}

static int find(const drive_ctx *ctx, const char *name)
{
    for (int i = 0; types[i]; i++)
        if (!strcmp(types[i]->name, name)) return i;
    char list[512] = "";
    for (int i = 0; types[i]; i++) {
        strncat(list, types[i]->name, sizeof list - strlen(list) - 3);
        if (types[i + 1]) strcat(list, ", ");
    }
    drive_fail((drive_ctx *)ctx, DRIVE_E_INPUT, "drive_set_effect", "unknown effect '%s' (known: %s)",
               name, list);
    return -1;
}

static int find_par(const drive_ctx *ctx, int e, const char *key)
{
    const drive_effect_type *t = types[e];
    for (int k = 0; k < t->n_params; k++)
        if (!strcmp(t->params[k].key, key)) return k;
    char list[512] = "";
    for (int k = 0; k < t->n_params; k++) {
        strncat(list, t->params[k].key, sizeof list - strlen(list) - 3);
        if (k + 1 < t->n_params) strcat(list, ", ");
    }
    drive_fail((drive_ctx *)ctx, DRIVE_E_INPUT, "drive_set_effect_param",
               "effect %s has no parameter '%s' (known: %s)", t->name, key, list);
    return -1;
}

int drive_effects_check(drive_ctx *ctx)
{
    char why[256];
    for (int e = 0; types[e] && e < DRIVE_MAX_EFFECTS; e++)
        if (ctx->eff_on[e] && types[e]->check && types[e]->check(ctx->eff_par[e], &ctx->p, why, sizeof why))
            return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "effect %s: %s", types[e]->name, why);
    return DRIVE_OK;
}

int drive_set_effect(drive_ctx *ctx, const char *name, int on)
{
    int e = find(ctx, name);
    if (e < 0) return DRIVE_E_INPUT;
    ctx->eff_on[e] = on != 0;
    return DRIVE_OK;
}

int drive_get_effect(const drive_ctx *ctx, const char *name, int *on)
{
    int e = find(ctx, name);
    if (e < 0) return DRIVE_E_INPUT;
    *on = ctx->eff_on[e];
    return DRIVE_OK;
}

int drive_set_effect_param(drive_ctx *ctx, const char *name, const char *key, double value)
{
    int e = find(ctx, name);
    if (e < 0) return DRIVE_E_INPUT;
    int k = find_par(ctx, e, key);
    if (k < 0) return DRIVE_E_INPUT;
    const drive_effect_param *pp = &types[e]->params[k];
    if (!(value >= pp->min && value <= pp->max))
        return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "effect %s: %s = %g: must be in [%g, %g]", name, key,
                          value, pp->min, pp->max);
    ctx->eff_par[e][k] = value;
    return DRIVE_OK;
}

int drive_get_effect_param(const drive_ctx *ctx, const char *name, const char *key, double *value)
{
    int e = find(ctx, name);
    if (e < 0) return DRIVE_E_INPUT;
    int k = find_par(ctx, e, key);
    if (k < 0) return DRIVE_E_INPUT;
    *value = ctx->eff_par[e][k];
    return DRIVE_OK;
}
