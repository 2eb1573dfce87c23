/* Machine parts: creation, pose and motion, loads (dem/part.h), and the ODE lifetime.
 *
 * ODE keeps global state behind dInitODE2/dCloseODE; both are reference counted in ODE 0.16
 * (odeinit.cpp counts initialisations and closes on the last dCloseODE), so each ctx that has
 * parts holds one reference. The counter itself is not atomic: contexts must not be created or
 * freed concurrently from several threads (a ctx is driven by one thread anyway). ODE's dError
 * never returns, so every argument is checked here before ODE sees it. */
#include <dem/part.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ode/ode.h>

#include "part/part_impl.h"

static const double IDENT[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

int dem_parts_grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap) return DEM_OK;
    size_t nc = *cap ? *cap : 64;
    while (nc < need) nc *= 2;
    void *q = realloc(*p, nc * elem);
    if (!q) return DEM_E_NOMEM;
    *p = q;
    *cap = nc;
    return DEM_OK;
}

struct dem_parts *dem_parts_get(dem_ctx *ctx)
{
    if (ctx->parts) return ctx->parts;
    struct dem_parts *P = calloc(1, sizeof *P);
    if (!P) return NULL;
    if (!dInitODE2(0)) {
        free(P);
        return NULL;
    }
    if (!dAllocateODEDataForThread(dAllocateMaskAll)) {
        dCloseODE();
        free(P);
        return NULL;
    }
    P->space = dSimpleSpaceCreate(0); /* a few parts: no broad phase worth having */
    P->sphere = dCreateSphere(0, 1.0);
    dGeomSetData(P->sphere, P);
    ctx->parts = P;
    return P;
}

static void rec_free(dem_part_rec *r)
{
    if (r->geom) dGeomDestroy(r->geom);
    if (r->tmdata) dGeomTriMeshDataDestroy(r->tmdata);
    void *arrs[] = {r->vert, r->tri, r->tri_n, r->nbr, r->join, r->tri_fn, r->tri_ft,
                    r->tri_shear, r->tri_archard, r->tri_imp, r->wear_W, r->wear_L, r->wear_J};
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) free(arrs[k]);
}

void dem_parts_free(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    if (!P) return;
    for (int k = 0; k < P->n; k++) rec_free(&P->p[k]);
    free(P->p);
    dGeomDestroy(P->sphere);
    dSpaceDestroy(P->space);
    dem_parts_scratch_free(P);
    void *arrs[] = {P->c_i, P->c_part, P->c_id, P->c_t0, P->c_nt, P->c_slot, P->c_act, P->ctri,
                    P->c_start, P->col, P->out, P->nout, P->touch_part, P->touch_tri, P->stash,
                    P->coef, P->c_sdist};
    for (size_t k = 0; k < sizeof arrs / sizeof arrs[0]; k++) free(arrs[k]);
    dem_diag_free(&P->diag);
    free(P);
    ctx->parts = NULL;
    dCloseODE();
}

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

static int check_part(const dem_ctx *ctx, int part, const char *func)
{
    if (!ctx->parts || part < 0 || part >= ctx->parts->n)
        return dem_fail((dem_ctx *)ctx, DEM_E_INPUT, func, "part %d does not exist (%d parts)",
                        part, ctx->parts ? ctx->parts->n : 0);
    return DEM_OK;
}
#define CHECK_PART(ctx, part)                                                                    \
    do {                                                                                         \
        int rc_ = check_part((ctx), (part), __func__);                                           \
        if (rc_) return rc_;                                                                     \
    } while (0)

