/* Bucket volume vs fill level from the bucket's closed surface mesh.
 *
 * Model. The bucket is a thick-walled cup: its mesh bounds the material. The plane x . up = c
 * cuts the material in closed, oriented loops (each triangle crossing the plane gives one
 * segment, oriented so that the material lies on its left). A loop with positive signed area
 * is an outer boundary, one with negative area a hole; the holes are the interior (the water
 * surface) at that level, A(c). The volume below the fill level h is V(h) = int A(c) dc from the
 * bottom (Cavalieri). The book (Gelnar & Zegzulka 2019, ch. 4, eq 4.1) takes the bucket's water
 * volume V_k from CAD; this is that volume, computed from the mesh the DEM uses.
 *
 * Why cross-sections and not the divergence theorem on the clipped interior: the interior of
 * a cup is not a closed surface of the mesh (the open top has no faces, and the inner faces are
 * not told apart from the outer ones in an STL), whereas the holes of a cross-section are found
 * from the mesh alone, for any orientation of the fill plane.
 *
 * Exactness. Between two consecutive vertex levels every loop vertex moves linearly with c, so
 * each loop's area is a quadratic in c; two-point Gauss-Legendre quadrature (exact to degree 3)
 * on each such interval gives V exactly up to round-off, and its nodes lie strictly inside the
 * interval, where no face lies in the plane.
 *
 * Loops are not traced: triangles crossing the plane are joined (union-find) across the mesh
 * edges the plane crosses, and the shoelace terms of their segments are summed per component
 * (a closed loop's sum does not depend on the segment order). Crossing points are computed from
 * the edge's lower-index vertex so that both triangles of an edge get the same point.
 *
 * Assumptions: the mesh is closed and consistently oriented (either way: an inward mesh is
 * handled by the sign of its volume); no material island stands inside the interior (its area
 * would count as interior); the interior is the region enclosed by the walls at each level, so
 * a pocket that cannot be reached from the opening still counts. */
#include <mdl/bucket_volume.h>

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#define N_GRID 256  /* uniform table intervals between floor and brim */
#define N_SLICE 200 /* precomputed cross-sections for the inside test */

struct mdl_bucket_volume {
    size_t nv, nt;
    double *p;     /* vertices in the (e1, e2, up) frame: (a, b, c) */
    int *tri;
    int *nbr;      /* triangle across edge e of triangle t (edge e: vertex e -> e+1) */
    double sign;   /* +1 outward mesh, -1 inward */
    double e1[3], e2[3], up[3];
    double ext;    /* size of the mesh (largest extent) [m] */
    size_t nlev;
    double *lev;   /* sorted distinct vertex levels */
    double *Vlev;  /* exact V at each vertex level */
    double floor_c, brim_c, Vk;
    size_t ntab;
    double *htab, *Vtab;
    gsl_spline *sV; /* V(h) */
    gsl_spline *sh; /* h(V) */
    double slice_dc;
    size_t *slice_off; /* N_SLICE + 1 offsets into slice_seg (in segments) */
    double *slice_seg; /* 4 per segment: a0 b0 a1 b1, hole loops only */
};

static void cross3(const double *u, const double *v, double *w)
{
    w[0] = u[1] * v[2] - u[2] * v[1];
    w[1] = u[2] * v[0] - u[0] * v[2];
    w[2] = u[0] * v[1] - u[1] * v[0];
}

static int uf_find(int *par, int i)
{
    while (par[i] != i) {
        par[i] = par[par[i]];
        i = par[i];
    }
    return i;
}

/* Crossing point of the plane c with the edge (i, j), from the lower-index vertex. */
static void edge_point(const mdl_bucket_volume *bv, int i, int j, double c, double q[2])
{
    if (i > j) {
        int t = i;
        i = j;
        j = t;
    }
    const double *pi = bv->p + 3 * i, *pj = bv->p + 3 * j;
    const double s = (c - pi[2]) / (pj[2] - pi[2]);
    q[0] = pi[0] + s * (pj[0] - pi[0]);
    q[1] = pi[1] + s * (pj[1] - pi[1]);
}

