/* Archard wear account of machine parts (dem/wear.h): switching it on, reading, resetting.
 * The per-step accumulation is in part_contact.c (dem_parts_forces), the restart state in
 * part_state.c, the HDF5/XDMF maps in io/wear_io.c. */
#include <dem/wear.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <dem/part.h>

#include "part/part_impl.h"

/* The part's record, or NULL after recording the failure. */
static dem_part_rec *rec_of(const dem_ctx *ctx, int part, const char *func)
{
    if (!ctx->parts || part < 0 || part >= ctx->parts->n) {
        dem_fail((dem_ctx *)ctx, DEM_E_INPUT, func, "part %d does not exist (%d parts)", part,
                 ctx->parts ? ctx->parts->n : 0);
        return NULL;
    }
    return &ctx->parts->p[part];
}

int dem_part_wear_alloc(dem_part_rec *r)
{
    if (r->wear_W) return DEM_OK;
    double *W = calloc(r->nt ? r->nt : 1, sizeof *W), *L = calloc(r->nt ? r->nt : 1, sizeof *L),
           *J = calloc(r->nt ? r->nt : 1, sizeof *J);
    if (!W || !L || !J) {
        free(W);
        free(L);
        free(J);
        return DEM_E_NOMEM;
    }
    r->wear_W = W;
    r->wear_L = L;
    r->wear_J = J;
    return DEM_OK;
}

int dem_part_set_wear(dem_ctx *ctx, int part, double k_w, double H)
{
    dem_part_rec *r = rec_of(ctx, part, __func__);
    if (!r) return DEM_E_INPUT;
    if (!(isfinite(k_w) && k_w >= 0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: wear coefficient k_w = %g: must be finite "
                        "and >= 0", part, k_w);
    if (!(isfinite(H) && H > 0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: hardness_Pa = %g: must be finite and > 0",
                        part, H);
    if (dem_part_wear_alloc(r))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "part %d: out of memory for the wear account (%zu "
                        "triangles)", part, r->nt);
    r->wear_k = k_w;
    r->wear_H = H;
    return DEM_OK;
}

int dem_part_get_wear_params(const dem_ctx *ctx, int part, int *enabled, double *k_w, double *H)
{
    const dem_part_rec *r = rec_of(ctx, part, __func__);
    if (!r) return DEM_E_INPUT;
    const int on = r->wear_W != NULL;
    if (enabled) *enabled = on;
    if (k_w) *k_w = on ? r->wear_k : 0.0;
    if (H) *H = on ? r->wear_H : 0.0;
    return DEM_OK;
}

int dem_part_get_wear(const dem_ctx *ctx, int part, double *W, double *L, double *J, double *V,
                      size_t nt)
{
    const dem_part_rec *r = rec_of(ctx, part, __func__);
    if (!r) return DEM_E_INPUT;
    if (!r->wear_W)
        return DEM_FAIL((dem_ctx *)ctx, DEM_E_INPUT, "part %d has no wear account "
                        "(dem_part_set_wear)", part);
    if (nt != r->nt)
        return DEM_FAIL((dem_ctx *)ctx, DEM_E_INPUT, "part %d has %zu triangles, not %zu", part,
                        r->nt, nt);
    if (W) memcpy(W, r->wear_W, nt * sizeof *W);
    if (L) memcpy(L, r->wear_L, nt * sizeof *L);
    if (J) memcpy(J, r->wear_J, nt * sizeof *J);
    if (V) /* Archard, energy form: V = k_w W / H */
        for (size_t t = 0; t < nt; t++) V[t] = r->wear_k * r->wear_W[t] / r->wear_H;
    return DEM_OK;
}

int dem_part_reset_wear(dem_ctx *ctx, int part)
{
    dem_part_rec *r = rec_of(ctx, part, __func__);
    if (!r) return DEM_E_INPUT;
    if (!r->wear_W)
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d has no wear account (dem_part_set_wear)", part);
    memset(r->wear_W, 0, r->nt * sizeof *r->wear_W);
    memset(r->wear_L, 0, r->nt * sizeof *r->wear_L);
    memset(r->wear_J, 0, r->nt * sizeof *r->wear_J);
    return DEM_OK;
}
