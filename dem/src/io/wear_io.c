/* Wear maps (dem/wear.h): one HDF5 file with the surface and the per-triangle wear account of
 * every part that has wear, and an XDMF sidecar that ParaView opens (a spatial collection of
 * triangle grids, one per part, the wear fields as Cell-centred attributes). Both files are
 * rewritten atomically at each call (tmp + rename): the account is cumulative, so the last
 * map is the one that matters; keep a series by giving each call its own prefix. */
#include <dem/wear.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"
#include "part/part_impl.h"
#include "xdmf_text.h"

/* World coordinates of the vertices of r at its current pose into v (3 nv). */
static void world_vertices(const dem_part_rec *r, double *v)
{
    for (size_t k = 0; k < r->nv; k++) {
        const double *l = r->vert + 3 * k;
        for (int i = 0; i < 3; i++)
            v[3 * k + i] = r->pos[i] + r->R[3 * i] * l[0] + r->R[3 * i + 1] * l[1] +
                           r->R[3 * i + 2] * l[2];
    }
}

static double tri_area(const double *v, const int32_t *t)
{
    const double *a = v + 3 * t[0], *b = v + 3 * t[1], *c = v + 3 * t[2];
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                 e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                         e1[0] * e2[1] - e1[1] * e2[0]};
    return 0.5 * sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

static const char *const FIELDS[] = {"area_m2", "sliding_work_J", "load_distance_N_m",
                                     "normal_impulse_N_s", "worn_volume_m3", "worn_depth_m"};
enum { NFIELD = sizeof FIELDS / sizeof FIELDS[0] };

/* Group part_<k>: surface and fields; buf holds 3 max(nv, nt) + NFIELD nt doubles, tri 3 nt. */
static int write_part(dem_ctx *ctx, dem_hid f, int k, const dem_part_rec *r, double *buf,
                      int32_t *tri, const char *path)
{
    char name[32];
    snprintf(name, sizeof name, "part_%d", k);
    dem_hid g;
    int rc = dem_h5_group(ctx, f, name, path, &g);
    if (rc) return rc;
    const size_t nt = r->nt;
    double *v = buf, *fld = buf + 3 * (r->nv > nt ? r->nv : nt);
    world_vertices(r, v);
    for (size_t t = 0; t < 3 * nt; t++) tri[t] = (int32_t)r->tri[t];
    double *A = fld, *W = fld + nt, *L = fld + 2 * nt, *J = fld + 3 * nt, *V = fld + 4 * nt,
           *D = fld + 5 * nt;
    for (size_t t = 0; t < nt; t++) {
        A[t] = tri_area(v, tri + 3 * t);
        W[t] = r->wear_W[t];
        L[t] = r->wear_L[t];
        J[t] = r->wear_J[t];
        V[t] = r->wear_k * W[t] / r->wear_H; /* Archard, energy form (wear.h) */
        D[t] = A[t] > 0 ? V[t] / A[t] : 0.0;
    }
    const uint64_t dv[2] = {r->nv, 3}, dt[2] = {nt, 3}, d1 = nt;
    const int32_t part = k;
#define TRYW(e)                                                                                   \
    if (!rc) rc = (e)
    TRYW(dem_h5_attr(ctx, g, "part", DEM_H5_I32, 1, &part, path));
    TRYW(dem_h5_attr(ctx, g, "k_w", DEM_H5_F64, 1, &r->wear_k, path));
    TRYW(dem_h5_attr(ctx, g, "hardness_Pa", DEM_H5_F64, 1, &r->wear_H, path));
    TRYW(dem_h5_write(ctx, g, "vertex_m", DEM_H5_F64, 2, dv, v, path));
    TRYW(dem_h5_write(ctx, g, "triangle", DEM_H5_I32, 2, dt, tri, path));
    for (int q = 0; q < NFIELD; q++) TRYW(dem_h5_write(ctx, g, FIELDS[q], DEM_H5_F64, 1, &d1,
                                                       fld + (size_t)q * nt, path));
#undef TRYW
    dem_h5_group_close(g);
    return rc;
}

static int write_h5(dem_ctx *ctx, const char *path)
{
    const struct dem_parts *P = ctx->parts;
    size_t cap = 1, capt = 1;
    for (int k = 0; k < P->n; k++) {
        const dem_part_rec *r = &P->p[k];
        if (!r->wear_W) continue;
        const size_t c = 3 * (r->nv > r->nt ? r->nv : r->nt) + NFIELD * r->nt;
        if (c > cap) cap = c;
        if (3 * r->nt > capt) capt = 3 * r->nt;
    }
    double *buf = malloc(cap * sizeof *buf);
    int32_t *tri = malloc(capt * sizeof *tri);
    char *tmp = dem_io_path_with(path, ".tmp");
    int rc = DEM_OK;
    if (!buf || !tri || !tmp) {
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        goto out;
    }
    dem_hid f;
    if ((rc = dem_h5_create(ctx, tmp, path, &f))) goto out;
    const int64_t step = ctx->step;
    rc = dem_h5_attr(ctx, f, "time_s", DEM_H5_F64, 1, &ctx->t, path);
    if (!rc) rc = dem_h5_attr(ctx, f, "step", DEM_H5_I64, 1, &step, path);
    for (int k = 0; k < P->n && !rc; k++)
        if (P->p[k].wear_W) rc = write_part(ctx, f, k, &P->p[k], buf, tri, path);
    const int rc2 = dem_h5_close(ctx, f, path);
    if (!rc) rc = rc2;
    if (!rc) rc = dem_io_commit(ctx, tmp, path);
    else remove(tmp);
out:
    free(buf);
    free(tri);
    free(tmp);
    return rc;
}