/* A new record with identity pose; the caller fills geometry and geom. */
static int new_part(dem_ctx *ctx, int shape, int material, dem_part_rec **out, int *idx)
{
    if (material < 0 || material >= ctx->nmat)
        return DEM_FAIL(ctx, DEM_E_INPUT, "part material %d does not exist (%d materials)",
                        material, ctx->nmat);
    struct dem_parts *P = dem_parts_get(ctx);
    if (!P) return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory (or ODE failed to initialise)");
    if (P->n == P->cap) {
        int nc = P->cap ? 2 * P->cap : 8;
        dem_part_rec *q = realloc(P->p, (size_t)nc * sizeof *q);
        if (!q) return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory for parts");
        P->p = q;
        P->cap = nc;
    }
    dem_part_rec *r = &P->p[P->n];
    memset(r, 0, sizeof *r);
    r->shape = shape;
    r->material = material;
    memcpy(r->R, IDENT, sizeof r->R);
    memcpy(r->R0, IDENT, sizeof r->R0);
    r->smooth_angle = 0.35;
    r->display_size = 1.0;
    *out = r;
    *idx = P->n;
    return DEM_OK;
}

/* Per-triangle load arrays; publishes the record (n++) and invalidates the candidate lists. */
static int finish_part(dem_ctx *ctx, dem_part_rec *r, int idx, int *part)
{
    const size_t nt = r->nt;
    r->tri_fn = calloc(nt, sizeof *r->tri_fn);
    r->tri_ft = calloc(nt, sizeof *r->tri_ft);
    r->tri_shear = calloc(nt, sizeof *r->tri_shear);
    r->tri_archard = calloc(nt, sizeof *r->tri_archard);
    r->tri_imp = calloc(nt, sizeof *r->tri_imp);
    if (!r->tri_fn || !r->tri_ft || !r->tri_shear || !r->tri_archard || !r->tri_imp) {
        rec_free(r);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory for part triangles");
    }
    ctx->parts->n = idx + 1;
    if (ctx->initialised) dem_nlist_invalidate(ctx);
    if (part) *part = idx;
    return DEM_OK;
}

