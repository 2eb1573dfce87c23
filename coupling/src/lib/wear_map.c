/* Wear maps of the buckets (cpl/wear_map.h): the DEM's per-triangle Archard account
 * (dem/wear.h) summed over the buckets in the bucket frame, regions, CSV/JSON tables and a
 * PNG with two views. */
#include <cpl/wear_map.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <plplot.h>

#include <cpl/plot.h>

#include <cpl/sim.h>
#include <dem/ctx.h>
#include <dem/io.h>
#include <dem/part.h>
#include <dem/wear.h>
#include "atomic_file.h"
#include "err.h"

static const char *const region_names[CPL_WEAR_N_REGIONS] = {
    "lip", "front_inner", "front_outer", "bottom_inner", "bottom_outer", "back", "belt_side", "sides"};

const char *cpl_wear_region_name(int r)
{
    return r >= 0 && r < CPL_WEAR_N_REGIONS ? region_names[r] : "?";
}

/* The wear map is a value (cpl_wear_map), not an object: its functions return the message in
 * the caller's buffer err (cpl/wear_map.h); cpl_wear_run_output also records it in the sim. */
static int msg(char *err, size_t len, int rc, const char *fmt, ...)
{
    if (err && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, len, fmt, ap);
        va_end(ap);
    }
    return rc;
}

/* centroid c, unit normal n (from the counter-clockwise winding) and area of triangle t */
static double tri_geom(const double *v, const int *tri, size_t t, double c[3], double n[3])
{
    const double *a = v + 3 * tri[3 * t], *b = v + 3 * tri[3 * t + 1], *d = v + 3 * tri[3 * t + 2];
    double e1[3], e2[3];
    for (int k = 0; k < 3; k++) {
        e1[k] = b[k] - a[k], e2[k] = d[k] - a[k];
        c[k] = (a[k] + b[k] + d[k]) / 3;
    }
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++) n[k] = l > 0 ? n[k] / l : 0;
    return 0.5 * l;
}

int cpl_wear_classify(const double *vert, size_t nv, const int *tri, size_t nt, int *region)
{
    if (!vert || !tri || !region || nv < 3 || nt < 1) return CPL_E_INPUT;
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < 3 * nt; i++)
        if (tri[i] < 0 || (size_t)tri[i] >= nv) return CPL_E_INPUT;
    for (size_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) {
            lo[k] = fmin(lo[k], vert[3 * i + k]);
            hi[k] = fmax(hi[k], vert[3 * i + k]);
        }
    const double xm = 0.5 * (lo[0] + hi[0]), ym = 0.5 * (lo[1] + hi[1]),
                 zm = 0.5 * (lo[2] + hi[2]), hy = 0.5 * (hi[1] - lo[1]);
    const double cos25 = cos(25 * M_PI / 180);
    for (size_t t = 0; t < nt; t++) {
        double c[3], n[3];
        tri_geom(vert, tri, t, c, n);
        int r;
        if (n[2] > cos25 && c[2] > zm) /* rim */
            r = fabs(c[1] - ym) > 0.5 * hy ? CPL_WEAR_SIDES
                : c[0] > xm               ? CPL_WEAR_LIP
                                          : CPL_WEAR_BACK;
        else if (fabs(n[1]) > 0.9) r = CPL_WEAR_SIDES;
        else if (n[2] < -0.9) r = CPL_WEAR_BOTTOM_OUTER;
        else if (n[2] > 0.9) r = CPL_WEAR_BOTTOM_INNER;
        else if (c[0] > xm) r = n[0] > 0 ? CPL_WEAR_FRONT_OUTER : CPL_WEAR_FRONT_INNER;
        else r = n[0] < 0 ? CPL_WEAR_BELT_SIDE : CPL_WEAR_BACK;
        region[t] = r;
    }
    return CPL_OK;
}

void cpl_wear_map_free(cpl_wear_map *m)
{
    if (!m) return;
    free(m->region), free(m->area_m2), free(m->centroid_m), free(m->sliding_work_J);
    free(m->load_distance_N_m), free(m->worn_volume_m3);
    memset(m, 0, sizeof *m);
}