/* The oriented segment of triangle t at level c (t must cross c, c at no vertex level). */
static void tri_segment(const mdl_bucket_volume *bv, int t, double c, double P[2], double Q[2])
{
    const int *v = bv->tri + 3 * t;
    int got = 0;
    for (int e = 0; e < 3; e++) {
        const int i = v[e], j = v[(e + 1) % 3];
        if ((bv->p[3 * i + 2] > c) == (bv->p[3 * j + 2] > c)) continue;
        edge_point(bv, i, j, c, got ? Q : P);
        got++;
    }
    /* material on the left: the segment runs along up x n (n the outward normal) */
    const double *p0 = bv->p + 3 * v[0], *p1 = bv->p + 3 * v[1], *p2 = bv->p + 3 * v[2];
    double d1[3], d2[3], n[3];
    for (int k = 0; k < 3; k++) d1[k] = p1[k] - p0[k], d2[k] = p2[k] - p0[k];
    cross3(d1, d2, n);
    const double dir = bv->sign * ((Q[0] - P[0]) * -n[1] + (Q[1] - P[1]) * n[0]);
    if (dir < 0) {
        double s0 = P[0], s1 = P[1];
        P[0] = Q[0], P[1] = Q[1], Q[0] = s0, Q[1] = s1;
    }
}

/* Interior (hole) area at level c, which must lie at no vertex level. Workspace: par and area,
 * nt each. With seg != NULL, the hole segments are appended there (4 doubles each; room for nt
 * segments) and *nseg counts them. */
static double section(const mdl_bucket_volume *bv, double c, int *par, double *area, double *seg,
                      size_t *nseg)
{
    const int nt = (int)bv->nt;
    for (int t = 0; t < nt; t++) {
        const int *v = bv->tri + 3 * t;
        const int s0 = bv->p[3 * v[0] + 2] > c, s1 = bv->p[3 * v[1] + 2] > c,
                  s2 = bv->p[3 * v[2] + 2] > c;
        par[t] = (s0 == s1 && s1 == s2) ? -1 : t;
        area[t] = 0;
    }
    for (int t = 0; t < nt; t++) {
        if (par[t] < 0) continue;
        const int *v = bv->tri + 3 * t;
        for (int e = 0; e < 3; e++) {
            if ((bv->p[3 * v[e] + 2] > c) == (bv->p[3 * v[(e + 1) % 3] + 2] > c)) continue;
            const int a = uf_find(par, t), b = uf_find(par, bv->nbr[3 * t + e]);
            if (a != b) par[a < b ? b : a] = a < b ? a : b;
        }
    }
    for (int t = 0; t < nt; t++) {
        if (par[t] < 0) continue;
        double P[2], Q[2];
        tri_segment(bv, t, c, P, Q);
        area[uf_find(par, t)] += 0.5 * (P[0] * Q[1] - Q[0] * P[1]);
    }
    /* a loop of negative area is a hole; round-off alone gives |area| ~ 1e-16 ext^2 */
    const double tiny = 1e-12 * bv->ext * bv->ext;
    double hole = 0;
    for (int t = 0; t < nt; t++)
        if (par[t] == t && area[t] < -tiny) hole -= area[t];
    if (seg) {
        *nseg = 0;
        for (int t = 0; t < nt; t++) {
            if (par[t] < 0 || !(area[uf_find(par, t)] < -tiny)) continue;
            double *s = seg + 4 * (*nseg)++;
            tri_segment(bv, t, c, s, s + 2);
        }
    }
    return hole;
}