static int alloc_surface(dem_part_rec *r, size_t nv, size_t nt)
{
    r->nv = nv;
    r->nt = nt;
    r->vert = malloc(3 * nv * sizeof *r->vert);
    r->tri = malloc(3 * nt * sizeof *r->tri);
    return r->vert && r->tri ? DEM_OK : DEM_E_NOMEM;
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void set_tri(dem_part_rec *r, size_t t, unsigned a, unsigned b, unsigned c)
{
    r->tri[3 * t] = a;
    r->tri[3 * t + 1] = b;
    r->tri[3 * t + 2] = c;
}

/* Display square of a plane: side S about the point, counter-clockwise seen from the normal. */
static void plane_display(dem_part_rec *r)
{
    const double *n = r->plane_n, *p = r->plane_p;
    double e[3] = {0, 0, 0};
    int m = fabs(n[0]) <= fabs(n[1]) ? (fabs(n[0]) <= fabs(n[2]) ? 0 : 2)
                                     : (fabs(n[1]) <= fabs(n[2]) ? 1 : 2);
    e[m] = 1.0;
    double u[3], w[3];
    cross3(n, e, u);
    double l = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (int k = 0; k < 3; k++) u[k] /= l;
    cross3(n, u, w);
    memcpy(r->plane_u, u, sizeof r->plane_u);
    memcpy(r->plane_w, w, sizeof r->plane_w);
    const double h = 0.5 * r->display_size;
    const double su[4] = {-1, 1, 1, -1}, sw[4] = {-1, -1, 1, 1};
    for (int v = 0; v < 4; v++)
        for (int k = 0; k < 3; k++) r->vert[3 * v + k] = p[k] + h * (su[v] * u[k] + sw[v] * w[k]);
    set_tri(r, 0, 0, 1, 2);
    set_tri(r, 1, 0, 2, 3);
}

int dem_part_create_plane(dem_ctx *ctx, const double point_m[3], const double normal[3],
                          int material, int *part)
{
    if (!finite3(point_m) || !finite3(normal))
        return DEM_FAIL(ctx, DEM_E_INPUT, "plane: point_m and normal must be finite");
    const double l = sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    if (!(l > 1e-300)) return DEM_FAIL(ctx, DEM_E_INPUT, "plane: normal is zero");
    dem_part_rec *r;
    int idx, rc = new_part(ctx, DEM_PART_PLANE, material, &r, &idx);
    if (rc) return rc;
    for (int k = 0; k < 3; k++) {
        r->plane_n[k] = normal[k] / l;
        r->plane_p[k] = point_m[k];
    }
    if (alloc_surface(r, 4, 2)) {
        rec_free(r);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory");
    }
    plane_display(r);
    const double *n = r->plane_n;
    r->geom = dCreatePlane(ctx->parts->space, n[0], n[1], n[2],
                           n[0] * point_m[0] + n[1] * point_m[1] + n[2] * point_m[2]);
    return finish_part(ctx, r, idx, part);
}

int dem_part_create_box(dem_ctx *ctx, const double h[3], int material, int *part)
{
    if (!finite3(h) || !(h[0] > 0 && h[1] > 0 && h[2] > 0))
        return DEM_FAIL(ctx, DEM_E_INPUT, "box: half_extent_m (%g, %g, %g) must be > 0", h[0],
                        h[1], h[2]);
    dem_part_rec *r;
    int idx, rc = new_part(ctx, DEM_PART_BOX, material, &r, &idx);
    if (rc) return rc;
    memcpy(r->half, h, sizeof r->half);
    r->extent = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    if (alloc_surface(r, 8, 12)) {
        rec_free(r);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory");
    }
    for (int v = 0; v < 8; v++) {
        r->vert[3 * v] = (v & 1) ? h[0] : -h[0];
        r->vert[3 * v + 1] = (v & 2) ? h[1] : -h[1];
        r->vert[3 * v + 2] = (v & 4) ? h[2] : -h[2];
    }
    /* faces +x, -x, +y, -y, +z, -z; two triangles each, outward */
    static const unsigned F[12][3] = {{1, 3, 7}, {1, 7, 5}, {0, 4, 6}, {0, 6, 2},
                                      {2, 6, 7}, {2, 7, 3}, {0, 1, 5}, {0, 5, 4},
                                      {4, 5, 7}, {4, 7, 6}, {0, 2, 3}, {0, 3, 1}};
    for (int t = 0; t < 12; t++) set_tri(r, (size_t)t, F[t][0], F[t][1], F[t][2]);
    r->geom = dCreateBox(ctx->parts->space, 2 * h[0], 2 * h[1], 2 * h[2]);
    return finish_part(ctx, r, idx, part);
}

int dem_part_create_cylinder(dem_ctx *ctx, double radius_m, double length_m, int material,
                             int *part)
{
    if (!(radius_m > 0) || !(length_m > 0) || !isfinite(radius_m) || !isfinite(length_m))
        return DEM_FAIL(ctx, DEM_E_INPUT, "cylinder: radius_m = %g, length_m = %g: must be > 0",
                        radius_m, length_m);
    dem_part_rec *r;
    int idx, rc = new_part(ctx, DEM_PART_CYLINDER, material, &r, &idx);
    if (rc) return rc;
    r->cyl_r = radius_m;
    r->cyl_len = length_m;
    r->extent = sqrt(radius_m * radius_m + 0.25 * length_m * length_m);
    const unsigned N = DEM_CYL_SECTORS;
    if (alloc_surface(r, 2 + 2 * N, 4 * N)) {
        rec_free(r);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "out of memory");
    }
    /* vertices: 0 top centre, 1 bottom centre, 2+k top ring, 2+N+k bottom ring */
    const double hz = 0.5 * length_m;
    double *v = r->vert;
    v[0] = v[1] = 0;
    v[2] = hz;
    v[3] = v[4] = 0;
    v[5] = -hz;
    for (unsigned k = 0; k < N; k++) {
        double a = 2.0 * M_PI * k / N;
        double *t = v + 3 * (2 + k), *b = v + 3 * (2 + N + k);
        t[0] = b[0] = radius_m * cos(a);
        t[1] = b[1] = radius_m * sin(a);
        t[2] = hz;
        b[2] = -hz;
    }
    for (unsigned k = 0; k < N; k++) {
        unsigned k1 = (k + 1) % N;
        set_tri(r, k, 0, 2 + k, 2 + k1);                    /* top cap */
        set_tri(r, N + k, 1, 2 + N + k1, 2 + N + k);        /* bottom cap */
        set_tri(r, 2 * N + 2 * k, 2 + N + k, 2 + N + k1, 2 + k1); /* side */
        set_tri(r, 2 * N + 2 * k + 1, 2 + N + k, 2 + k1, 2 + k);
    }
    r->geom = dCreateCylinder(ctx->parts->space, radius_m, length_m);
    return finish_part(ctx, r, idx, part);
}

