/* Triangle meshes: validation, topology (edge neighbours, merge flags) and the closest point
 * of a triangle to a point. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "part/part_impl.h"

typedef struct {
    uint32_t lo, hi, t;
    unsigned char k, fwd; /* edge k of triangle t; fwd: traversed lo -> hi */
} edge_rec;

static int cmp_edge(const void *pa, const void *pb)
{
    const edge_rec *a = pa, *b = pb;
    if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
    if (a->t != b->t) return a->t < b->t ? -1 : 1;
    return a->k < b->k ? -1 : a->k > b->k;
}

static edge_rec *edges_sorted(const dTriIndex *tri, size_t nt)
{
    edge_rec *e = malloc(3 * nt * sizeof *e);
    if (!e) return NULL;
    for (size_t t = 0; t < nt; t++)
        for (int k = 0; k < 3; k++) {
            uint32_t a = tri[3 * t + k], b = tri[3 * t + (k + 1) % 3];
            edge_rec *r = &e[3 * t + k];
            r->lo = a < b ? a : b;
            r->hi = a < b ? b : a;
            r->t = (uint32_t)t;
            r->k = (unsigned char)k;
            r->fwd = a < b;
        }
    qsort(e, 3 * nt, sizeof *e, cmp_edge);
    return e;
}

static void sub3(const double *a, const double *b, double *c)
{
    c[0] = a[0] - b[0];
    c[1] = a[1] - b[1];
    c[2] = a[2] - b[2];
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double *c)
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void line_suffix(char *buf, size_t n, const long *line, size_t t)
{
    if (line) snprintf(buf, n, " (line %ld)", line[t]);
    else buf[0] = '\0';
}

int dem_mesh_check(dem_ctx *ctx, const char *where, const double *vert, size_t nv,
                   const int *tri, size_t nt, const long *line)
{
    char ln[32];
    if (nt == 0) return DEM_FAIL(ctx, DEM_E_INPUT, "%s: the mesh has no triangles", where);
    if (nt > 0x3fffffffu || nv > 0x7fffffffu)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %zu triangles, %zu vertices: too many", where,
                        nt, nv);
    for (size_t t = 0; t < nt; t++) {
        line_suffix(ln, sizeof ln, line, t);
        for (int k = 0; k < 3; k++) {
            int v = tri[3 * t + k];
            if (v < 0 || (size_t)v >= nv)
                return DEM_FAIL(ctx, DEM_E_INPUT,
                                "%s: triangle %zu%s: vertex index %d out of range [0, %zu)",
                                where, t, ln, v, nv);
            const double *p = vert + 3 * (size_t)v;
            if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]))
                return DEM_FAIL(ctx, DEM_E_INPUT,
                                "%s: triangle %zu%s: vertex %d is not finite (%g, %g, %g)", where,
                                t, ln, k + 1, p[0], p[1], p[2]);
        }
        const int a = tri[3 * t], b = tri[3 * t + 1], c = tri[3 * t + 2];
        if (a == b || b == c || a == c)
            return DEM_FAIL(ctx, DEM_E_INPUT,
                            "%s: triangle %zu%s: degenerate (a vertex is repeated)", where, t,
                            ln);
        double e1[3], e2[3], e3[3], nn[3];
        sub3(vert + 3 * b, vert + 3 * a, e1);
        sub3(vert + 3 * c, vert + 3 * a, e2);
        sub3(vert + 3 * c, vert + 3 * b, e3);
        cross3(e1, e2, nn);
        double l2 = fmax(dot3(e1, e1), fmax(dot3(e2, e2), dot3(e3, e3)));
        /* zero area relative to its size: 2*area <= 1e-12 * longest edge^2 */
        if (!(sqrt(dot3(nn, nn)) > 1e-12 * l2))
            return DEM_FAIL(ctx, DEM_E_INPUT, "%s: triangle %zu%s: degenerate (zero area)",
                            where, t, ln);
    }
    dTriIndex *ti = malloc(3 * nt * sizeof *ti);
    if (!ti) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", where);
    for (size_t k = 0; k < 3 * nt; k++) ti[k] = (dTriIndex)tri[k];
    edge_rec *e = edges_sorted(ti, nt);
    free(ti);
    if (!e) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", where);
    int rc = DEM_OK;
    for (size_t s = 0; s < 3 * nt && rc == DEM_OK;) {
        size_t q = s + 1;
        while (q < 3 * nt && e[q].lo == e[s].lo && e[q].hi == e[s].hi) q++;
        if (q - s > 2) {
            line_suffix(ln, sizeof ln, line, e[s + 2].t);
            rc = DEM_FAIL(ctx, DEM_E_INPUT,
                          "%s: triangle %u%s: non-manifold edge (vertices %u-%u) shared by %zu "
                          "triangles (%u, %u, %u, ...)",
                          where, e[s + 2].t, ln, e[s].lo, e[s].hi, q - s, e[s].t, e[s + 1].t,
                          e[s + 2].t);
        } else if (q - s == 2 && e[s].fwd == e[s + 1].fwd) {
            line_suffix(ln, sizeof ln, line, e[s + 1].t);
            rc = DEM_FAIL(ctx, DEM_E_INPUT,
                          "%s: triangle %u%s: orientation inconsistent with triangle %u (both "
                          "run along edge %u-%u the same way)",
                          where, e[s + 1].t, ln, e[s].t, e[s].lo, e[s].hi);
        }
        s = q;
    }
    free(e);
    return rc;
}