/* int A dc over [c0, c1] inside one vertex interval: two-point Gauss-Legendre. */
static double gauss(const mdl_bucket_volume *bv, double c0, double c1, int *par, double *area)
{
    if (!(c1 > c0)) return 0;
    const double m = 0.5 * (c0 + c1), hw = 0.5 * (c1 - c0), g = hw / sqrt(3.0);
    return hw * (section(bv, m - g, par, area, NULL, NULL) +
                 section(bv, m + g, par, area, NULL, NULL));
}

/* index i of the vertex interval [lev[i], lev[i+1]) holding c (lev[0] <= c < lev[nlev-1]) */
static size_t interval_of(const mdl_bucket_volume *bv, double c)
{
    size_t lo = 0, hi = bv->nlev - 1;
    while (hi - lo > 1) {
        const size_t mid = (lo + hi) / 2;
        if (bv->lev[mid] <= c) lo = mid;
        else hi = mid;
    }
    return lo;
}

static double exact_V(const mdl_bucket_volume *bv, double c, int *par, double *area)
{
    if (c <= bv->floor_c) return 0;
    if (c >= bv->brim_c) return bv->Vk;
    const size_t i = interval_of(bv, c);
    return bv->Vlev[i] + gauss(bv, bv->lev[i], c, par, area);
}

typedef struct {
    int a, b, t, e;
} edge_rec;

static int edge_cmp(const void *x, const void *y)
{
    const edge_rec *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    if (p->b != q->b) return p->b < q->b ? -1 : 1;
    return (p->t > q->t) - (p->t < q->t);
}

static int dbl_cmp(const void *x, const void *y)
{
    const double p = *(const double *)x, q = *(const double *)y;
    return (p > q) - (p < q);
}

/* sorted distinct values of x[0..n) merged within tol; returns the count */
static size_t unique_sorted(double *x, size_t n, double tol)
{
    if (!n) return 0;
    qsort(x, n, sizeof *x, dbl_cmp);
    size_t m = 1;
    for (size_t i = 1; i < n; i++)
        if (x[i] - x[m - 1] > tol) x[m++] = x[i];
    return m;
}

void mdl_bucket_volume_free(mdl_bucket_volume **pbv)
{
    if (!pbv || !*pbv) return;
    mdl_bucket_volume *bv = *pbv;
    free(bv->p);
    free(bv->tri);
    free(bv->nbr);
    free(bv->lev);
    free(bv->Vlev);
    free(bv->htab);
    free(bv->Vtab);
    if (bv->sV) gsl_spline_free(bv->sV);
    if (bv->sh) gsl_spline_free(bv->sh);
    free(bv->slice_off);
    free(bv->slice_seg);
    free(bv);
    *pbv = NULL;
}

/* Edge adjacency; MDL_E_INPUT unless every edge has exactly two triangles traversing it in
 * opposite directions. */
static int build_adjacency(mdl_ctx *ctx, mdl_bucket_volume *bv)
{
    const size_t ne = 3 * bv->nt;
    edge_rec *E = malloc(ne * sizeof *E);
    bv->nbr = malloc(ne * sizeof *bv->nbr);
    if (!E || !bv->nbr) {
        free(E);
        return MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory (%zu triangles)", bv->nt);
    }
    for (size_t t = 0; t < bv->nt; t++)
        for (int e = 0; e < 3; e++) {
            const int i = bv->tri[3 * t + e], j = bv->tri[3 * t + (e + 1) % 3];
            E[3 * t + e] = (edge_rec){i < j ? i : j, i < j ? j : i, (int)t, e};
        }
    qsort(E, ne, sizeof *E, edge_cmp);
    int rc = MDL_OK;
    for (size_t k = 0; k < ne && !rc;) {
        size_t m = k + 1;
        while (m < ne && E[m].a == E[k].a && E[m].b == E[k].b) m++;
        if (m - k != 2) {
            rc = MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: mesh not closed: edge (%d, %d) has "
                          "%zu triangles (must be 2)", E[k].a, E[k].b, m - k);
            break;
        }
        const edge_rec *p = &E[k], *q = &E[k + 1];
        const int dp = bv->tri[3 * p->t + p->e], dq = bv->tri[3 * q->t + q->e];
        if (dp == dq) {
            rc = MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: mesh not consistently oriented: "
                          "triangles %d and %d run the same way along edge (%d, %d)", p->t, q->t,
                          p->a, p->b);
            break;
        }
        bv->nbr[3 * p->t + p->e] = q->t;
        bv->nbr[3 * q->t + q->e] = p->t;
        k = m;
    }
    free(E);
    return rc;
}