typedef struct {
    const double *v;
    size_t k;
} vkey;

static int cmp_vkey(const void *pa, const void *pb)
{
    const vkey *a = pa, *b = pb;
    for (int m = 0; m < 3; m++)
        if (a->v[m] != b->v[m]) return a->v[m] < b->v[m] ? -1 : 1;
    return a->k < b->k ? -1 : a->k > b->k;
}

int dem_part_create_trimesh_checked(dem_ctx *ctx, const char *where, const double *vert,
                                    size_t nv, const int *tri, size_t nt, const long *line,
                                    int material, int *part)
{
    if (material < 0 || material >= ctx->nmat)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: part material %d does not exist (%d materials)",
                        where, material, ctx->nmat);
    if (nt > 0 && (!vert || !tri)) return DEM_FAIL(ctx, DEM_E_INPUT, "%s: NULL arrays", where);
    int rc = dem_mesh_check(ctx, where, vert, nv, tri, nt, line);
    if (rc) return rc;
    /* Merge vertices with identical coordinates, so that triangles given with their own
     * corners (as STL stores them) share edges: merging contacts needs the topology. */
    vkey *key = malloc(nv * sizeof *key);
    size_t *map = malloc(nv * sizeof *map);
    int *t2 = malloc(3 * nt * sizeof *t2);
    double *v2 = malloc(3 * nv * sizeof *v2);
    if (!key || !map || !t2 || !v2) {
        free(key), free(map), free(t2), free(v2);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", where);
    }
    /* only vertices that triangles use (all finite: checked above); unused ones are dropped */
    size_t nu = 0, nkey = 0;
    for (size_t k = 0; k < nv; k++) map[k] = SIZE_MAX;
    for (size_t k = 0; k < 3 * nt; k++) map[tri[k]] = 0;
    for (size_t k = 0; k < nv; k++)
        if (map[k] == 0) {
            key[nkey].v = vert + 3 * k;
            key[nkey++].k = k;
        }
    qsort(key, nkey, sizeof *key, cmp_vkey);
    for (size_t s = 0; s < nkey; s++) {
        if (s == 0 || cmp_vkey(&(vkey){key[s].v, 0}, &(vkey){key[s - 1].v, 0}))
            memcpy(v2 + 3 * nu++, key[s].v, 3 * sizeof *v2);
        map[key[s].k] = nu - 1;
    }
    for (size_t k = 0; k < 3 * nt; k++) t2[k] = (int)map[tri[k]];
    free(key);
    free(map);
    rc = dem_mesh_check(ctx, where, v2, nu, t2, nt, line);
    if (rc) {
        free(t2);
        free(v2);
        return rc;
    }
    dem_part_rec *r;
    int idx;
    if ((rc = new_part(ctx, DEM_PART_TRIMESH, material, &r, &idx))) {
        free(t2);
        free(v2);
        return rc;
    }
    if (alloc_surface(r, nu, nt)) {
        free(t2);
        free(v2);
        rec_free(r);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", where);
    }
    memcpy(r->vert, v2, 3 * nu * sizeof *v2);
    for (size_t k = 0; k < 3 * nt; k++) r->tri[k] = (dTriIndex)t2[k];
    free(t2);
    free(v2);
    for (size_t k = 0; k < nu; k++) {
        const double *p = r->vert + 3 * k;
        double d = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        if (d > r->extent) r->extent = d;
    }
    if (dem_mesh_topology(r)) {
        rec_free(r);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", where);
    }
    /* ODE borrows vert and tri (dReal is double: checked at dem_ctx_create). */
    r->tmdata = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(r->tmdata, r->vert, 3 * sizeof(double), (int)nu, r->tri,
                                (int)(3 * nt), 3 * sizeof(dTriIndex));
    r->geom = dCreateTriMesh(ctx->parts->space, r->tmdata, dem_parts_tri_callback, NULL, NULL);
    /* One query sphere serves every particle: ODE's per-sphere temporal coherence cache would
     * only grow, so it is off. */
    dGeomTriMeshEnableTC(r->geom, dSphereClass, 0);
    return finish_part(ctx, r, idx, part);
}