int cpl_wear_map_collect(dem_ctx *dem, const int *parts, int nparts, const double *vert,
                         size_t nv, const int *tri, size_t nt, cpl_wear_map *m, char *err,
                         size_t errlen)
{
    memset(m, 0, sizeof *m);
    m->nt = nt;
    m->region = malloc((nt + 1) * sizeof *m->region);
    m->area_m2 = malloc((nt + 1) * sizeof *m->area_m2);
    m->centroid_m = malloc((3 * nt + 1) * sizeof *m->centroid_m);
    m->sliding_work_J = calloc(nt + 1, sizeof *m->sliding_work_J);
    m->load_distance_N_m = calloc(nt + 1, sizeof *m->load_distance_N_m);
    m->worn_volume_m3 = calloc(nt + 1, sizeof *m->worn_volume_m3);
    double *W = malloc((3 * nt + 1) * sizeof *W), *L = W + nt, *V = W + 2 * nt;
    int rc = CPL_OK;
    if (!m->region || !m->area_m2 || !m->centroid_m || !m->sliding_work_J ||
        !m->load_distance_N_m || !m->worn_volume_m3 || !W)
        rc = msg(err, errlen, CPL_E_NOMEM, "wear map: out of memory (%zu triangles)", nt);
    else if (cpl_wear_classify(vert, nv, tri, nt, m->region))
        rc = msg(err, errlen, CPL_E_INPUT, "wear map: bad bucket mesh (%zu vertices, %zu "
                 "triangles)", nv, nt);
    for (size_t t = 0; !rc && t < nt; t++) {
        double n[3];
        m->area_m2[t] = tri_geom(vert, tri, t, m->centroid_m + 3 * t, n);
        m->region_area_m2[m->region[t]] += m->area_m2[t];
    }
    for (int k = 0; !rc && k < nparts; k++) {
        int on = 0;
        double kw, H;
        if (dem_part_get_wear_params(dem, parts[k], &on, &kw, &H) || !on ||
            dem_part_get_wear(dem, parts[k], W, L, NULL, V, nt)) {
            rc = msg(err, errlen, CPL_E_INPUT, "wear map: bucket part %d: %s", parts[k],
                     on ? dem_ctx_errmsg(dem) : "wear is not switched on");
            break;
        }
        if (k == 0) m->k_w = kw, m->hardness_Pa = H;
        for (size_t t = 0; t < nt; t++) {
            m->sliding_work_J[t] += W[t];
            m->load_distance_N_m[t] += L[t];
            m->worn_volume_m3[t] += V[t];
        }
        m->n_buckets++;
    }
    for (size_t t = 0; !rc && t < nt; t++) {
        const int r = m->region[t];
        m->region_work_J[r] += m->sliding_work_J[t];
        m->region_ld_N_m[r] += m->load_distance_N_m[t];
        m->region_volume_m3[r] += m->worn_volume_m3[t];
        m->total_work_J += m->sliding_work_J[t];
    }
    free(W);
    if (rc) cpl_wear_map_free(m);
    return rc;
}

double cpl_wear_map_region_intensity(const cpl_wear_map *m, int r)
{
    if (r < 0 || r >= CPL_WEAR_N_REGIONS || !(m->region_area_m2[r] > 0) || m->n_buckets < 1)
        return 0;
    return m->region_work_J[r] / (m->region_area_m2[r] * m->n_buckets);
}

static int finish(FILE *f, const char *tmp, const char *path, char *err, size_t errlen)
{
    const int bad = ferror(f) | (fclose(f) != 0);
    if (bad || atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        return msg(err, errlen, CPL_E_IO, "%s: cannot write", path);
    }
    return CPL_OK;
}

