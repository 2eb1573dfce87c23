/* Geometry snapshots of a coupled run: part surfaces as triangles and the belt as a polyline,
 * one HDF5 file per snapshot and a temporal XDMF collection (Xdmf 2, "XDMF Model and Format",
 * xdmf.org). Each time step is a spatial collection of one grid per part, named by the part's
 * name (dem_part_set_name; "part K" without one), and the grid "belt" (Polyline, nodes per
 * element = belt points + 1, closed by repeating the first point). Every topology carries its
 * connectivity: ParaView's Xdmf3 readers make no cells without it (the legacy reader guesses).
 * The time of a step is the DEM clock written with %.17g, the value the particle series
 * (dem/io.h) writes for the same instant, so ParaView's time keeper pairs the two exactly.
 * Written atomically (tmp + rename). */
#include <cpl/output.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include <dem/dem.h>
#include <dem/part.h>
#include <drive/ctx.h>
#include "atomic_file.h"
#include "err.h"
#include "xdmf_text.h"

struct cpl_geom_out {
    cpl_sim *sim;
    char prefix[1024];
    const char *base;
    int n_belt;
    long count, cap;
    char **step; /* the XDMF text of every step written, kept to rewrite the collection */
    cpl_err err; /* last failure and handler (err.h) */
};

#define gfail(g, code, ...) CPL_FAIL(&(g)->err, (code), __VA_ARGS__)

const char *cpl_geom_errmsg(const cpl_geom_out *g) { return g ? g->err.msg : ""; }

int cpl_geom_set_err_handler(cpl_geom_out *g, cpl_err_handler fn, void *user)
{
    cpl_err_set_handler(&g->err, fn, user);
    return CPL_OK;
}

int cpl_geom_open(cpl_sim *sim, const char *prefix, int n_belt, cpl_geom_out **out)
{
    *out = NULL;
    if (!prefix || !*prefix || n_belt < 8) return CPL_E_INPUT;
    cpl_geom_out *g = calloc(1, sizeof *g);
    if (!g) return CPL_E_NOMEM;
    g->sim = sim;
    cpl_err_inherit(&g->err, cpl_sim_err_(sim));
    snprintf(g->prefix, sizeof g->prefix, "%s", prefix);
    const char *sl = strrchr(g->prefix, '/');
    g->base = sl ? sl + 1 : g->prefix;
    g->n_belt = n_belt;
    *out = g;
    return CPL_OK;
}

void cpl_geom_close(cpl_geom_out **pg)
{
    if (!pg || !*pg) return;
    for (long i = 0; i < (*pg)->count; i++) free((*pg)->step[i]);
    free((*pg)->step);
    free(*pg);
    *pg = NULL;
}

static int write_ds(hid_t f, const char *name, hid_t type, int rank, const hsize_t *dims,
                    const void *data)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    /* no modification times in the file: the same geometry gives the same bytes (a resumed
     * run's snapshots are the uninterrupted run's, file for file) */
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    if (pl >= 0) H5Pset_obj_track_times(pl, 0);
    hid_t ds = H5Dcreate2(f, name, type, sp, H5P_DEFAULT, pl >= 0 ? pl : H5P_DEFAULT, H5P_DEFAULT);
    if (pl >= 0) H5Pclose(pl);
    herr_t e = ds < 0 ? -1 : H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (ds >= 0) H5Dclose(ds);
    H5Sclose(sp);
    return e < 0 || ds < 0 ? -1 : 0;
}

static void data_item(FILE *o, const char *dims, const char *type, int prec, const char *h5,
                      const char *ds)
{
    fprintf(o, "            <DataItem Dimensions=\"%s\" NumberType=\"%s\" Precision=\"%d\" "
               "Format=\"HDF\">", dims, type, prec);
    xdmf_text_escaped(o, h5);
    fprintf(o, ":%s</DataItem>\n", ds);
}