int mdl_bucket_volume_create(mdl_ctx *ctx, const double *vert, size_t nv, const int *tri,
                             size_t nt, const double up[3], mdl_bucket_volume **out)
{
    *out = NULL;
    if (!vert || !tri || nv < 4 || nt < 4)
        return MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: mesh of %zu vertices and %zu "
                        "triangles: a closed mesh needs at least 4 of each", nv, nt);
    if (nt > (size_t)(INT_MAX / 3))
        return MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: %zu triangles: too many", nt);
    const double un = sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    if (!(un > 0) || !isfinite(un))
        return MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: up = (%g, %g, %g): must be a non-zero "
                        "vector", up[0], up[1], up[2]);
    for (size_t k = 0; k < 3 * nt; k++)
        if (tri[k] < 0 || (size_t)tri[k] >= nv)
            return MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: triangle %zu names vertex %d (mesh "
                            "has %zu)", k / 3, tri[k], nv);
    for (size_t k = 0; k < 3 * nv; k++)
        if (!isfinite(vert[k]))
            return MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: vertex %zu is not finite", k / 3);
    mdl_bucket_volume *bv = calloc(1, sizeof *bv);
    if (!bv) return MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory");
    bv->nv = nv, bv->nt = nt;
    /* frame (e1, e2, up), right-handed so that orientation is kept */
    for (int k = 0; k < 3; k++) bv->up[k] = up[k] / un;
    const double *u = bv->up;
    double ax[3] = {0, 0, 0};
    const int imin = fabs(u[0]) <= fabs(u[1]) && fabs(u[0]) <= fabs(u[2]) ? 0
                     : fabs(u[1]) <= fabs(u[2])                         ? 1
                                                                        : 2;
    ax[imin] = 1;
    cross3(u, ax, bv->e1);
    const double n1 = sqrt(bv->e1[0] * bv->e1[0] + bv->e1[1] * bv->e1[1] + bv->e1[2] * bv->e1[2]);
    for (int k = 0; k < 3; k++) bv->e1[k] /= n1;
    cross3(u, bv->e1, bv->e2);
    bv->p = malloc(3 * nv * sizeof *bv->p);
    bv->tri = malloc(3 * nt * sizeof *bv->tri);
    bv->lev = malloc(nv * sizeof *bv->lev);
    int *par = malloc(nt * sizeof *par);
    double *area = malloc(nt * sizeof *area);
    int rc = MDL_OK;
    if (!bv->p || !bv->tri || !bv->lev || !par || !area) {
        rc = MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory");
        goto done;
    }
    memcpy(bv->tri, tri, 3 * nt * sizeof *tri);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < nv; i++) {
        const double *x = vert + 3 * i;
        double *q = bv->p + 3 * i;
        q[0] = x[0] * bv->e1[0] + x[1] * bv->e1[1] + x[2] * bv->e1[2];
        q[1] = x[0] * bv->e2[0] + x[1] * bv->e2[1] + x[2] * bv->e2[2];
        q[2] = x[0] * u[0] + x[1] * u[1] + x[2] * u[2];
        for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], q[k]), hi[k] = fmax(hi[k], q[k]);
        bv->lev[i] = q[2];
    }
    bv->ext = fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
    if (!(bv->ext > 0)) {
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: all vertices coincide");
        goto done;
    }
    if ((rc = build_adjacency(ctx, bv))) goto done;
    /* orientation from the signed volume (divergence theorem: V = sum (p0 . (p1 x p2)) / 6) */
    double vol = 0;
    for (size_t t = 0; t < nt; t++) {
        const double *p0 = bv->p + 3 * tri[3 * t], *p1 = bv->p + 3 * tri[3 * t + 1],
                     *p2 = bv->p + 3 * tri[3 * t + 2];
        double w[3];
        cross3(p1, p2, w);
        vol += (p0[0] * w[0] + p0[1] * w[1] + p0[2] * w[2]) / 6;
    }
    if (!(fabs(vol) > 1e-12 * bv->ext * bv->ext * bv->ext)) {
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: mesh encloses no volume (%g m^3)", vol);
        goto done;
    }
    bv->sign = vol > 0 ? 1 : -1;
    /* vertex levels and the exact V at each */
    const double tol = 1e-12 * bv->ext;
    bv->nlev = unique_sorted(bv->lev, nv, tol);
    bv->Vlev = calloc(bv->nlev, sizeof *bv->Vlev);
    if (!bv->Vlev) {
        rc = MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory");
        goto done;
    }
    size_t ifl = bv->nlev, ibr = bv->nlev; /* first interval with interior, top of its run */
    const double tinyA = 1e-10 * bv->ext * bv->ext;
    for (size_t i = 0; i + 1 < bv->nlev; i++) {
        const double c0 = bv->lev[i], c1 = bv->lev[i + 1];
        const double mid = section(bv, 0.5 * (c0 + c1), par, area, NULL, NULL);
        const int has = mid > tinyA;
        if (has && ifl == bv->nlev) ifl = i;
        if (ifl < bv->nlev && ibr == bv->nlev && !has) ibr = i; /* the run ended at lev[i] */
        const double dV = (ifl < bv->nlev && ibr == bv->nlev) ? gauss(bv, c0, c1, par, area) : 0;
        bv->Vlev[i + 1] = bv->Vlev[i] + dV;
    }
    if (ifl == bv->nlev) {
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: the mesh has no interior at any level "
                      "along up = (%g, %g, %g) (a solid, or the bucket upside down?)", u[0], u[1],
                      u[2]);
        goto done;
    }
    if (ifl == 0) {
        /* interior at the lowest vertex level: nothing closes it below (a cup upside down) */
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "bucket volume: the interior is open at the bottom along "
                      "up = (%g, %g, %g): is the bucket upside down?", u[0], u[1], u[2]);
        goto done;
    }
    if (ibr == bv->nlev) ibr = bv->nlev - 1;
    bv->floor_c = bv->lev[ifl];
    bv->brim_c = bv->lev[ibr];
    bv->Vk = bv->Vlev[ibr];
    /* table: the vertex levels in [floor, brim] and a uniform grid */
    bv->htab = malloc((N_GRID + 1 + bv->nlev) * sizeof *bv->htab);
    bv->Vtab = malloc((N_GRID + 1 + bv->nlev) * sizeof *bv->Vtab);
    if (!bv->htab || !bv->Vtab) {
        rc = MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory");
        goto done;
    }
    size_t n = 0;
    for (int k = 0; k <= N_GRID; k++)
        bv->htab[n++] = bv->floor_c + (bv->brim_c - bv->floor_c) * k / N_GRID;
    for (size_t i = ifl; i <= ibr; i++) bv->htab[n++] = bv->lev[i];
    n = unique_sorted(bv->htab, n, 1e-9 * bv->ext);
    bv->ntab = n;
    for (size_t i = 0; i < n; i++) bv->Vtab[i] = exact_V(bv, bv->htab[i], par, area);
    bv->Vtab[0] = 0, bv->Vtab[n - 1] = bv->Vk; /* the ends by definition */
    /* the inputs are made valid above (strictly increasing levels and volumes, n >= 3), so
     * GSL's handler is not called; the command turns it off for the rest (docs/style.md §3) */
    bv->sV = gsl_spline_alloc(gsl_interp_steffen, n);
    bv->sh = gsl_spline_alloc(gsl_interp_steffen, n);
    if (!bv->sV || !bv->sh) {
        rc = MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory (spline)");
        goto done;
    }
    int grc = gsl_spline_init(bv->sV, bv->htab, bv->Vtab, n);
    /* V rises strictly between floor and brim (A > 0 there), so h(V) is a function */
    for (size_t i = 0; i + 1 < n && !grc; i++)
        if (!(bv->Vtab[i + 1] > bv->Vtab[i])) grc = GSL_EINVAL;
    if (!grc) grc = gsl_spline_init(bv->sh, bv->Vtab, bv->htab, n);
    if (grc) {
        rc = MDL_FAIL(ctx, MDL_E_INTERNAL, "bucket volume: spline of V(h): %s",
                      gsl_strerror(grc));
        goto done;
    }
    /* cross-sections for the inside test */
    bv->slice_dc = (bv->brim_c - bv->floor_c) / N_SLICE;
    bv->slice_off = malloc((N_SLICE + 1) * sizeof *bv->slice_off);
    double *seg = malloc(4 * nt * sizeof *seg);
    size_t cap = 4 * nt, used = 0;
    bv->slice_seg = malloc(cap * sizeof *bv->slice_seg);
    if (!bv->slice_off || !seg || !bv->slice_seg) {
        free(seg);
        rc = MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory (slices)");
        goto done;
    }
    for (int j = 0; j < N_SLICE; j++) {
        double c = bv->floor_c + (j + 0.5) * bv->slice_dc;
        /* off a vertex level by a hair (the cross-section is degenerate there) */
        const size_t i = interval_of(bv, c);
        if (c - bv->lev[i] < tol) c = bv->lev[i] + 1e-9 * bv->ext;
        size_t ns = 0;
        section(bv, c, par, area, seg, &ns);
        if (used + 4 * ns > cap) {
            while (used + 4 * ns > cap) cap *= 2;
            double *q = realloc(bv->slice_seg, cap * sizeof *q);
            if (!q) {
                free(seg);
                rc = MDL_FAIL(ctx, MDL_E_NOMEM, "bucket volume: out of memory (slices)");
                goto done;
            }
            bv->slice_seg = q;
        }
        bv->slice_off[j] = used / 4;
        memcpy(bv->slice_seg + used, seg, 4 * ns * sizeof *seg);
        used += 4 * ns;
    }
    bv->slice_off[N_SLICE] = used / 4;
    free(seg);