int dem_part_create_trimesh(dem_ctx *ctx, const double *vertices_m, size_t nv, const int *tri,
                            size_t nt, int material, int *part)
{
    return dem_part_create_trimesh_checked(ctx, "trimesh", vertices_m, nv, tri, nt, NULL,
                                           material, part);
}

int dem_part_count(const dem_ctx *ctx) { return ctx->parts ? ctx->parts->n : 0; }

int dem_part_get_shape(const dem_ctx *ctx, int part, int *shape)
{
    CHECK_PART(ctx, part);
    *shape = ctx->parts->p[part].shape;
    return DEM_OK;
}

/* Push the pose into ODE. A plane is not placeable in ODE: its world parameters are set. */
void dem_part_sync_geom(dem_part_rec *r)
{
    if (r->shape == DEM_PART_PLANE) {
        double n[3], p[3];
        for (int i = 0; i < 3; i++) {
            n[i] = r->R[3 * i] * r->plane_n[0] + r->R[3 * i + 1] * r->plane_n[1] +
                   r->R[3 * i + 2] * r->plane_n[2];
            p[i] = r->pos[i] + r->R[3 * i] * r->plane_p[0] + r->R[3 * i + 1] * r->plane_p[1] +
                   r->R[3 * i + 2] * r->plane_p[2];
        }
        dGeomPlaneSetParams(r->geom, n[0], n[1], n[2], n[0] * p[0] + n[1] * p[1] + n[2] * p[2]);
        return;
    }
    dMatrix3 m;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) m[4 * i + j] = r->R[3 * i + j];
        m[4 * i + 3] = 0;
    }
    dGeomSetPosition(r->geom, r->pos[0], r->pos[1], r->pos[2]);
    dGeomSetRotation(r->geom, m);
}

int dem_part_set_pose(dem_ctx *ctx, int part, const double pos_m[3], const double R[9])
{
    CHECK_PART(ctx, part);
    if (!finite3(pos_m)) return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: pos_m must be finite", part);
    for (int k = 0; k < 9; k++)
        if (!isfinite(R[k])) return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: R must be finite", part);
    double err = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = R[3 * i] * R[3 * j] + R[3 * i + 1] * R[3 * j + 1] + R[3 * i + 2] * R[3 * j + 2];
            err = fmax(err, fabs(s - (i == j)));
        }
    double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
                 R[2] * (R[3] * R[7] - R[4] * R[6]);
    if (err > 1e-9 || det < 0)
        return DEM_FAIL(ctx, DEM_E_INPUT,
                        "part %d: R is not a rotation (|R R^T - I| = %g, det = %g)", part, err,
                        det);
    dem_part_rec *r = &ctx->parts->p[part];
    memcpy(r->pos, pos_m, sizeof r->pos);
    memcpy(r->R, R, sizeof r->R);
    dem_part_sync_geom(r);
    return DEM_OK;
}