/* The XDMF text of snapshot i (parts with triangles; nt[p] per part). */
static char *step_xml(const cpl_geom_out *g, long i, double t, const dem_ctx *d, const size_t *nt)
{
    char *buf = NULL, h5[1100], dims[64], ds[64];
    size_t len = 0;
    FILE *o = open_memstream(&buf, &len);
    if (!o) return NULL;
    snprintf(h5, sizeof h5, "%s_geom_%06ld.h5", g->base, i);
    fprintf(o, "      <Grid Name=\"t%ld\" GridType=\"Collection\" CollectionType=\"Spatial\">\n",
            i);
    xdmf_text_time(o, 8, t);
    const int np = dem_part_count(d), nb = g->n_belt;
    for (int p = 0; p < np; p++) {
        if (!nt[p]) continue;
        const char *name = "";
        dem_part_get_name(d, p, &name);
        fprintf(o, "        <Grid Name=\"");
        if (*name) xdmf_text_escaped(o, name);
        else fprintf(o, "part %d", p);
        fprintf(o, "\" GridType=\"Uniform\">\n"
                   "          <Topology TopologyType=\"Triangle\" NumberOfElements=\"%zu\">\n",
                nt[p]);
        snprintf(dims, sizeof dims, "%zu 3", nt[p]);
        snprintf(ds, sizeof ds, "/part_%d/triangle", p);
        data_item(o, dims, "Int", 4, h5, ds);
        fprintf(o, "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n");
        snprintf(dims, sizeof dims, "%zu 3", 3 * nt[p]);
        snprintf(ds, sizeof ds, "/part_%d/xyz_m", p);
        data_item(o, dims, "Float", 8, h5, ds);
        fprintf(o, "          </Geometry>\n"
                   "          <Attribute Name=\"part\" AttributeType=\"Scalar\" Center=\"Cell\">\n");
        snprintf(dims, sizeof dims, "%zu", nt[p]);
        snprintf(ds, sizeof ds, "/part_%d/part", p);
        data_item(o, dims, "Int", 4, h5, ds);
        fprintf(o, "          </Attribute>\n"
                   "          <Attribute Name=\"part_index\" AttributeType=\"Scalar\" "
                   "Center=\"Grid\">\n"
                   "            <DataItem Dimensions=\"1\" NumberType=\"Int\" Precision=\"4\" "
                   "Format=\"XML\">%d</DataItem>\n"
                   "          </Attribute>\n        </Grid>\n", p);
    }
    fprintf(o, "        <Grid Name=\"belt\" GridType=\"Uniform\">\n"
               "          <Topology TopologyType=\"Polyline\" NodesPerElement=\"%d\" "
               "NumberOfElements=\"1\">\n", nb + 1);
    snprintf(dims, sizeof dims, "1 %d", nb + 1);
    data_item(o, dims, "Int", 4, h5, "/belt/connectivity");
    fprintf(o, "          </Topology>\n          <Geometry GeometryType=\"XYZ\">\n");
    snprintf(dims, sizeof dims, "%d 3", nb + 1);
    data_item(o, dims, "Float", 8, h5, "/belt/xyz_m");
    fprintf(o, "          </Geometry>\n"
               "          <Attribute Name=\"tension_N\" AttributeType=\"Scalar\" Center=\"Node\">\n");
    snprintf(dims, sizeof dims, "%d", nb + 1);
    data_item(o, dims, "Float", 8, h5, "/belt/tension_N");
    fprintf(o, "          </Attribute>\n        </Grid>\n      </Grid>\n");
    if (fclose(o)) {
        free(buf);
        return NULL;
    }
    return buf;
}

static int write_xdmf(cpl_geom_out *g)
{
    char path[1100], tmp[1110];
    snprintf(path, sizeof path, "%s_geom.xdmf", g->prefix);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *o = fopen(tmp, "w");
    if (!o) return gfail(g, CPL_E_IO, "%s: cannot open for writing", tmp);
    xdmf_text_begin(o, "geometry", "Temporal");
    for (long i = 0; i < g->count; i++) fputs(g->step[i], o);
    xdmf_text_end(o);
    const int bad = ferror(o);
    if (fclose(o) || bad || atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        return gfail(g, CPL_E_IO, "%s: write failed", path);
    }
    return CPL_OK;
}

static hid_t untimed_group(hid_t f, const char *name)
{
    hid_t pl = H5Pcreate(H5P_GROUP_CREATE);
    if (pl >= 0) H5Pset_obj_track_times(pl, 0);
    hid_t g = H5Gcreate2(f, name, H5P_DEFAULT, pl >= 0 ? pl : H5P_DEFAULT, H5P_DEFAULT);
    if (pl >= 0) H5Pclose(pl);
    return g;
}