static int write_xdmf(dem_ctx *ctx, const char *path, const char *h5base)
{
    const struct dem_parts *P = ctx->parts;
    char *tmp = dem_io_path_with(path, ".tmp");
    if (!tmp) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    FILE *o = fopen(tmp, "w");
    if (!o) {
        const int rc = DEM_FAIL(ctx, DEM_E_IO, "%s: fopen('%s') failed", path, tmp);
        free(tmp);
        return rc;
    }
    xdmf_text_begin(o, "wear", "Spatial");
    xdmf_text_time(o, 6, ctx->t);
    for (int k = 0; k < P->n; k++) {
        const dem_part_rec *r = &P->p[k];
        if (!r->wear_W) continue;
        const unsigned long long nt = r->nt, nv = r->nv;
        /* named like the part (dem_part_set_name): ParaView shows it as the block name */
        if (r->name[0]) {
            fprintf(o, "      <Grid Name=\"");
            xdmf_text_escaped(o, r->name);
            fprintf(o, "\" GridType=\"Uniform\">\n");
        } else {
            fprintf(o, "      <Grid Name=\"part_%d\" GridType=\"Uniform\">\n", k);
        }
        fprintf(o, "        <Topology TopologyType=\"Triangle\" NumberOfElements=\"%llu\">\n"
                   "          <DataItem Format=\"HDF\" NumberType=\"Int\" Precision=\"4\" "
                   "Dimensions=\"%llu 3\">", nt, nt);
        xdmf_text_escaped(o, h5base);
        fprintf(o, ":/part_%d/triangle</DataItem>\n        </Topology>\n", k);
        fprintf(o, "        <Geometry GeometryType=\"XYZ\">\n"
                   "          <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" "
                   "Dimensions=\"%llu 3\">", nv);
        xdmf_text_escaped(o, h5base);
        fprintf(o, ":/part_%d/vertex_m</DataItem>\n        </Geometry>\n", k);
        for (int q = 0; q < NFIELD; q++) {
            fprintf(o, "        <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                       "          <DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" "
                       "Dimensions=\"%llu\">", FIELDS[q], nt);
            xdmf_text_escaped(o, h5base);
            fprintf(o, ":/part_%d/%s</DataItem>\n        </Attribute>\n", k, FIELDS[q]);
        }
        fprintf(o, "      </Grid>\n");
    }
    xdmf_text_end(o);
    const int bad = ferror(o);
    int rc;
    if (fclose(o) || bad) {
        remove(tmp);
        rc = DEM_FAIL(ctx, DEM_E_IO, "%s: writing '%s' failed", path, tmp);
    } else {
        rc = dem_io_commit(ctx, tmp, path);
    }
    free(tmp);
    return rc;
}

int dem_io_wear_write(dem_ctx *ctx, const char *prefix)
{
    if (!prefix || !*prefix || prefix[strlen(prefix) - 1] == '/')
        return DEM_FAIL(ctx, DEM_E_INPUT, "wear map prefix '%s': must name a file stem",
                        prefix ? prefix : "(null)");
    const struct dem_parts *P = ctx->parts;
    int any = 0;
    for (int k = 0; P && k < P->n; k++) any |= P->p[k].wear_W != NULL;
    if (!any)
        return DEM_FAIL(ctx, DEM_E_INPUT, "wear map '%s': no part has wear (dem_part_set_wear)",
                        prefix);
    char *h5 = dem_io_path_with(prefix, "_wear.h5"), *xd = dem_io_path_with(prefix, "_wear.xdmf");
    int rc;
    if (!h5 || !xd) {
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "wear map '%s': out of memory", prefix);
    } else {
        dem_h5quiet q;
        dem_h5_quiet_begin(&q);
        rc = write_h5(ctx, h5);
        dem_h5_quiet_end(&q);
        /* the XDMF names the .h5 relative to itself: both sit in the prefix's directory */
        const char *sl = strrchr(h5, '/');
        if (!rc) rc = write_xdmf(ctx, xd, sl ? sl + 1 : h5);
    }
    free(h5);
    free(xd);
    return rc;
}
