/* Restart state of the machine parts (part_state.h): a versioned native-endian blob. */
#include "part/part_state.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "blob.h"
#include "part/part_impl.h"

static const char MAGIC[8] = {'D', 'E', 'M', 'P', 'A', 'R', 'T', 'S'};
/* Version 2 adds the wear account of each part (dem/wear.h); version 1 blobs (no wear) are
 * still read. */
enum { STATE_VERSION = 2 };

static void pack_into(const dem_ctx *ctx, dem_blob_w *w)
{
    const struct dem_parts *P = ctx->parts;
    const uint32_t ver = STATE_VERSION;
    const int32_t n = P ? P->n : 0;
    dem_blob_put(w, MAGIC, sizeof MAGIC);
    dem_blob_put(w, &ver, sizeof ver);
    dem_blob_put(w, &n, sizeof n);
    for (int k = 0; k < n; k++) {
        const dem_part_rec *r = &P->p[k];
        const int32_t shape = r->shape;
        const uint64_t nt = r->nt;
        dem_blob_put(w, &shape, sizeof shape);
        dem_blob_put(w, &nt, sizeof nt);
        dem_blob_put(w, r->pos, sizeof r->pos);
        dem_blob_put(w, r->R, sizeof r->R);
        dem_blob_put(w, r->v, sizeof r->v);
        dem_blob_put(w, r->w, sizeof r->w);
        dem_blob_put(w, r->tpoint, sizeof r->tpoint);
        dem_blob_put(w, r->pos0, sizeof r->pos0);
        dem_blob_put(w, r->R0, sizeof r->R0);
        dem_blob_put(w, &r->plane_reach, sizeof r->plane_reach);
        dem_blob_put(w, &r->smooth_angle, sizeof r->smooth_angle);
        dem_blob_put(w, r->tri_shear, r->nt * sizeof *r->tri_shear);
        dem_blob_put(w, r->tri_archard, r->nt * sizeof *r->tri_archard);
        dem_blob_put(w, r->tri_imp, r->nt * sizeof *r->tri_imp);
        const int32_t wear = r->wear_W != NULL;
        dem_blob_put(w, &wear, sizeof wear);
        if (wear) {
            dem_blob_put(w, &r->wear_k, sizeof r->wear_k);
            dem_blob_put(w, &r->wear_H, sizeof r->wear_H);
            dem_blob_put(w, r->wear_W, r->nt * sizeof *r->wear_W);
            dem_blob_put(w, r->wear_L, r->nt * sizeof *r->wear_L);
            dem_blob_put(w, r->wear_J, r->nt * sizeof *r->wear_J);
        }
    }
    /* histories: active slots of the candidate list, and any not yet attached (a restart
     * unpacked before init) */
    uint64_t nh = 0;
    if (P) {
        for (size_t e = 0; e < P->ncand; e++) {
            int any = 0;
            for (int s = 0; s < DEM_PSLOTS; s++) any |= P->c_act[e * DEM_PSLOTS + s];
            nh += (uint64_t)any;
        }
        nh += P->nstash;
    }
    dem_blob_put(w, &nh, sizeof nh);
    if (!P) return;
    for (size_t e = 0; e < P->ncand; e++) {
        int any = 0;
        for (int s = 0; s < DEM_PSLOTS; s++) any |= P->c_act[e * DEM_PSLOTS + s];
        if (!any) continue;
        dem_pstash st;
        memset(&st, 0, sizeof st);
        st.id = P->c_id[e];
        st.part = P->c_part[e];
        memcpy(st.act, P->c_act + e * DEM_PSLOTS, DEM_PSLOTS);
        memcpy(st.slot, P->c_slot + e * DEM_PSLOTS * DEM_PSLOT_D, sizeof st.slot);
        dem_blob_put(w, &st.id, sizeof st.id);
        dem_blob_put(w, &st.part, sizeof st.part);
        dem_blob_put(w, st.act, sizeof st.act);
        dem_blob_put(w, st.slot, sizeof st.slot);
    }
    for (size_t k = 0; k < P->nstash; k++) {
        /* a stashed record holds only its active slots: write zeros for the others */
        dem_pstash st = P->stash[k];
        for (int s = 0; s < DEM_PSLOTS; s++)
            if (!st.act[s]) memset(st.slot + s * DEM_PSLOT_D, 0, DEM_PSLOT_D * sizeof(double));
        dem_blob_put(w, &st.id, sizeof st.id);
        dem_blob_put(w, &st.part, sizeof st.part);
        dem_blob_put(w, st.act, sizeof st.act);
        dem_blob_put(w, st.slot, sizeof st.slot);
    }
}