static int write_tables(const cpl_wear_map *m, const char *prefix, char *err, size_t errlen)
{
    char path[4096], tmp[4200];
    const double nb = m->n_buckets > 0 ? m->n_buckets : 1;
    /* per region, CSV */
    snprintf(path, sizeof path, "%s_wear_regions.csv", prefix);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (!f) return msg(err, errlen, CPL_E_IO, "%s: cannot open", tmp);
    fprintf(f, "region,area_m2,sliding_work_J,share_of_work,work_per_area_J_m2,"
               "load_distance_N_m,worn_volume_m3,worn_depth_m\n");
    for (int r = 0; r < CPL_WEAR_N_REGIONS; r++)
        fprintf(f, "%s,%.6e,%.6e,%.6f,%.6e,%.6e,%.6e,%.6e\n", region_names[r],
                m->region_area_m2[r], m->region_work_J[r],
                m->total_work_J > 0 ? m->region_work_J[r] / m->total_work_J : 0,
                cpl_wear_map_region_intensity(m, r), m->region_ld_N_m[r],
                m->region_volume_m3[r],
                m->region_area_m2[r] > 0 ? m->region_volume_m3[r] / (nb * m->region_area_m2[r])
                                         : 0);
    int rc = finish(f, tmp, path, err, errlen);
    if (rc) return rc;
    /* per region, JSON */
    snprintf(path, sizeof path, "%s_wear_regions.json", prefix);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if (!(f = fopen(tmp, "w"))) return msg(err, errlen, CPL_E_IO, "%s: cannot open", tmp);
    fprintf(f, "{\n  \"n_buckets\": %d,\n  \"k_w\": %.6e,\n  \"hardness_Pa\": %.6e,\n"
               "  \"total_sliding_work_J\": %.6e,\n  \"regions\": [\n",
            m->n_buckets, m->k_w, m->hardness_Pa, m->total_work_J);
    for (int r = 0; r < CPL_WEAR_N_REGIONS; r++)
        fprintf(f, "    {\"region\": \"%s\", \"area_m2\": %.6e, \"sliding_work_J\": %.6e, "
                   "\"share_of_work\": %.6f, \"work_per_area_J_m2\": %.6e, "
                   "\"load_distance_N_m\": %.6e, \"worn_volume_m3\": %.6e}%s\n",
                region_names[r], m->region_area_m2[r], m->region_work_J[r],
                m->total_work_J > 0 ? m->region_work_J[r] / m->total_work_J : 0,
                cpl_wear_map_region_intensity(m, r), m->region_ld_N_m[r],
                m->region_volume_m3[r], r + 1 < CPL_WEAR_N_REGIONS ? "," : "");
    fprintf(f, "  ]\n}\n");
    if ((rc = finish(f, tmp, path, err, errlen))) return rc;
    /* per triangle, CSV */
    snprintf(path, sizeof path, "%s_wear_triangles.csv", prefix);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if (!(f = fopen(tmp, "w"))) return msg(err, errlen, CPL_E_IO, "%s: cannot open", tmp);
    fprintf(f, "triangle,region,x_m,y_m,z_m,area_m2,sliding_work_J,load_distance_N_m,"
               "worn_volume_m3,worn_depth_m\n");
    for (size_t t = 0; t < m->nt; t++) {
        const double *c = m->centroid_m + 3 * t;
        fprintf(f, "%zu,%s,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e\n", t,
                region_names[m->region[t]], c[0], c[1], c[2], m->area_m2[t],
                m->sliding_work_J[t], m->load_distance_N_m[t], m->worn_volume_m3[t],
                m->area_m2[t] > 0 ? m->worn_volume_m3[t] / (nb * m->area_m2[t]) : 0);
    }
    return finish(f, tmp, path, err, errlen);
}

typedef struct {
    size_t t;
    double depth;
} order;

static int cmp_order(const void *a, const void *b)
{
    const double x = ((const order *)a)->depth, y = ((const order *)b)->depth;
    return (x > y) - (x < y);
}

/* One view: the triangles whose normal has a component > 0.05 along `view` (towards the
 * viewer), painted back to front, projected on the axes (ax, ay) of the bucket frame, in the
 * next subpage (plenv advances). Colour: sliding work per area, log scale up to qmax. */
static void view(const cpl_wear_map *m, const double *vert, const int *tri, int axis, int ax,
                 int ay, double qmax, order *o, const char *title, const char *xl,
                 const char *yl)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    size_t n = 0;
    for (size_t t = 0; t < m->nt; t++) {
        double c[3], nn[3];
        tri_geom(vert, tri, t, c, nn);
        if (nn[axis] <= 0.05) continue;
        o[n].t = t, o[n++].depth = c[axis];
        for (int k = 0; k < 3; k++) {
            const double *p = vert + 3 * tri[3 * t + k];
            lo[0] = fmin(lo[0], p[ax]), hi[0] = fmax(hi[0], p[ax]);
            lo[1] = fmin(lo[1], p[ay]), hi[1] = fmax(hi[1], p[ay]);
        }
    }
    if (!n) return;
    qsort(o, n, sizeof *o, cmp_order);
    plcol0(15);
    plenv(lo[0], hi[0], lo[1], hi[1], 1, 0);
    pllab(xl, yl, title);
    const double nb = m->n_buckets > 0 ? m->n_buckets : 1;
    for (size_t i = 0; i < n; i++) {
        const size_t t = o[i].t;
        PLFLT x[4], y[4];
        for (int k = 0; k < 3; k++) {
            const double *p = vert + 3 * tri[3 * t + k];
            x[k] = p[ax], y[k] = p[ay];
        }
        x[3] = x[0], y[3] = y[0];
        const double q = m->area_m2[t] > 0 ? m->sliding_work_J[t] / (nb * m->area_m2[t]) : 0;
        /* logarithmic over three decades below the maximum: the lip's work per area is several
         * times that of any face, a linear scale would leave the faces blank */
        plcol1(qmax > 0 && q > 1e-3 * qmax ? fmin(1, 1 + log10(q / qmax) / 3) : 0);
        plfill(3, x, y);
        plcol0(15);
        plline(4, x, y);
    }
}