/* The snapshot's HDF5 file: per part with triangles a group part_K (attribute `name`; xyz_m
 * 3 n x 3, the vertices of every triangle in turn; triangle n x 3, their indices; part n, K
 * per triangle), and the group belt (xyz_m, tension_N, connectivity). */
static int write_h5(cpl_geom_out *g, const char *tmp, double t, const dem_ctx *d,
                    const size_t *nt, size_t nt_max, const double *belt, const double *ten)
{
    const int np = dem_part_count(d), nb = g->n_belt;
    double *xyz = malloc((9 * nt_max + 1) * sizeof *xyz);
    int *idx = malloc((3 * nt_max + (size_t)nb + 2) * sizeof *idx);
    int *pid = malloc((nt_max + 1) * sizeof *pid);
    hid_t f = xyz && idx && pid ? H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT) : -1;
    int e = f < 0;
    if (!e) {
        hid_t sp = H5Screate(H5S_SCALAR);
        hid_t a = H5Acreate2(f, "time_s", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
        e = a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &t) < 0;
        if (a >= 0) H5Aclose(a);
        H5Sclose(sp);
    }
    for (int p = 0; p < np && !e; p++) {
        if (!nt[p]) continue;
        const size_t n = nt[p];
        char gn[32];
        snprintf(gn, sizeof gn, "part_%d", p);
        hid_t gp = untimed_group(f, gn);
        e = gp < 0 || dem_part_get_triangles(d, p, xyz, n);
        for (size_t k = 0; k < 3 * n; k++) idx[k] = (int)k;
        for (size_t k = 0; k < n; k++) pid[k] = p;
        hsize_t d2[2] = {3 * n, 3}, t2[2] = {n, 3}, d1 = n;
        if (!e) e = write_ds(gp, "xyz_m", H5T_NATIVE_DOUBLE, 2, d2, xyz) ||
                    write_ds(gp, "triangle", H5T_NATIVE_INT, 2, t2, idx) ||
                    write_ds(gp, "part", H5T_NATIVE_INT, 1, &d1, pid);
        const char *name = "";
        dem_part_get_name(d, p, &name);
        if (!e && *name) { /* fixed-length string attribute: readable by h5dump and h5py */
            hid_t st = H5Tcopy(H5T_C_S1), sp = H5Screate(H5S_SCALAR);
            H5Tset_size(st, strlen(name) + 1);
            hid_t a = H5Acreate2(gp, "name", st, sp, H5P_DEFAULT, H5P_DEFAULT);
            e = a < 0 || H5Awrite(a, st, name) < 0;
            if (a >= 0) H5Aclose(a);
            H5Sclose(sp), H5Tclose(st);
        }
        if (gp >= 0) H5Gclose(gp);
    }
    if (!e) {
        hid_t gb = untimed_group(f, "belt");
        for (int k = 0; k <= nb; k++) idx[k] = k;
        hsize_t b2[2] = {(hsize_t)nb + 1, 3}, b1 = nb + 1, c2[2] = {1, (hsize_t)nb + 1};
        e = gb < 0 || write_ds(gb, "xyz_m", H5T_NATIVE_DOUBLE, 2, b2, belt) ||
            write_ds(gb, "tension_N", H5T_NATIVE_DOUBLE, 1, &b1, ten) ||
            write_ds(gb, "connectivity", H5T_NATIVE_INT, 2, c2, idx);
        if (gb >= 0) H5Gclose(gb);
    }
    if (f >= 0 && H5Fclose(f) < 0) e = 1;
    free(xyz), free(idx), free(pid);
    return e;
}