int dem_mesh_topology(dem_part_rec *rec)
{
    const size_t nt = rec->nt;
    rec->tri_n = malloc(3 * nt * sizeof *rec->tri_n);
    rec->nbr = malloc(3 * nt * sizeof *rec->nbr);
    rec->join = malloc(3 * nt);
    if (!rec->tri_n || !rec->nbr || !rec->join) return DEM_E_NOMEM;
    for (size_t t = 0; t < nt; t++) {
        const double *a = rec->vert + 3 * rec->tri[3 * t], *b = rec->vert + 3 * rec->tri[3 * t + 1],
                     *c = rec->vert + 3 * rec->tri[3 * t + 2];
        double e1[3], e2[3], n[3];
        sub3(b, a, e1);
        sub3(c, a, e2);
        cross3(e1, e2, n);
        double l = sqrt(dot3(n, n));
        for (int k = 0; k < 3; k++) rec->tri_n[3 * t + k] = n[k] / l;
    }
    for (size_t k = 0; k < 3 * nt; k++) rec->nbr[k] = -1;
    edge_rec *e = edges_sorted(rec->tri, nt);
    if (!e) return DEM_E_NOMEM;
    for (size_t s = 0; s + 1 < 3 * nt; s++)
        if (e[s].lo == e[s + 1].lo && e[s].hi == e[s + 1].hi) {
            rec->nbr[3 * e[s].t + e[s].k] = (int32_t)e[s + 1].t;
            rec->nbr[3 * e[s + 1].t + e[s + 1].k] = (int32_t)e[s].t;
        }
    free(e);
    dem_mesh_join_flags(rec);
    return DEM_OK;
}

/* Two triangles sharing an edge form one smooth patch for a sphere when their normals differ
 * by less than the smooth angle, or when the edge is convex (the neighbour falls away behind
 * the triangle's plane): then the closest point over both is the true closest point of the
 * surface, and one contact is right. At a concave edge sharper than the smooth angle (an inner
 * corner) a sphere can press on both faces at once, so each keeps its own contact. The test
 * relies on the consistent orientation that dem_mesh_check enforces. */
void dem_mesh_join_flags(dem_part_rec *rec)
{
    const double cs = cos(rec->smooth_angle) - 1e-12;
    for (size_t t = 0; t < rec->nt; t++)
        for (int k = 0; k < 3; k++) {
            int32_t u = rec->nbr[3 * t + k];
            unsigned char j = 0;
            if (u >= 0) {
                const double *nt_ = rec->tri_n + 3 * t, *nu = rec->tri_n + 3 * (size_t)u;
                if (dot3(nt_, nu) >= cs) {
                    j = 1;
                } else {
                    /* vertex of u not on the shared edge */
                    const dTriIndex *tu = rec->tri + 3 * (size_t)u;
                    dTriIndex a = rec->tri[3 * t + k], b = rec->tri[3 * t + (k + 1) % 3], o = tu[0];
                    for (int m = 0; m < 3; m++)
                        if (tu[m] != a && tu[m] != b) o = tu[m];
                    double d[3];
                    sub3(rec->vert + 3 * o, rec->vert + 3 * a, d);
                    j = dot3(d, nt_) < 0.0;
                }
            }
            rec->join[3 * t + k] = j;
        }
}

/* Closest point of a triangle to p: classify p against the Voronoi regions of the vertices,
 * edges and face using barycentric parameters (the standard construction, e.g. Ericson 2005,
 * Real-Time Collision Detection, sec. 5.1.5). */
void dem_closest_on_triangle(const double p[3], const double a[3], const double b[3],
                             const double c[3], double q[3])
{
    double ab[3], ac[3], ap[3], bp[3], cp[3];
    sub3(b, a, ab);
    sub3(c, a, ac);
    sub3(p, a, ap);
    const double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) {
        memcpy(q, a, 3 * sizeof *q);
        return;
    }
    sub3(p, b, bp);
    const double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) {
        memcpy(q, b, 3 * sizeof *q);
        return;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
        const double v = d1 / (d1 - d3);
        for (int k = 0; k < 3; k++) q[k] = a[k] + v * ab[k];
        return;
    }
    sub3(p, c, cp);
    const double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) {
        memcpy(q, c, 3 * sizeof *q);
        return;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
        const double w = d2 / (d2 - d6);
        for (int k = 0; k < 3; k++) q[k] = a[k] + w * ac[k];
        return;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        for (int k = 0; k < 3; k++) q[k] = b[k] + w * (c[k] - b[k]);
        return;
    }
    const double den = 1.0 / (va + vb + vc);
    const double v = vb * den, w = vc * den;
    for (int k = 0; k < 3; k++) q[k] = a[k] + ab[k] * v + ac[k] * w;
}