static int write_png(const cpl_wear_map *m, const double *vert, const int *tri,
                     const char *prefix, char *err, size_t errlen)
{
    char path[4096], title[160];
    order *o = malloc((m->nt + 1) * sizeof *o);
    if (!o) return msg(err, errlen, CPL_E_NOMEM, "wear map: out of memory");
    const double nb = m->n_buckets > 0 ? m->n_buckets : 1;
    double qmax = 0;
    for (size_t t = 0; t < m->nt; t++)
        if (m->area_m2[t] > 0) qmax = fmax(qmax, m->sliding_work_J[t] / (nb * m->area_m2[t]));
    snprintf(path, sizeof path, "%s_wear_map.png", prefix);
    cpl_plot_page pg;
    if (cpl_plot_page_begin(&pg, path, 1200, 600, 2, 1, err, errlen)) {
        free(o);
        return CPL_E_IO;
    }
    /* colour map 1: white (no work) -> yellow -> red -> black (most) */
    PLFLT pos[4] = {0, 0.33, 0.67, 1}, rr[4] = {1, 1, 0.85, 0.1}, gg[4] = {1, 0.9, 0.1, 0},
          bb[4] = {1, 0.2, 0.05, 0};
    plscmap1l(1, 4, pos, rr, gg, bb, NULL);
    plschr(0, 0.8);
    snprintf(title, sizeof title, "into the bucket (inner faces, rim): max %.3g J/m#u2#d", qmax);
    view(m, vert, tri, 2, 1, 0, qmax, o, title, "y across the belt [m]",
         "x outward from the belt [m]");
    snprintf(title, sizeof title, "front wall, outside: per bucket (%d), log, 3 decades",
             m->n_buckets);
    view(m, vert, tri, 0, 1, 2, qmax, o, title, "y across the belt [m]",
         "z along the belt [m]");
    free(o);
    return cpl_plot_page_end(&pg, err, errlen);
}

int cpl_wear_map_write(const cpl_wear_map *m, const double *vert, const int *tri,
                       const char *prefix, int png, char *err, size_t errlen)
{
    if (!m || !m->nt || !prefix || !prefix[0])
        return msg(err, errlen, CPL_E_INPUT, "wear map: nothing to write");
    int rc = write_tables(m, prefix, err, errlen);
    if (!rc && png) rc = write_png(m, vert, tri, prefix, err, errlen);
    return rc;
}

static int run_output(cpl_sim *sim, int buckets, const double *vert, size_t nv, const int *tri,
                      size_t nt, const char *prefix, int png, cpl_wear_map *map, char *err,
                      size_t errlen)
{
    dem_ctx *dem = cpl_sim_get_dem(sim);
    int any = 0;
    for (int p = 0; p < dem_part_count(dem) && !any; p++)
        dem_part_get_wear_params(dem, p, &any, NULL, NULL);
    if (!any) return CPL_OK;
    if (dem_io_wear_write(dem, prefix))
        return msg(err, errlen, CPL_E_IO, "wear: %s", dem_ctx_errmsg(dem));
    if (!buckets) return CPL_OK;
    int nb = 0;
    while (!cpl_sim_get_bucket_part(sim, nb, &(int){0})) nb++;
    int *parts = malloc(((size_t)nb + 1) * sizeof *parts);
    if (!parts) return msg(err, errlen, CPL_E_NOMEM, "wear map: out of memory");
    for (int k = 0; k < nb; k++) cpl_sim_get_bucket_part(sim, k, &parts[k]);
    cpl_wear_map m;
    int rc = cpl_wear_map_collect(dem, parts, nb, vert, nv, tri, nt, &m, err, errlen);
    free(parts);
    if (!rc) rc = cpl_wear_map_write(&m, vert, tri, prefix, png, err, errlen);
    if (!rc && map) *map = m;
    else if (!rc) cpl_wear_map_free(&m);
    return rc;
}

/* The run's wear outputs; a failure is also the sim's (cpl_sim_errmsg and its handler). */
int cpl_wear_run_output(cpl_sim *sim, int buckets, const double *vert, size_t nv,
                        const int *tri, size_t nt, const char *prefix, int png,
                        cpl_wear_map *map, char *err, size_t errlen)
{
    char local[1024] = "";
    char *e = err && errlen ? err : local;
    const size_t el = err && errlen ? errlen : sizeof local;
    int rc = run_output(sim, buckets, vert, nv, tri, nt, prefix, png, map, e, el);
    if (rc) CPL_FAIL(cpl_sim_err_(sim), rc, "%s", e);
    return rc;
}

int cpl_wear_reset_all(dem_ctx *dem)
{
    for (int p = 0; p < dem_part_count(dem); p++) {
        int on = 0;
        if (!dem_part_get_wear_params(dem, p, &on, NULL, NULL) && on &&
            dem_part_reset_wear(dem, p))
            return CPL_E_INPUT;
    }
    return CPL_OK;
}