int cpl_geom_write(cpl_geom_out *g)
{
    dem_ctx *d = cpl_sim_get_dem(g->sim);
    drive_ctx *drv = cpl_sim_get_drive(g->sim);
    const int np = dem_part_count(d), nb = g->n_belt;
    size_t nt_max = 0;
    size_t *nt = malloc(((size_t)np + 1) * sizeof *nt);
    double *belt = malloc(3 * ((size_t)nb + 1) * sizeof *belt);
    double *ten = malloc(((size_t)nb + 1) * sizeof *ten);
    if (g->count == g->cap) {
        long cap = g->cap ? 2 * g->cap : 64;
        char **s = realloc(g->step, (size_t)cap * sizeof *s);
        if (s) g->step = s, g->cap = cap;
    }
    if (!nt || !belt || !ten || g->count == g->cap) {
        free(nt), free(belt), free(ten);
        return gfail(g, CPL_E_NOMEM, "geometry snapshot: out of memory");
    }
    for (int p = 0; p < np; p++) {
        if (dem_part_get_triangle_count(d, p, &nt[p])) {
            free(nt), free(belt), free(ten);
            return gfail(g, CPL_E_INTERNAL, "part %d", p);
        }
        if (nt[p] > nt_max) nt_max = nt[p];
    }
    /* belt: the pitch line through the buckets' attachment points is not enough (18 points);
     * sample the loop from the drive's tension grid positions along the nominal path, moved by
     * the leg deflections */
    const drive_params *P = drive_get_params(drv);
    const double r = P->drum_radius_m, H = P->head_height_m, L = 2 * H + 2 * M_PI * r;
    int nn = 0;
    drive_get_tension(drv, NULL, NULL, &nn);
    double *sT = malloc((nn + 1) * sizeof *sT), *TT = malloc((nn + 1) * sizeof *TT);
    if (sT && TT) drive_get_tension(drv, sT, TT, &nn);
    for (int i = 0; i <= nb; i++) {
        double s = L * (i % nb) / nb, pos[3], a, w = 0;
        cpl_path_eval(r, H, s, pos, &a, NULL);
        if (s > 0 && s < H) drive_get_deflection(drv, 0, pos[2], &w);
        else if (s > H + M_PI * r && s < 2 * H + M_PI * r) drive_get_deflection(drv, 1, pos[2], &w);
        belt[3 * i] = pos[0] + w, belt[3 * i + 1] = 0, belt[3 * i + 2] = pos[2];
        /* tension of the nearest node: the drive's s runs from the head-drum top in the
         * running direction; the nominal path here from the up-leg foot */
        double sd = fmod(s - (H + 0.5 * M_PI * r) + 2 * L, L), best = 1e30;
        ten[i] = 0;
        for (int k = 0; sT && TT && k < nn; k++) {
            double e = fabs(fmod(sT[k] - sd + 1.5 * L, L) - 0.5 * L);
            if (e < best) best = e, ten[i] = TT[k];
        }
    }
    free(sT), free(TT);
    const double t = dem_ctx_get_time(d);
    char path[1100], tmp[1110];
    snprintf(path, sizeof path, "%s_geom_%06ld.h5", g->prefix, g->count);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    int rc = CPL_OK;
    H5E_auto2_t fn;
    void *cd;
    H5Eget_auto2(H5E_DEFAULT, &fn, &cd);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    if (write_h5(g, tmp, t, d, nt, nt_max, belt, ten) || atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        rc = gfail(g, CPL_E_IO, "%s: write failed", path);
    }
    H5Eset_auto2(H5E_DEFAULT, fn, cd);
    char *x = rc ? NULL : step_xml(g, g->count, t, d, nt);
    free(nt), free(belt), free(ten);
    if (rc) return rc;
    if (!x) return gfail(g, CPL_E_NOMEM, "geometry snapshot: out of memory");
    g->step[g->count++] = x;
    return write_xdmf(g);
}

int cpl_geom_continue(cpl_geom_out *g, long n, const double *times)
{
    if (g->count || n < 0) return gfail(g, CPL_E_INPUT, "cpl_geom_continue on a series in use");
    const dem_ctx *d = cpl_sim_get_dem(g->sim);
    const int np = dem_part_count(d);
    size_t *nt = malloc(((size_t)np + 1) * sizeof *nt);
    char **s = malloc(((size_t)n + 64) * sizeof *s);
    int rc = nt && s ? CPL_OK : CPL_E_NOMEM;
    for (int p = 0; !rc && p < np; p++)
        if (dem_part_get_triangle_count(d, p, &nt[p])) rc = CPL_E_INTERNAL;
    if (!rc) g->step = s, g->cap = n + 64, s = NULL;
    for (long i = 0; !rc && i < n; i++) {
        g->step[i] = step_xml(g, i, times[i], d, nt);
        if (!g->step[i]) rc = CPL_E_NOMEM;
        else g->count = i + 1;
    }
    free(nt), free(s);
    if (rc) return gfail(g, rc, "geometry series: cannot continue (%s)", rc == CPL_E_NOMEM ? "out of memory" : "parts");
    return write_xdmf(g);
}