done:
    free(par);
    free(area);
    if (rc) mdl_bucket_volume_free(&bv);
    *out = bv;
    return rc;
}

int mdl_bucket_volume_create_parametric(mdl_ctx *ctx, const mdl_bucket *b,
                                        mdl_bucket_volume **out)
{
    *out = NULL;
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    int rc = mdl_bucket_mesh(ctx, b, vert, tri);
    if (rc) return rc;
    const double up[3] = {0, 0, 1};
    return mdl_bucket_volume_create(ctx, vert, MDL_BUCKET_NV, tri, MDL_BUCKET_NT, up, out);
}

int mdl_bucket_volume_get_brim(const mdl_bucket_volume *bv, double *level_m, double *V_k_m3)
{
    if (level_m) *level_m = bv->brim_c;
    if (V_k_m3) *V_k_m3 = bv->Vk;
    return MDL_OK;
}

int mdl_bucket_volume_get_floor(const mdl_bucket_volume *bv, double *level_m)
{
    *level_m = bv->floor_c;
    return MDL_OK;
}

int mdl_bucket_volume_get_table(const mdl_bucket_volume *bv, size_t *n, const double **level_m,
                                const double **V_m3)
{
    *n = bv->ntab;
    if (level_m) *level_m = bv->htab;
    if (V_m3) *V_m3 = bv->Vtab;
    return MDL_OK;
}