int dem_part_get_pose(const dem_ctx *ctx, int part, double pos_m[3], double R[9])
{
    CHECK_PART(ctx, part);
    const dem_part_rec *r = &ctx->parts->p[part];
    if (pos_m) memcpy(pos_m, r->pos, sizeof r->pos);
    if (R) memcpy(R, r->R, sizeof r->R);
    return DEM_OK;
}

int dem_part_set_velocity(dem_ctx *ctx, int part, const double v[3], const double w[3])
{
    CHECK_PART(ctx, part);
    if (!finite3(v) || !finite3(w))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: velocity must be finite", part);
    memcpy(ctx->parts->p[part].v, v, 3 * sizeof *v);
    memcpy(ctx->parts->p[part].w, w, 3 * sizeof *w);
    return DEM_OK;
}

int dem_part_set_torque_point(dem_ctx *ctx, int part, const double p[3])
{
    CHECK_PART(ctx, part);
    if (!finite3(p)) return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: torque point must be finite", part);
    memcpy(ctx->parts->p[part].tpoint, p, 3 * sizeof *p);
    return DEM_OK;
}

int dem_part_set_display_size(dem_ctx *ctx, int part, double s)
{
    CHECK_PART(ctx, part);
    dem_part_rec *r = &ctx->parts->p[part];
    if (r->shape != DEM_PART_PLANE)
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: display size applies to planes only", part);
    if (!(s > 0) || !isfinite(s))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: display size %g m: must be > 0", part, s);
    r->display_size = s;
    plane_display(r);
    return DEM_OK;
}

int dem_part_set_display_box(dem_ctx *ctx, int part, const double lo[3], const double hi[3])
{
    CHECK_PART(ctx, part);
    dem_part_rec *r = &ctx->parts->p[part];
    if (r->shape != DEM_PART_PLANE)
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: display box applies to planes only", part);
    if (!lo || !hi || !finite3(lo) || !finite3(hi) || !(lo[0] <= hi[0]) || !(lo[1] <= hi[1]) ||
        !(lo[2] <= hi[2]))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: display box must be finite with lo <= hi",
                        part);
    /* the box's corners in the plane's (u, w) axes: their extremes bound the rectangle */
    const double *p = r->plane_p, *u = r->plane_u, *w = r->plane_w;
    double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
    for (int c = 0; c < 8; c++) {
        const double x[3] = {c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]};
        double a = 0, b = 0;
        for (int k = 0; k < 3; k++) a += (x[k] - p[k]) * u[k], b += (x[k] - p[k]) * w[k];
        a0 = fmin(a0, a), a1 = fmax(a1, a), b0 = fmin(b0, b), b1 = fmax(b1, b);
    }
    const double su[4] = {a0, a1, a1, a0}, sw[4] = {b0, b0, b1, b1};
    for (int v = 0; v < 4; v++)
        for (int k = 0; k < 3; k++) r->vert[3 * v + k] = p[k] + su[v] * u[k] + sw[v] * w[k];
    return DEM_OK;
}

int dem_part_set_name(dem_ctx *ctx, int part, const char *name)
{
    CHECK_PART(ctx, part);
    snprintf(ctx->parts->p[part].name, sizeof ctx->parts->p[part].name, "%s", name ? name : "");
    return DEM_OK;
}

int dem_part_get_name(const dem_ctx *ctx, int part, const char **name)
{
    CHECK_PART(ctx, part);
    *name = ctx->parts->p[part].name;
    return DEM_OK;
}

int dem_part_set_smooth_angle(dem_ctx *ctx, int part, double a)
{
    CHECK_PART(ctx, part);
    if (!(a >= 0 && a <= 0.5 * M_PI))
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: smooth angle %g rad: must be in [0, pi/2]",
                        part, a);
    dem_part_rec *r = &ctx->parts->p[part];
    r->smooth_angle = a;
    if (r->shape == DEM_PART_TRIMESH) dem_mesh_join_flags(r);
    return DEM_OK;
}

