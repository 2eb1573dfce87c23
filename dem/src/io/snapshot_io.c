/* Snapshots: one HDF5 file per snapshot plus one XDMF file describing the whole series as a
 * temporal collection of point clouds (Polyvertex topology), which ParaView opens directly.
 *
 * One file per snapshot (rather than one growing file) because every file is written
 * atomically (tmp + rename): rewriting a growing file each time would cost O(run) per snapshot,
 * while the XDMF sidecar rewritten each time is a few hundred bytes per snapshot. XDMF:
 * Xdmf 2 Model and Format (xdmf.org, "XDMF Model and Format"), read by ParaView's "XDMF Reader"
 * and "Xdmf3 Reader". The topology names its connectivity (dataset `connectivity`, 0 .. n-1):
 * the Xdmf3 readers give points without cells when it is missing. Times are written with %.17g
 * so that a series written beside this one for the same instants (the coupled run's geometry)
 * carries the same values. */
#include <dem/io.h>

#include <math.h>

#include <dem/clump.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"
#include "xdmf_text.h"

struct dem_io_snap {
    dem_ctx *ctx;
    char *prefix;     /* as given: <prefix>_NNNNNN.h5, <prefix>.xdmf */
    const char *base; /* file part of prefix: the XDMF refers to the .h5 files relative to it */
    long count, cap;
    double *time;
    int64_t *step;
    uint64_t *n;
    long dropped;     /* open_existing: grids on disk after the restart's time */
    double disk_end;  /* the last time on disk (NAN: no series there) */
};

int dem_io_snap_open(dem_ctx *ctx, const char *prefix, dem_io_snap **out)
{
    *out = NULL;
    if (!prefix || !*prefix || prefix[strlen(prefix) - 1] == '/')
        return DEM_FAIL(ctx, DEM_E_INPUT, "snapshot prefix '%s': must name a file stem",
                        prefix ? prefix : "(null)");
    dem_io_snap *s = calloc(1, sizeof *s);
    if (!s || !(s->prefix = dem_io_path_with(prefix, ""))) {
        free(s);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "snapshot series '%s': out of memory", prefix);
    }
    s->ctx = ctx;
    s->disk_end = NAN;
    const char *sl = strrchr(s->prefix, '/');
    s->base = sl ? sl + 1 : s->prefix;
    *out = s;
    return DEM_OK;
}

static int grow_list(dem_io_snap *s)
{
    if (s->count < s->cap) return DEM_OK;
    long nc = s->cap ? 2 * s->cap : 64;
    double *t = realloc(s->time, (size_t)nc * sizeof *t);
    if (t) s->time = t;
    int64_t *sp = t ? realloc(s->step, (size_t)nc * sizeof *sp) : NULL;
    if (sp) s->step = sp;
    uint64_t *n = sp ? realloc(s->n, (size_t)nc * sizeof *n) : NULL;
    if (!n) return DEM_E_NOMEM;
    s->n = n;
    s->cap = nc;
    return DEM_OK;
}

/* Read back the list of an XDMF written by write_xdmf: per uniform grid its step (from the
 * name), Time and NumberOfElements, kept while Time <= t_now. */
static int parse_xdmf(dem_ctx *ctx, dem_io_snap *s, const char *path, const char *xml,
                      double t_now)
{
    const char *p = xml;
    if (!strstr(xml, "CollectionType=\"Temporal\""))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: not a temporal collection", path);
    while ((p = strstr(p, "<Grid Name=\"step_"))) {
        long long step;
        double t;
        unsigned long long n;
        const char *tv = strstr(p, "<Time Value=\""), *ne = strstr(p, "NumberOfElements=\"");
        if (sscanf(p, "<Grid Name=\"step_%lld\"", &step) != 1 || !tv || !ne ||
            sscanf(tv, "<Time Value=\"%lf\"", &t) != 1 ||
            sscanf(ne, "NumberOfElements=\"%llu\"", &n) != 1)
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: grid %ld: cannot read step, Time and "
                            "NumberOfElements", path, s->count);
        p = ne;
        if (!(t <= s->disk_end)) s->disk_end = t;
        if (t > t_now || s->dropped) { /* after the restart point: dropped, and all later ones */
            s->dropped++;
            continue;
        }
        if (grow_list(s)) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        s->time[s->count] = t;
        s->step[s->count] = (int64_t)step;
        s->n[s->count] = (uint64_t)n;
        s->count++;
    }
    return DEM_OK;
}