int mdl_bucket_volume_eval(const mdl_bucket_volume *bv, double h, double *V)
{
    if (!isfinite(h)) return MDL_E_INPUT;
    if (h <= bv->floor_c) *V = 0;
    else if (h >= bv->brim_c) *V = bv->Vk;
    else if (gsl_spline_eval_e(bv->sV, h, NULL, V)) return MDL_E_INTERNAL;
    return MDL_OK;
}

int mdl_bucket_volume_eval_exact(const mdl_bucket_volume *bv, double h, double *V)
{
    if (!isfinite(h)) return MDL_E_INPUT;
    int *par = malloc(bv->nt * sizeof *par);
    double *area = malloc(bv->nt * sizeof *area);
    if (!par || !area) {
        free(par), free(area);
        return MDL_E_NOMEM;
    }
    *V = exact_V(bv, h, par, area);
    free(par), free(area);
    return MDL_OK;
}

int mdl_bucket_volume_eval_area(const mdl_bucket_volume *bv, double h, double *A)
{
    if (!isfinite(h)) return MDL_E_INPUT;
    *A = 0;
    if (h < bv->floor_c || h > bv->brim_c) return MDL_OK;
    int *par = malloc(bv->nt * sizeof *par);
    double *area = malloc(bv->nt * sizeof *area);
    if (!par || !area) {
        free(par), free(area);
        return MDL_E_NOMEM;
    }
    const double tol = 1e-12 * bv->ext, eps = 1e-9 * bv->ext;
    const size_t i = h >= bv->lev[bv->nlev - 1] ? bv->nlev - 1 : interval_of(bv, h);
    const int on_level = fabs(h - bv->lev[i]) < tol ||
                         (i + 1 < bv->nlev && fabs(bv->lev[i + 1] - h) < tol);
    if (on_level)
        *A = 0.5 * (section(bv, h - eps, par, area, NULL, NULL) +
                    section(bv, h + eps, par, area, NULL, NULL));
    else
        *A = section(bv, h, par, area, NULL, NULL);
    free(par), free(area);
    return MDL_OK;
}