size_t dem_parts_state_pack(const dem_ctx *ctx, void *buf, size_t cap)
{
    dem_blob_w sz = {0};
    pack_into(ctx, &sz);
    if (buf && cap >= sz.n) {
        dem_blob_w w = {.p = buf, .cap = cap};
        pack_into(ctx, &w);
    }
    return sz.n;
}

int dem_parts_state_unpack(dem_ctx *ctx, const void *buf, size_t len)
{
    dem_blob_r r = {.p = buf, .len = len};
    char magic[8];
    uint32_t ver;
    int32_t n;
    dem_blob_get(&r, magic, sizeof magic);
    dem_blob_get(&r, &ver, sizeof ver);
    dem_blob_get(&r, &n, sizeof n);
    if (r.bad || memcmp(magic, MAGIC, sizeof MAGIC))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part state: not a part state blob");
    if (ver != 1 && ver != STATE_VERSION)
        return DEM_FAIL(ctx, DEM_E_INPUT, "part state: version %u, this build reads 1..%d", ver,
                        STATE_VERSION);
    if (n != dem_part_count(ctx))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part state: %d parts, the run has %d", (int)n,
                        dem_part_count(ctx));
    struct dem_parts *P = ctx->parts;
    if (!P) {
        uint64_t nh0 = 1;
        dem_blob_get(&r, &nh0, sizeof nh0);
        if (r.bad || nh0 != 0 || r.n != len)
            return DEM_FAIL(ctx, DEM_E_INPUT, "part state: malformed (no parts, %zu bytes)", len);
        return DEM_OK;
    }
    /* check everything before changing anything */
    size_t at = r.n;
    for (int k = 0; k < n; k++) {
        int32_t shape;
        uint64_t nt;
        dem_blob_get(&r, &shape, sizeof shape);
        dem_blob_get(&r, &nt, sizeof nt);
        if (r.bad) break;
        if (shape != P->p[k].shape || nt != P->p[k].nt)
            return DEM_FAIL(ctx, DEM_E_INPUT,
                            "part state: part %d is shape %d with %llu triangles, the run's is "
                            "shape %d with %zu",
                            k, (int)shape, (unsigned long long)nt, P->p[k].shape, P->p[k].nt);
        r.n += (3 * 5 + 9 * 2 + 2) * sizeof(double) /* 5 vectors, 2 matrices, 2 scalars */ + 3 * nt * sizeof(double);
        if (ver >= 2) {
            int32_t wear = 0;
            dem_blob_get(&r, &wear, sizeof wear);
            if (r.bad || (wear != 0 && wear != 1))
                return DEM_FAIL(ctx, DEM_E_INPUT, "part state: part %d: truncated, or a bad wear flag", k);
            if (wear) {
                /* A part that has wear in the file gets it here (the account is overwritten
                 * below); the case's own constants win when it set some. */
                double kH[2];
                dem_blob_get(&r, kH, sizeof kH);
                if (r.bad || !(isfinite(kH[0]) && kH[0] >= 0 && isfinite(kH[1]) && kH[1] > 0))
                    return DEM_FAIL(ctx, DEM_E_INPUT, "part state: part %d: bad wear constants",
                                    k);
                dem_part_rec *p = &P->p[k];
                if (!p->wear_W) {
                    if (dem_part_wear_alloc(p))
                        return DEM_FAIL(ctx, DEM_E_NOMEM, "part state: out of memory");
                    p->wear_k = kH[0];
                    p->wear_H = kH[1];
                }
                r.n += 3 * nt * sizeof(double);
            }
        }
    }
    uint64_t nh = 0;
    dem_blob_get(&r, &nh, sizeof nh);
    const size_t rec = sizeof(int64_t) + sizeof(int32_t) + DEM_PSLOTS +
                       DEM_PSLOTS * DEM_PSLOT_D * sizeof(double);
    if (r.bad || r.n > len || (len - r.n) / rec < nh || len - r.n != nh * rec)
        return DEM_FAIL(ctx, DEM_E_INPUT, "part state: %zu bytes: truncated or malformed", len);
    if (dem_parts_grow((void **)&P->stash, &P->cap_stash, (size_t)nh, sizeof *P->stash))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "part state: out of memory");
    r.n = at;
    for (int k = 0; k < n; k++) {
        dem_part_rec *p = &P->p[k];
        int32_t shape;
        uint64_t nt;
        dem_blob_get(&r, &shape, sizeof shape);
        dem_blob_get(&r, &nt, sizeof nt);
        dem_blob_get(&r, p->pos, sizeof p->pos);
        dem_blob_get(&r, p->R, sizeof p->R);
        dem_blob_get(&r, p->v, sizeof p->v);
        dem_blob_get(&r, p->w, sizeof p->w);
        dem_blob_get(&r, p->tpoint, sizeof p->tpoint);
        dem_blob_get(&r, p->pos0, sizeof p->pos0);
        dem_blob_get(&r, p->R0, sizeof p->R0);
        dem_blob_get(&r, &p->plane_reach, sizeof p->plane_reach);
        dem_blob_get(&r, &p->smooth_angle, sizeof p->smooth_angle);
        dem_blob_get(&r, p->tri_shear, p->nt * sizeof *p->tri_shear);
        dem_blob_get(&r, p->tri_archard, p->nt * sizeof *p->tri_archard);
        dem_blob_get(&r, p->tri_imp, p->nt * sizeof *p->tri_imp);
        int32_t wear = 0;
        if (ver >= 2) dem_blob_get(&r, &wear, sizeof wear);
        if (wear) { /* arrays allocated by the check above */
            double kH[2];
            dem_blob_get(&r, kH, sizeof kH);
            dem_blob_get(&r, p->wear_W, p->nt * sizeof *p->wear_W);
            dem_blob_get(&r, p->wear_L, p->nt * sizeof *p->wear_L);
            dem_blob_get(&r, p->wear_J, p->nt * sizeof *p->wear_J);
        } else if (p->wear_W) { /* the file has no account for it: it starts here, at zero */
            memset(p->wear_W, 0, p->nt * sizeof *p->wear_W);
            memset(p->wear_L, 0, p->nt * sizeof *p->wear_L);
            memset(p->wear_J, 0, p->nt * sizeof *p->wear_J);
        }
        dem_part_sync_geom(p);
        if (p->shape == DEM_PART_TRIMESH) dem_mesh_join_flags(p);
    }
    dem_blob_get(&r, &nh, sizeof nh);
    for (uint64_t h = 0; h < nh; h++) {
        dem_pstash *st = &P->stash[h];
        dem_blob_get(&r, &st->id, sizeof st->id);
        dem_blob_get(&r, &st->part, sizeof st->part);
        dem_blob_get(&r, st->act, sizeof st->act);
        dem_blob_get(&r, st->slot, sizeof st->slot);
        for (int q = 0; q < DEM_PSLOTS; q++) st->sdist[q] = NAN; /* not in the file */
    }
    P->nstash = (size_t)nh;
    /* the histories now live in the stash; a rebuild attaches them by id */
    P->ncand = 0;
    P->nctri = 0;
    if (!ctx->initialised) return DEM_OK; /* dem_ctx_init rebuilds */
    /* Rebuild the candidates now rather than invalidating the neighbour list: a rebuild one step
     * early would re-sort the store and the run would part from the uninterrupted one. A list
     * built now holds every sphere within the skin of a part, in (particle, part) order, so the
     * forces are the same. The rebuild resets the reference poses (the moving-part rebuild
     * criterion), which are put back as unpacked. */
    double (*keep)[13] = malloc((size_t)n * sizeof *keep);
    if (!keep) return DEM_FAIL(ctx, DEM_E_NOMEM, "part state: out of memory");
    for (int k = 0; k < n; k++) {
        memcpy(keep[k], P->p[k].pos0, 3 * sizeof(double));
        memcpy(keep[k] + 3, P->p[k].R0, 9 * sizeof(double));
        keep[k][12] = P->p[k].plane_reach;
    }
    int rc = dem_parts_rebuild(ctx);
    for (int k = 0; k < n; k++) {
        memcpy(P->p[k].pos0, keep[k], 3 * sizeof(double));
        memcpy(P->p[k].R0, keep[k] + 3, 9 * sizeof(double));
        P->p[k].plane_reach = keep[k][12];
    }
    free(keep);
    return rc;
}