int dem_io_snap_open_existing(dem_ctx *ctx, const char *prefix, dem_io_snap **out)
{
    int rc = dem_io_snap_open(ctx, prefix, out);
    if (rc) return rc;
    char *path = dem_io_path_with(prefix, ".xdmf");
    if (!path) {
        dem_io_snap_close(out);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s.xdmf: out of memory", prefix);
    }
    FILE *f = fopen(path, "rb");
    if (!f) { /* nothing to continue */
        free(path);
        return DEM_OK;
    }
    char *xml = NULL;
    long sz = -1;
    if (!fseek(f, 0, SEEK_END) && (sz = ftell(f)) >= 0 && !fseek(f, 0, SEEK_SET) &&
        (xml = malloc((size_t)sz + 1)) && fread(xml, 1, (size_t)sz, f) == (size_t)sz) {
        xml[sz] = '\0';
        rc = parse_xdmf(ctx, *out, path, xml, ctx->t);
    } else {
        rc = DEM_FAIL(ctx, DEM_E_IO, "%s: read failed", path);
    }
    fclose(f);
    free(xml);
    free(path);
    if (rc) dem_io_snap_close(out);
    return rc;
}

long dem_io_snap_get_count(const dem_io_snap *s) { return s->count; }

void dem_io_snap_get_dropped(const dem_io_snap *s, long *n, double *disk_end_s)
{
    *n = s->dropped;
    *disk_end_s = s->disk_end;
}

void dem_io_snap_close(dem_io_snap **ps)
{
    if (!ps || !*ps) return;
    dem_io_snap *s = *ps;
    free(s->prefix);
    free(s->time);
    free(s->step);
    free(s->n);
    free(s);
    *ps = NULL;
}

/* Interleave three SoA arrays into n x 3. */
static void interleave(size_t n, const double *a, const double *b, const double *c, double *o)
{
    for (size_t i = 0; i < n; i++) {
        o[3 * i] = a[i];
        o[3 * i + 1] = b[i];
        o[3 * i + 2] = c[i];
    }
}

/* Clump runs: the body index of every particle (/clump, -1 for a free sphere) and the pose of
 * every live body (/clumps/...: centre of mass, template-frame quaternion w x y z, velocities,
 * type, body index, first member id), so a grain can be drawn from its template. */
static int write_clumps(dem_ctx *ctx, dem_hid f, const char *path)
{
    const dem_store *s = &ctx->p;
    uint64_t d1 = s->n;
    int rc = dem_h5_write(ctx, f, "clump", DEM_H5_I32, 1, &d1, s->clump, path);
    if (rc) return rc;
    const long nb = dem_clump_count(ctx);
    long live = 0;
    for (long b = 0; b < nb; b++) live += ctx->cl->b[b].alive;
    double *d = malloc((size_t)(live ? live : 1) * 13 * sizeof *d);
    int32_t *ty = malloc((size_t)(live ? live : 1) * sizeof *ty);
    int64_t *ix = malloc((size_t)(live ? live : 1) * 2 * sizeof *ix);
    if (!d || !ty || !ix) {
        free(d);
        free(ty);
        free(ix);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    }
    double *pos = d, *qu = d + 3 * live, *vel = d + 7 * live, *ang = d + 10 * live;
    int64_t *first = ix + live;
    long k = 0;
    for (long b = 0; b < nb; b++) {
        dem_clump c;
        if (dem_clump_get(ctx, b, &c) != DEM_OK) continue; /* removed */
        memcpy(pos + 3 * k, c.x_m, 3 * sizeof *pos);
        memcpy(qu + 4 * k, c.q, 4 * sizeof *qu);
        memcpy(vel + 3 * k, c.v_m_s, 3 * sizeof *vel);
        memcpy(ang + 3 * k, c.w_rad_s, 3 * sizeof *ang);
        ty[k] = c.type;
        ix[k] = b;
        first[k] = ctx->cl->b[b].id0;
        k++;
    }
    dem_hid g;
    rc = dem_h5_group(ctx, f, "clumps", path, &g);
    if (!rc) {
        uint64_t n1 = (uint64_t)live, d3[2] = {n1, 3}, d4[2] = {n1, 4};
#define TRYC(e)                                                                                   \
    if (!rc) rc = (e)
        TRYC(dem_h5_attr(ctx, g, "n_bodies", DEM_H5_U64, 1, &n1, path));
        TRYC(dem_h5_write(ctx, g, "position_m", DEM_H5_F64, 2, d3, pos, path));
        TRYC(dem_h5_write(ctx, g, "orientation_wxyz", DEM_H5_F64, 2, d4, qu, path));
        TRYC(dem_h5_write(ctx, g, "velocity_m_s", DEM_H5_F64, 2, d3, vel, path));
        TRYC(dem_h5_write(ctx, g, "angular_velocity_rad_s", DEM_H5_F64, 2, d3, ang, path));
        TRYC(dem_h5_write(ctx, g, "type", DEM_H5_I32, 1, &n1, ty, path));
        TRYC(dem_h5_write(ctx, g, "index", DEM_H5_I64, 1, &n1, ix, path));
        TRYC(dem_h5_write(ctx, g, "first_id", DEM_H5_I64, 1, &n1, first, path));
#undef TRYC
        dem_h5_group_close(g);
    }
    free(d);
    free(ty);
    free(ix);
    return rc;
}