int mdl_bucket_volume_eval_inverse(const mdl_bucket_volume *bv, double V, double *h)
{
    if (!(V >= 0 && V <= bv->Vk)) return MDL_E_INPUT;
    if (V == 0) *h = bv->floor_c;
    else if (V == bv->Vk) *h = bv->brim_c;
    else if (gsl_spline_eval_e(bv->sh, V, NULL, h)) return MDL_E_INTERNAL;
    return MDL_OK;
}

int mdl_bucket_volume_eval_inside(const mdl_bucket_volume *bv, const double x[3], int *inside)
{
    *inside = 0;
    const double c = x[0] * bv->up[0] + x[1] * bv->up[1] + x[2] * bv->up[2];
    if (!(c > bv->floor_c && c < bv->brim_c)) return isfinite(c) ? MDL_OK : MDL_E_INPUT;
    const double a = x[0] * bv->e1[0] + x[1] * bv->e1[1] + x[2] * bv->e1[2];
    const double b = x[0] * bv->e2[0] + x[1] * bv->e2[1] + x[2] * bv->e2[2];
    int j = (int)((c - bv->floor_c) / bv->slice_dc);
    if (j >= N_SLICE) j = N_SLICE - 1;
    int odd = 0; /* crossings of the ray from (a, b) towards +a with the hole loops */
    for (size_t s = bv->slice_off[j]; s < bv->slice_off[j + 1]; s++) {
        const double *q = bv->slice_seg + 4 * s;
        if ((q[1] > b) == (q[3] > b)) continue;
        const double ac = q[0] + (b - q[1]) * (q[2] - q[0]) / (q[3] - q[1]);
        if (ac > a) odd ^= 1;
    }
    *inside = odd;
    return MDL_OK;
}