int dem_part_set_sheet_side(dem_ctx *ctx, int part, int keep)
{
    CHECK_PART(ctx, part);
    if (keep != 0 && keep != 1)
        return DEM_FAIL(ctx, DEM_E_INPUT, "part %d: sheet side %d: must be 0 or 1", part, keep);
    ctx->parts->p[part].sheet_flip = !keep;
    return DEM_OK;
}

int dem_part_get_load(const dem_ctx *ctx, int part, double F[3], double T[3])
{
    CHECK_PART(ctx, part);
    const dem_part_rec *r = &ctx->parts->p[part];
    if (F) memcpy(F, r->F, sizeof r->F);
    if (T) memcpy(T, r->T, sizeof r->T);
    return DEM_OK;
}

int dem_part_get_contacts(const dem_ctx *ctx, int part, long *n)
{
    CHECK_PART(ctx, part);
    *n = ctx->parts->p[part].ncontacts;
    return DEM_OK;
}

int dem_part_get_triangle_count(const dem_ctx *ctx, int part, size_t *nt)
{
    CHECK_PART(ctx, part);
    *nt = ctx->parts->p[part].nt;
    return DEM_OK;
}

static int check_nt(const dem_ctx *ctx, int part, size_t nt, const char *func)
{
    int rc = check_part(ctx, part, func);
    if (rc) return rc;
    if (nt != ctx->parts->p[part].nt)
        return dem_fail((dem_ctx *)ctx, DEM_E_INPUT, func, "part %d has %zu triangles, not %zu",
                        part, ctx->parts->p[part].nt, nt);
    return DEM_OK;
}
#define CHECK_NT(ctx, part, nt)                                                                  \
    do {                                                                                         \
        int rc_ = check_nt((ctx), (part), (nt), __func__);                                       \
        if (rc_) return rc_;                                                                     \
    } while (0)

int dem_part_get_triangles(const dem_ctx *ctx, int part, double *xyz, size_t nt)
{
    CHECK_NT(ctx, part, nt);
    const dem_part_rec *r = &ctx->parts->p[part];
    for (size_t t = 0; t < nt; t++)
        for (int c = 0; c < 3; c++) {
            const double *v = r->vert + 3 * r->tri[3 * t + c];
            double *o = xyz + 9 * t + 3 * c;
            for (int i = 0; i < 3; i++)
                o[i] = r->pos[i] + r->R[3 * i] * v[0] + r->R[3 * i + 1] * v[1] +
                       r->R[3 * i + 2] * v[2];
        }
    return DEM_OK;
}

int dem_part_get_triangle_loads(const dem_ctx *ctx, int part, double *fn, double *ft, size_t nt)
{
    CHECK_NT(ctx, part, nt);
    const dem_part_rec *r = &ctx->parts->p[part];
    if (fn) memcpy(fn, r->tri_fn, nt * sizeof *fn);
    if (ft) memcpy(ft, r->tri_ft, nt * sizeof *ft);
    return DEM_OK;
}

int dem_part_get_triangle_work(const dem_ctx *ctx, int part, double *shear, double *archard,
                               double *imp, size_t nt)
{
    CHECK_NT(ctx, part, nt);
    const dem_part_rec *r = &ctx->parts->p[part];
    if (shear) memcpy(shear, r->tri_shear, nt * sizeof *shear);
    if (archard) memcpy(archard, r->tri_archard, nt * sizeof *archard);
    if (imp) memcpy(imp, r->tri_imp, nt * sizeof *imp);
    return DEM_OK;
}

int dem_part_reset_triangle_work(dem_ctx *ctx, int part)
{
    CHECK_PART(ctx, part);
    dem_part_rec *r = &ctx->parts->p[part];
    memset(r->tri_shear, 0, r->nt * sizeof *r->tri_shear);
    memset(r->tri_archard, 0, r->nt * sizeof *r->tri_archard);
    memset(r->tri_imp, 0, r->nt * sizeof *r->tri_imp);
    return DEM_OK;
}