static int write_h5(dem_ctx *ctx, const char *path, double *buf)
{
    const dem_store *s = &ctx->p;
    const size_t n = s->n;
    char *tmp = dem_io_path_with(path, ".tmp");
    if (!tmp) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    dem_hid f;
    int rc = dem_h5_create(ctx, tmp, path, &f);
    if (rc) {
        free(tmp);
        return rc;
    }
    uint64_t d3[2] = {n, 3}, d1 = n, nn = n;
    int64_t step = ctx->step;
#define TRYW(e)                                                                                   \
    if (!rc) rc = (e)
    TRYW(dem_h5_attr(ctx, f, "time_s", DEM_H5_F64, 1, &ctx->t, path));
    TRYW(dem_h5_attr(ctx, f, "step", DEM_H5_I64, 1, &step, path));
    TRYW(dem_h5_attr(ctx, f, "n_particles", DEM_H5_U64, 1, &nn, path));
    interleave(n, s->x, s->y, s->z, buf);
    TRYW(dem_h5_write(ctx, f, "position_m", DEM_H5_F64, 2, d3, buf, path));
    interleave(n, s->vx, s->vy, s->vz, buf);
    TRYW(dem_h5_write(ctx, f, "velocity_m_s", DEM_H5_F64, 2, d3, buf, path));
    interleave(n, s->wx, s->wy, s->wz, buf);
    TRYW(dem_h5_write(ctx, f, "angular_velocity_rad_s", DEM_H5_F64, 2, d3, buf, path));
    interleave(n, s->fx, s->fy, s->fz, buf);
    TRYW(dem_h5_write(ctx, f, "force_N", DEM_H5_F64, 2, d3, buf, path));
    TRYW(dem_h5_write(ctx, f, "radius_m", DEM_H5_F64, 1, &d1, s->r, path));
    TRYW(dem_h5_write(ctx, f, "mass_kg", DEM_H5_F64, 1, &d1, s->mass, path));
    TRYW(dem_h5_write(ctx, f, "material", DEM_H5_I32, 1, &d1, s->mat, path));
    TRYW(dem_h5_write(ctx, f, "id", DEM_H5_I64, 1, &d1, s->id, path));
    if (!rc) { /* 0 .. n-1: the Polyvertex connectivity, without which Xdmf3 makes no cells */
        int32_t *c = (int32_t *)buf; /* buf holds 3 n doubles: room for n int32 */
        for (size_t i = 0; i < n; i++) c[i] = (int32_t)i;
        rc = dem_h5_write(ctx, f, "connectivity", DEM_H5_I32, 1, &d1, c, path);
    }
    if (!rc && dem_has_clumps(ctx)) rc = write_clumps(ctx, f, path);
#undef TRYW
    int rc2 = dem_h5_close(ctx, f, path);
    if (!rc) rc = rc2;
    if (!rc) rc = dem_io_commit(ctx, tmp, path);
    else remove(tmp);
    free(tmp);
    return rc;
}

static void data_item(FILE *o, const dem_io_snap *s, long k, const char *ds, uint64_t n, int cols,
                      const char *type, int prec)
{
    fprintf(o, "          <DataItem Format=\"HDF\" NumberType=\"%s\" Precision=\"%d\" ", type,
            prec);
    if (cols > 1) fprintf(o, "Dimensions=\"%llu %d\">", (unsigned long long)n, cols);
    else fprintf(o, "Dimensions=\"%llu\">", (unsigned long long)n);
    xdmf_text_escaped(o, s->base);
    fprintf(o, "_%06ld.h5:/%s</DataItem>\n", k, ds);
}

static void attribute(FILE *o, const dem_io_snap *s, long k, const char *ds, int cols,
                      const char *type, int prec)
{
    fprintf(o, "        <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"Node\">\n", ds,
            cols == 3 ? "Vector" : "Scalar");
    data_item(o, s, k, ds, s->n[k], cols, type, prec);
    fprintf(o, "        </Attribute>\n");
}

static int write_xdmf(dem_ctx *ctx, const dem_io_snap *s)
{
    char *path = dem_io_path_with(s->prefix, ".xdmf");
    char *tmp = path ? dem_io_path_with(path, ".tmp") : NULL;
    int rc = DEM_OK;
    if (!tmp) {
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s.xdmf: out of memory", s->prefix);
        goto out;
    }
    FILE *o = fopen(tmp, "w");
    if (!o) {
        rc = DEM_FAIL(ctx, DEM_E_IO, "%s: fopen('%s') failed", path, tmp);
        goto out;
    }
    xdmf_text_begin(o, "particles", "Temporal");
    for (long k = 0; k < s->count; k++) {
        const unsigned long long n = (unsigned long long)s->n[k];
        fprintf(o, "      <Grid Name=\"step_%lld\" GridType=\"Uniform\">\n", (long long)s->step[k]);
        xdmf_text_time(o, 8, s->time[k]);
        fprintf(o, "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%llu\" "
                   "NodesPerElement=\"1\">\n", n);
        data_item(o, s, k, "connectivity", s->n[k], 1, "Int", 4);
        fprintf(o, "        </Topology>\n");
        fprintf(o, "        <Geometry GeometryType=\"XYZ\">\n");
        data_item(o, s, k, "position_m", s->n[k], 3, "Float", 8);
        fprintf(o, "        </Geometry>\n");
        attribute(o, s, k, "velocity_m_s", 3, "Float", 8);
        attribute(o, s, k, "angular_velocity_rad_s", 3, "Float", 8);
        attribute(o, s, k, "force_N", 3, "Float", 8);
        attribute(o, s, k, "radius_m", 1, "Float", 8);
        attribute(o, s, k, "mass_kg", 1, "Float", 8);
        attribute(o, s, k, "material", 1, "Int", 4);
        attribute(o, s, k, "id", 1, "Int", 8);
        if (dem_has_clumps(ctx)) attribute(o, s, k, "clump", 1, "Int", 4);
        fprintf(o, "      </Grid>\n");
    }
    xdmf_text_end(o);
    int bad = ferror(o);
    if (fclose(o) || bad) {
        remove(tmp);
        rc = DEM_FAIL(ctx, DEM_E_IO, "%s: writing '%s' failed", path, tmp);
        goto out;
    }
    rc = dem_io_commit(ctx, tmp, path);
out:
    free(tmp);
    free(path);
    return rc;
}

int dem_io_snap_write(dem_io_snap *s)
{
    dem_ctx *ctx = s->ctx;
    const dem_store *st = &ctx->p;
    for (size_t i = 0; i < st->n; i++)
        if (!isfinite(st->x[i]) || !isfinite(st->y[i]) || !isfinite(st->z[i]) ||
            !isfinite(st->vx[i]) || !isfinite(st->vy[i]) || !isfinite(st->vz[i]))
            return DEM_FAIL(ctx, DEM_E_UNSTABLE, "snapshot %s_%06ld.h5 at t = %g s: particle %lld "
                            "has x = (%g, %g, %g) m, v = (%g, %g, %g) m/s", s->prefix, s->count,
                            ctx->t, (long long)st->id[i], st->x[i], st->y[i], st->z[i], st->vx[i],
                            st->vy[i], st->vz[i]);
    if (grow_list(s))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "snapshot series '%s': out of memory", s->prefix);
    size_t need = strlen(s->prefix) + 32;
    char *path = malloc(need);
    double *buf = malloc((st->n ? st->n : 1) * 3 * sizeof *buf);
    int rc;
    if (!path || !buf) {
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "snapshot series '%s': out of memory", s->prefix);
        goto out;
    }
    snprintf(path, need, "%s_%06ld.h5", s->prefix, s->count);
    dem_h5quiet q;
    dem_h5_quiet_begin(&q);
    rc = write_h5(ctx, path, buf);
    dem_h5_quiet_end(&q);
    if (rc) goto out;
    s->time[s->count] = ctx->t;
    s->step[s->count] = ctx->step;
    s->n[s->count] = st->n;
    s->count++;
    rc = write_xdmf(ctx, s);
out:
    free(path);
    free(buf);
    return rc;
}
