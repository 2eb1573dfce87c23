/* Multi-sphere clumps: types, bodies, and their rigid-body integration.
 *
 * Model: a clump is a rigid body whose surface is the union of its member spheres (Favier et
 * al. 1999, "Shape representation of axi-symmetrical, non-spherical particles in discrete
 * element simulation using multi-element model particles", Eng. Comput. 16, 467-480; the
 * EDEM/LIGGGHTS multisphere approach). Members are store particles; the contact law acts on
 * them unchanged. After the force passes the member forces F_k and torques T_k are summed onto
 * the body: F = sum F_k, tau = sum (x_k - X) x F_k + T_k (dem_clumps_gather).
 *
 * Integration (the step of dem_ctx_step, dt = 2h):
 *   kick:   V += h (F/M + g);  L += h tau                        (L: angular momentum, world)
 *   drift:  X += dt V;  free rotation of (q, L) over dt
 *   forces at t + dt, kick again.
 * This is velocity Verlet for the translation and the kick / free rotor / kick splitting of
 * Dullweber, Leimkuhler & McLachlan (1997), "Symplectic splitting methods for rigid body
 * molecular dynamics", J. Chem. Phys. 107, 5840-5851 (the scheme of NO_SQUISH, Miller et al.
 * 2002), with the free rotor solved by the implicit midpoint rule on the body-frame Euler
 * equations dL_b/dt = L_b x (I^-1 L_b), which conserves both quadratic invariants -- the
 * kinetic energy 1/2 L_b . I^-1 L_b and |L_b| -- exactly (Austin, Krishnaprasad & Wang 1993,
 * "Almost Poisson integration of rigid body systems", J. Comput. Phys. 107, 105-117). The
 * midpoint step is a rotation of L_b: with M = (L_b + L_b')/2 and w = I^-1 M,
 *     L_b' = cay(-dt w^) L_b,     cay(A) = (1 - A/2)^-1 (1 + A/2),
 * and the attitude follows with the same rotation, R' = R cay(dt w^), so the world-frame L is
 * carried over unchanged (a torque-free body keeps L to round-off) and the kinetic energy too.
 * The Cayley rotation of the vector a = dt w is the quaternion (1, a/2)/sqrt(1 + |a|^2/4): no
 * trigonometry. Why not NO_SQUISH's own sub-rotations: their splitting of the free rotor
 * conserves the energy only to O(dt^2), and the exact energy account below would then carry an
 * integrator term of its own.
 *
 * Energy account: a kick changes the rotational energy by exactly h tau . (w + w')/2 (the
 * quadratic form L . R I^-1 R^T L is symmetric and R is fixed during a kick), and the free
 * rotation changes it by nothing, so booking tau . (w + w') dt/4 per kick, as integrate.c books
 * T . (w + w') for spheres, keeps the exact-work account exact for clumps.
 *
 * Why the members' forces are taken out of the store (hide/gather/second): the sphere
 * integrator (integrate.c) runs over every particle and books F . (v + v') of each; with the
 * member forces zero it books nothing for members and its update of their state is overwritten
 * here, so integrate.c needs no branch and a clump-free run pays nothing. The forces are put
 * back after the step so that the particle view and snapshots show each member's contact force.
 *
 * Members' contact mass: the whole body's mass M, in the store's m (and inv_m, inv_I of a
 * sphere of the member's radius and mass M), which the pair kernel (force.c) and the part
 * contacts (part_contact.c) read as m* -- one rule for pair and wall contacts. This is the
 * convention of LAMMPS/LIGGGHTS granular pair styles on rigid bodies (mass_rigid[i] replaces
 * the atom's mass in the effective mass) and of the multi-sphere DEM of Kruggel-Emden, Rickelt,
 * Wirtz & Scherer (2008), "A study on the validity of the multi-sphere Discrete Element
 * Method", Powder Technol. 188, 153-165, so Tsuji's damping -2 sqrt(5/6) beta sqrt(S_n m*) v_n
 * of a member is that of the body: a body hit along a line through its centre of mass
 * rebounds with e (test dem.clump.member_contact_mass_is_the_body_mass_...). The member's own
 * share of M (by sphere volume) is the store's `mass`: the particle view, snapshots and every
 * mass sum count that; the body integrator and the energy account use the type's M and I and
 * never a member's m. The step check (ctx.c) keeps the share: the mass a contact point of a
 * turning body really moves, 1/(1/M + |b x n|^2 / I), lies between the share and M. */
#include <dem/clump.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blob.h"
#include "dem_impl.h"

/* ---- quaternions ---- */

void dem_quat_to_matrix(const double q[4], double R[9])
{
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z);
    R[1] = 2 * (x * y - w * z);
    R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z);
    R[4] = 1 - 2 * (x * x + z * z);
    R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y);
    R[7] = 2 * (y * z + w * x);
    R[8] = 1 - 2 * (x * x + y * y);
}

void dem_quat_mul(const double a[4], const double b[4], double o[4])
{
    const double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    const double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    const double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    const double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    o[0] = w;
    o[1] = x;
    o[2] = y;
    o[3] = z;
}

static void quat_normalise(double q[4])
{
    const double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 4; k++) q[k] /= n;
}

/* Quaternion of a rotation matrix (row-major), Shepperd's method (largest pivot). */
static void quat_from_matrix(const double R[9], double q[4])
{
    const double tr = R[0] + R[4] + R[8];
    if (tr >= R[0] && tr >= R[4] && tr >= R[8]) {
        const double s = 2.0 * sqrt(1.0 + tr);
        q[0] = 0.25 * s;
        q[1] = (R[7] - R[5]) / s;
        q[2] = (R[2] - R[6]) / s;
        q[3] = (R[3] - R[1]) / s;
    } else if (R[0] >= R[4] && R[0] >= R[8]) {
        const double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
        q[0] = (R[7] - R[5]) / s;
        q[1] = 0.25 * s;
        q[2] = (R[1] + R[3]) / s;
        q[3] = (R[2] + R[6]) / s;
    } else if (R[4] >= R[8]) {
        const double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
        q[0] = (R[2] - R[6]) / s;
        q[1] = (R[1] + R[3]) / s;
        q[2] = 0.25 * s;
        q[3] = (R[5] + R[7]) / s;
    } else {
        const double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
        q[0] = (R[3] - R[1]) / s;
        q[1] = (R[2] + R[6]) / s;
        q[2] = (R[5] + R[7]) / s;
        q[3] = 0.25 * s;
    }
    quat_normalise(q);
}

static inline void mat_vec(const double R[9], const double v[3], double o[3])
{
    o[0] = R[0] * v[0] + R[1] * v[1] + R[2] * v[2];
    o[1] = R[3] * v[0] + R[4] * v[1] + R[5] * v[2];
    o[2] = R[6] * v[0] + R[7] * v[1] + R[8] * v[2];
}

static inline void mat_tvec(const double R[9], const double v[3], double o[3])
{
    o[0] = R[0] * v[0] + R[3] * v[1] + R[6] * v[2];
    o[1] = R[1] * v[0] + R[4] * v[1] + R[7] * v[2];
    o[2] = R[2] * v[0] + R[5] * v[1] + R[8] * v[2];
}

static inline void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* World angular velocity w = R I^-1 R^T L. */
static inline void omega_of(const double R[9], const double inv_I[3], const double L[3],
                            double w[3])
{
    double lb[3];
    mat_tvec(R, L, lb);
    for (int a = 0; a < 3; a++) lb[a] *= inv_I[a];
    mat_vec(R, lb, w);
}

/* ---- types ---- */

static int ensure_cl(dem_ctx *ctx)
{
    if (ctx->cl) return DEM_OK;
    ctx->cl = calloc(1, sizeof *ctx->cl);
    return ctx->cl ? DEM_OK : DEM_E_NOMEM;
}

static int finite3(const double v[3])
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

int dem_clump_type_add(dem_ctx *ctx, const dem_clump_template *t, int *type)
{
    const char *nm = t->name ? t->name : "";
    if (!*nm || strlen(nm) >= 64)
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump type: name must have 1..63 characters");
    if (t->n < 1 || t->n > DEM_CLUMP_MAX_MEMBERS || !t->offset_m || !t->radius_m)
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump type '%s': %zu members: need 1..%d with "
                        "offsets and radii", nm, t->n, DEM_CLUMP_MAX_MEMBERS);
    if (t->material < 0 || t->material >= ctx->nmat)
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump type '%s': material %d does not exist", nm,
                        t->material);
    for (size_t k = 0; k < t->n; k++)
        if (!finite3(t->offset_m[k]) || !(t->radius_m[k] > 0) || !isfinite(t->radius_m[k]))
            return DEM_FAIL(ctx, DEM_E_INPUT, "clump type '%s': member %zu: offset must be "
                            "finite and radius_m = %g > 0", nm, k, t->radius_m[k]);
    if (t->grid < 0 || t->grid > 20000)
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump type '%s': grid = %d: must be 0..20000", nm,
                        t->grid);
    if (ensure_cl(ctx)) return DEM_FAIL(ctx, DEM_E_NOMEM, "clump type '%s': out of memory", nm);
    struct dem_clumps *C = ctx->cl;
    for (int k = 0; k < C->ntypes; k++)
        if (!strcmp(C->types[k].name, nm))
            return DEM_FAIL(ctx, DEM_E_INPUT, "clump type '%s' defined twice", nm);
    if (C->ntypes == C->cap_types) {
        int nc = C->cap_types ? 2 * C->cap_types : 4;
        dem_clump_type_rec *p = realloc(C->types, (size_t)nc * sizeof *p);
        if (!p) return DEM_FAIL(ctx, DEM_E_NOMEM, "clump type '%s': out of memory", nm);
        C->types = p;
        C->cap_types = nc;
    }
    dem_clump_type_rec *T = &C->types[C->ntypes];
    memset(T, 0, sizeof *T);
    snprintf(T->name, sizeof T->name, "%s", nm);
    T->n = (int)t->n;
    T->material = t->material;
    for (int k = 0; k < T->n; k++) {
        memcpy(T->t[k], t->offset_m[k], sizeof T->t[k]);
        T->r[k] = t->radius_m[k];
    }
    int rc = dem_clump_mass_props(t->n, (const double(*)[3])T->t, T->r, ctx->mat[t->material].rho,
                                  t->grid, &T->props);
    if (rc) return DEM_FAIL(ctx, rc, "clump type '%s': principal axes did not converge", nm);
    T->M = T->props.mass_kg;
    double A[9]; /* columns: principal axes (body -> template) */
    for (int k = 0; k < 3; k++) {
        T->I[k] = T->props.inertia_kg_m2[k];
        if (!(T->I[k] > 0))
            return DEM_FAIL(ctx, DEM_E_INPUT, "clump type '%s': principal moment %d = %g kg m2: "
                            "the grid is too coarse for the members", nm, k, T->I[k]);
        T->inv_I[k] = 1.0 / T->I[k];
        for (int a = 0; a < 3; a++) A[3 * a + k] = T->props.axes[k][a];
    }
    quat_from_matrix(A, T->qA);
    double R[9];
    dem_quat_to_matrix(T->qA, R);
    double sv = 0;
    for (int k = 0; k < T->n; k++) sv += T->r[k] * T->r[k] * T->r[k];
    for (int k = 0; k < T->n; k++) {
        const double d[3] = {T->t[k][0] - T->props.com_m[0], T->t[k][1] - T->props.com_m[1],
                             T->t[k][2] - T->props.com_m[2]};
        mat_tvec(R, d, T->b[k]);
        T->m[k] = T->M * (T->r[k] * T->r[k] * T->r[k]) / sv;
    }
    if (type) *type = C->ntypes;
    C->ntypes++;
    return DEM_OK;
}

int dem_clump_type_find(dem_ctx *ctx, const char *name, int *type)
{
    const struct dem_clumps *C = ctx->cl;
    char known[512] = "";
    size_t len = 0;
    for (int k = 0; C && k < C->ntypes; k++) {
        if (!strcmp(C->types[k].name, name)) {
            *type = k;
            return DEM_OK;
        }
        if (len < sizeof known - 70)
            len += (size_t)snprintf(known + len, sizeof known - len, "%s%s", k ? ", " : "",
                                    C->types[k].name);
    }
    return DEM_FAIL(ctx, DEM_E_INPUT, "clump type '%s' unknown (known: %s)", name,
                    len ? known : "none");
}

int dem_clump_type_count(const dem_ctx *ctx) { return ctx->cl ? ctx->cl->ntypes : 0; }

int dem_clump_type_get_props(const dem_ctx *ctx, int type, dem_clump_props *out)
{
    if (!ctx->cl || type < 0 || type >= ctx->cl->ntypes) return DEM_E_INPUT;
    *out = ctx->cl->types[type].props;
    return DEM_OK;
}

int dem_clump_type_get_members(const dem_ctx *ctx, int type, const char **name, size_t *n,
                               double (*offset_m)[3], double *radius_m, size_t cap)
{
    if (!ctx->cl || type < 0 || type >= ctx->cl->ntypes) return DEM_E_INPUT;
    const dem_clump_type_rec *T = &ctx->cl->types[type];
    if (name) *name = T->name;
    if (n) *n = (size_t)T->n;
    for (size_t k = 0; k < (size_t)T->n && k < cap; k++) {
        if (offset_m) memcpy(offset_m[k], T->t[k], sizeof offset_m[k]);
        if (radius_m) radius_m[k] = T->r[k];
    }
    return DEM_OK;
}

/* ---- presets ---- */

static const char *const preset_names[] = {"cube8", "grit_5x5x8", "grit_10x10x14", NULL};

const char *const *dem_clump_presets(void) { return preset_names; }

/* 2 x 2 members of radius a/4 across an a x a section, layers along z over the length c. */
static int grit(double a, double c, double (*o)[3], double *r, size_t cap, size_t *n)
{
    const double rr = 0.25 * a, span = c - 2 * rr;
    const int layers = (int)ceil(span / (2 * rr) - 1e-12) + 1;
    if ((size_t)(4 * layers) > cap) return DEM_E_INPUT;
    size_t k = 0;
    for (int l = 0; l < layers; l++)
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) {
                o[k][0] = (i ? 1 : -1) * rr;
                o[k][1] = (j ? 1 : -1) * rr;
                o[k][2] = -0.5 * span + span * l / (layers - 1);
                r[k] = rr;
                k++;
            }
    *n = k;
    return DEM_OK;
}

int dem_clump_preset(const char *name, double edge_m, double radius_m, double (*o)[3],
                     double *r, size_t cap, size_t *n)
{
    *n = 0;
    if (!name) return DEM_E_INPUT;
    if (!strcmp(name, "cube8")) {
        if (!(edge_m > 0) || !isfinite(edge_m) || !(radius_m >= 0) || radius_m > 0.5 * edge_m ||
            cap < 8)
            return DEM_E_INPUT;
        const double rr = radius_m > 0 ? radius_m : 0.25 * edge_m, h = 0.5 * edge_m - rr;
        size_t k = 0;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                for (int l = 0; l < 2; l++) {
                    o[k][0] = (i ? 1 : -1) * h;
                    o[k][1] = (j ? 1 : -1) * h;
                    o[k][2] = (l ? 1 : -1) * h;
                    r[k] = rr;
                    k++;
                }
        *n = k;
        return DEM_OK;
    }
    /* Gelnar & Zegzulka (2019), ch. 6: steel grit GH50 modelled as grains of 5 x 5 x 8 mm and
     * 10 x 10 x 14 mm */
    if (!strcmp(name, "grit_5x5x8")) return grit(0.005, 0.008, o, r, cap, n);
    if (!strcmp(name, "grit_10x10x14")) return grit(0.010, 0.014, o, r, cap, n);
    return DEM_E_INPUT;
}

/* ---- bodies ---- */

/* Room for `bodies` bodies and `members` members in all (grows geometrically). */
static int reserve_bodies(dem_ctx *ctx, long bodies, size_t members)
{
    struct dem_clumps *C = ctx->cl;
    if (bodies > C->cap_b) {
        long nc = C->cap_b ? C->cap_b : 16;
        while (nc < bodies) nc *= 2;
        dem_body *p = realloc(C->b, (size_t)nc * sizeof *p);
        if (!p) return DEM_E_NOMEM;
        C->b = p;
        C->cap_b = nc;
    }
    if (6 * members > C->cap_fstash) {
        size_t nc = C->cap_fstash ? C->cap_fstash : 384;
        while (nc < 6 * members) nc *= 2;
        double *p = realloc(C->fstash, nc * sizeof *p);
        if (!p) return DEM_E_NOMEM;
        C->fstash = p;
        C->cap_fstash = nc;
    }
    return DEM_OK;
}

/* Set the members' positions (if `pos`), velocities and spins from the body. */
static void set_members(dem_ctx *ctx, const dem_body *B, int pos, double *disp2)
{
    const dem_clump_type_rec *T = &ctx->cl->types[B->type];
    dem_store *s = &ctx->p;
    double R[9], w[3];
    dem_quat_to_matrix(B->q, R);
    omega_of(R, T->inv_I, B->L, w);
    double m2 = 0;
    for (int k = 0; k < T->n; k++) {
        const size_t i = (size_t)ctx->idx_of_id[B->id0 + k];
        double d[3], u[3];
        mat_vec(R, T->b[k], d);
        cross(w, d, u);
        if (pos) {
            s->x[i] = B->X[0] + d[0];
            s->y[i] = B->X[1] + d[1];
            s->z[i] = B->X[2] + d[2];
            const double dx = s->x[i] - s->x0[i], dy = s->y[i] - s->y0[i], dz = s->z[i] - s->z0[i];
            const double d2 = dx * dx + dy * dy + dz * dz;
            if (d2 > m2) m2 = d2;
        }
        s->vx[i] = B->V[0] + u[0];
        s->vy[i] = B->V[1] + u[1];
        s->vz[i] = B->V[2] + u[2];
        s->wx[i] = w[0];
        s->wy[i] = w[1];
        s->wz[i] = w[2];
    }
    if (disp2 && m2 > *disp2) *disp2 = m2;
}

/* Masses of member k of type T at store index i. The contact laws read m (force.c's pair
 * kernel through inv_m, part_contact.c directly) as the particle's m* and 1/inv_I + m r^2 as
 * its rolling inertia: a member is seen as a sphere of its radius with the whole body's mass
 * M (see the file comment, "Members' contact mass"). Its own share of M (by sphere volume) is
 * `mass`, which mass sums count. */
static void member_masses(dem_store *s, size_t i, const dem_clump_type_rec *T, int k)
{
    s->m[i] = T->M;
    s->inv_m[i] = 1.0 / T->M;
    s->inv_I[i] = 1.0 / (0.4 * T->M * T->r[k] * T->r[k]);
    s->mass[i] = T->m[k];
}

int dem_clump_add(dem_ctx *ctx, const dem_clump *c, int check_overlap, long *index)
{
    if (!ctx->cl || c->type < 0 || c->type >= ctx->cl->ntypes)
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump: type %d does not exist (%d types)", c->type,
                        dem_clump_type_count(ctx));
    const long bi = ctx->cl->nb;
    if (!finite3(c->x_m) || !finite3(c->v_m_s) || !finite3(c->w_rad_s) || !isfinite(c->q[0]) ||
        !finite3(c->q + 1))
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump %ld: position, orientation, velocity and "
                        "angular velocity must be finite", bi);
    double qt[4] = {c->q[0], c->q[1], c->q[2], c->q[3]};
    const double qn = sqrt(qt[0] * qt[0] + qt[1] * qt[1] + qt[2] * qt[2] + qt[3] * qt[3]);
    if (!(qn > 1e-12))
        return DEM_FAIL(ctx, DEM_E_INPUT, "clump %ld: orientation quaternion is zero", bi);
    for (int k = 0; k < 4; k++) qt[k] /= qn;
    struct dem_clumps *C = ctx->cl;
    const dem_clump_type_rec *T = &C->types[c->type];
    dem_body B;
    memset(&B, 0, sizeof B);
    B.type = c->type;
    B.alive = 1;
    dem_quat_mul(qt, T->qA, B.q);
    quat_normalise(B.q);
    memcpy(B.X, c->x_m, sizeof B.X);
    memcpy(B.V, c->v_m_s, sizeof B.V);
    double R[9], wb[3];
    dem_quat_to_matrix(B.q, R);
    mat_tvec(R, c->w_rad_s, wb);
    for (int a = 0; a < 3; a++) wb[a] *= T->I[a];
    mat_vec(R, wb, B.L); /* L = R I R^T w */
    double pos[DEM_CLUMP_MAX_MEMBERS][3];
    for (int k = 0; k < T->n; k++) {
        double d[3];
        mat_vec(R, T->b[k], d);
        for (int a = 0; a < 3; a++) pos[k][a] = B.X[a] + d[a];
        if (!check_overlap) continue;
        long o = dem_particle_overlap_index(ctx, pos[k], T->r[k]);
        if (o >= 0)
            return DEM_FAIL(ctx, DEM_E_INPUT, "clump %ld ('%s') at (%g, %g, %g) m: member %d "
                            "overlaps particle %lld", bi, T->name, B.X[0], B.X[1], B.X[2], k,
                            (long long)ctx->p.id[o]);
        if (dem_parts_overlap(ctx, pos[k], T->r[k]))
            return DEM_FAIL(ctx, DEM_E_INPUT, "clump %ld ('%s') at (%g, %g, %g) m: member %d "
                            "overlaps a part", bi, T->name, B.X[0], B.X[1], B.X[2], k);
    }
    if (reserve_bodies(ctx, C->nb + 1, C->nmem + (size_t)T->n) || dem_store_reserve(ctx, ctx->p.n + (size_t)T->n))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "clump %ld: out of memory", bi);
    B.id0 = ctx->next_id;
    B.mo = C->nmem;
    dem_store *s = &ctx->p;
    for (int k = 0; k < T->n; k++) {
        dem_particle p = {.x_m = {pos[k][0], pos[k][1], pos[k][2]}, .radius_m = T->r[k],
                          .material = T->material};
        long i = dem_store_append(ctx, &p);
        if (i < 0) return DEM_FAIL(ctx, DEM_E_NOMEM, "clump %ld: out of memory", bi);
        member_masses(s, (size_t)i, T, k);
        s->clump[i] = (int32_t)bi;
    }
    memset(C->fstash + 6 * C->nmem, 0, 6 * (size_t)T->n * sizeof *C->fstash);
    C->nmem += (size_t)T->n;
    C->b[C->nb++] = B;
    set_members(ctx, &C->b[bi], 0, NULL);
    if (index) *index = bi;
    if (ctx->initialised) dem_nlist_invalidate(ctx);
    return DEM_OK;
}

long dem_clump_count(const dem_ctx *ctx) { return ctx->cl ? ctx->cl->nb : 0; }

int dem_clump_get(const dem_ctx *ctx, long index, dem_clump *out)
{
    if (!ctx->cl || index < 0 || index >= ctx->cl->nb) return DEM_E_INPUT;
    const dem_body *B = &ctx->cl->b[index];
    const dem_clump_type_rec *T = &ctx->cl->types[B->type];
    const double qAc[4] = {T->qA[0], -T->qA[1], -T->qA[2], -T->qA[3]};
    double R[9];
    memset(out, 0, sizeof *out);
    out->type = B->type;
    dem_quat_mul(B->q, qAc, out->q);
    if (out->q[0] < 0)
        for (int k = 0; k < 4; k++) out->q[k] = -out->q[k];
    memcpy(out->x_m, B->X, sizeof out->x_m);
    memcpy(out->v_m_s, B->V, sizeof out->v_m_s);
    dem_quat_to_matrix(B->q, R);
    omega_of(R, T->inv_I, B->L, out->w_rad_s);
    return B->alive ? DEM_OK : 1;
}

int dem_clump_get_angular_momentum(const dem_ctx *ctx, long index, double L[3])
{
    if (!ctx->cl || index < 0 || index >= ctx->cl->nb) return DEM_E_INPUT;
    memcpy(L, ctx->cl->b[index].L, 3 * sizeof *L);
    return DEM_OK;
}

int dem_clump_of_particle(const dem_ctx *ctx, int64_t id, long *index)
{
    if (id <= 0 || (size_t)id >= ctx->id_cap || ctx->idx_of_id[id] < 0) return DEM_E_INPUT;
    *index = ctx->p.clump[ctx->idx_of_id[id]];
    return DEM_OK;
}

/* ---- the step ---- */

void dem_clumps_hide_forces(dem_ctx *ctx)
{
    const struct dem_clumps *C = ctx->cl;
    dem_store *s = &ctx->p;
    for (long b = 0; b < C->nb; b++) {
        const dem_body *B = &C->b[b];
        if (!B->alive) continue;
        const int n = C->types[B->type].n;
        for (int k = 0; k < n; k++) {
            const size_t i = (size_t)ctx->idx_of_id[B->id0 + k];
            s->fx[i] = s->fy[i] = s->fz[i] = s->tx[i] = s->ty[i] = s->tz[i] = 0.0;
        }
    }
}

/* Half-kick of body B by its force, torque and gravity; returns F . (V + V') + tau . (w + w')
 * (the work of the kick is that times dt/4, as in integrate.c). */
static double kick(const dem_ctx *ctx, dem_body *B, const dem_clump_type_rec *T)
{
    const double h = 0.5 * ctx->dt, a = h / T->M;
    double R[9], w0[3], w1[3], V1[3];
    dem_quat_to_matrix(B->q, R);
    omega_of(R, T->inv_I, B->L, w0);
    for (int k = 0; k < 3; k++) {
        V1[k] = B->V[k] + (a * B->F[k] + ctx->g[k] * h);
        B->L[k] += h * B->T[k];
    }
    omega_of(R, T->inv_I, B->L, w1);
    double wk = 0;
    for (int k = 0; k < 3; k++) {
        wk += B->F[k] * (B->V[k] + V1[k]) + B->T[k] * (w0[k] + w1[k]);
        B->V[k] = V1[k];
    }
    return wk;
}

/* Free rotation over dt by the implicit midpoint rule (see the file comment). Returns the
 * number of fixed-point iterations, or -1 when they did not converge. */
static int free_rotation(dem_body *B, const dem_clump_type_rec *T, double dt)
{
    double R[9], Lb[3], M[3];
    dem_quat_to_matrix(B->q, R);
    mat_tvec(R, B->L, Lb);
    memcpy(M, Lb, sizeof M);
    const double lb = fabs(Lb[0]) + fabs(Lb[1]) + fabs(Lb[2]);
    if (lb == 0.0) return 0;
    int it;
    for (it = 1; it <= 60; it++) {
        const double w[3] = {M[0] * T->inv_I[0], M[1] * T->inv_I[1], M[2] * T->inv_I[2]};
        double c[3], Mn[3];
        cross(M, w, c);
        for (int k = 0; k < 3; k++) Mn[k] = Lb[k] + 0.5 * dt * c[k];
        const double ch = fabs(Mn[0] - M[0]) + fabs(Mn[1] - M[1]) + fabs(Mn[2] - M[2]);
        memcpy(M, Mn, sizeof M);
        if (ch <= 4e-16 * lb) break;
    }
    if (it > 60) return -1;
    /* q' = q (1, a/2) / |.|, a = dt I^-1 M: the Cayley rotation in the body frame */
    const double qc[4] = {1.0, 0.5 * dt * M[0] * T->inv_I[0], 0.5 * dt * M[1] * T->inv_I[1],
                          0.5 * dt * M[2] * T->inv_I[2]};
    double qn[4];
    dem_quat_mul(B->q, qc, qn);
    quat_normalise(qn);
    memcpy(B->q, qn, sizeof qn);
    return it;
}

int dem_clumps_first(dem_ctx *ctx)
{
    struct dem_clumps *C = ctx->cl;
    double wk = 0, m2 = ctx->disp2_max;
    for (long b = 0; b < C->nb; b++) {
        dem_body *B = &C->b[b];
        if (!B->alive) continue;
        const dem_clump_type_rec *T = &C->types[B->type];
        wk += kick(ctx, B, T);
        for (int k = 0; k < 3; k++) B->X[k] += ctx->dt * B->V[k];
        if (free_rotation(B, T, ctx->dt) < 0) {
            double R[9], w[3];
            dem_quat_to_matrix(B->q, R);
            omega_of(R, T->inv_I, B->L, w);
            return DEM_FAIL(ctx, DEM_E_UNSTABLE, "clump %ld ('%s') at t = %g s: the free "
                            "rotation did not converge (|w| = %g rad/s, dt_s = %g): the step is "
                            "too long for the spin", b, T->name, ctx->t,
                            sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]), ctx->dt);
        }
        set_members(ctx, B, 1, &m2);
    }
    ctx->work_contacts += 0.25 * ctx->dt * wk;
    ctx->disp2_max = m2; /* members moved by the body, not by integrate.c's drift */
    return DEM_OK;
}

void dem_clumps_filter_list(dem_ctx *ctx)
{
    dem_nlist *nl = &ctx->nl;
    const int32_t *cl = ctx->p.clump;
    size_t w = 0, e = 0;
    for (size_t i = 0; i < nl->n_listed; i++) {
        const size_t e1 = nl->start[i + 1];
        nl->start[i] = w;
        const int32_t ci = cl[i];
        for (; e < e1; e++) {
            if (ci >= 0 && cl[nl->j[e]] == ci) continue; /* same body: never a contact */
            if (w != e) {
                nl->j[w] = nl->j[e];
                memcpy(nl->hist + w * DEM_HIST, nl->hist + e * DEM_HIST,
                       DEM_HIST * sizeof *nl->hist);
                nl->touch[w] = nl->touch[e];
            }
            w++;
        }
    }
    nl->start[nl->n_listed] = w;
    nl->n_entries = w;
}

void dem_clumps_gather(dem_ctx *ctx)
{
    struct dem_clumps *C = ctx->cl;
    dem_store *s = &ctx->p;
    for (long b = 0; b < C->nb; b++) {
        dem_body *B = &C->b[b];
        if (!B->alive) continue;
        const int n = C->types[B->type].n;
        double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
        double *st = C->fstash + 6 * B->mo;
        for (int k = 0; k < n; k++) {
            const size_t i = (size_t)ctx->idx_of_id[B->id0 + k];
            const double f[3] = {s->fx[i], s->fy[i], s->fz[i]};
            const double d[3] = {s->x[i] - B->X[0], s->y[i] - B->X[1], s->z[i] - B->X[2]};
            double c[3];
            cross(d, f, c);
            for (int a = 0; a < 3; a++) F[a] += f[a];
            T[0] += c[0] + s->tx[i];
            T[1] += c[1] + s->ty[i];
            T[2] += c[2] + s->tz[i];
            double *q = st + 6 * k;
            q[0] = f[0];
            q[1] = f[1];
            q[2] = f[2];
            q[3] = s->tx[i];
            q[4] = s->ty[i];
            q[5] = s->tz[i];
            s->fx[i] = s->fy[i] = s->fz[i] = s->tx[i] = s->ty[i] = s->tz[i] = 0.0;
        }
        memcpy(B->F, F, sizeof F);
        memcpy(B->T, T, sizeof T);
    }
}

void dem_clumps_show_forces(dem_ctx *ctx)
{
    const struct dem_clumps *C = ctx->cl;
    dem_store *s = &ctx->p;
    for (long b = 0; b < C->nb; b++) {
        const dem_body *B = &C->b[b];
        if (!B->alive) continue;
        const double *st = C->fstash + 6 * B->mo;
        for (int k = 0; k < C->types[B->type].n; k++) {
            const size_t i = (size_t)ctx->idx_of_id[B->id0 + k];
            const double *q = st + 6 * k;
            s->fx[i] = q[0];
            s->fy[i] = q[1];
            s->fz[i] = q[2];
            s->tx[i] = q[3];
            s->ty[i] = q[4];
            s->tz[i] = q[5];
        }
    }
}

void dem_clumps_second(dem_ctx *ctx)
{
    struct dem_clumps *C = ctx->cl;
    double wk = 0;
    for (long b = 0; b < C->nb; b++) {
        dem_body *B = &C->b[b];
        if (!B->alive) continue;
        wk += kick(ctx, B, &C->types[B->type]);
        set_members(ctx, B, 0, NULL);
    }
    ctx->work_contacts += 0.25 * ctx->dt * wk;
    dem_clumps_show_forces(ctx);
}

static void body_energy(const dem_ctx *ctx, const dem_body *B, double *k, double *r, double *u)
{
    const dem_clump_type_rec *T = &ctx->cl->types[B->type];
    double R[9], w[3];
    dem_quat_to_matrix(B->q, R);
    omega_of(R, T->inv_I, B->L, w);
    *k = 0.5 * T->M * (B->V[0] * B->V[0] + B->V[1] * B->V[1] + B->V[2] * B->V[2]);
    *r = 0.5 * (B->L[0] * w[0] + B->L[1] * w[1] + B->L[2] * w[2]);
    *u = -T->M * (ctx->g[0] * B->X[0] + ctx->g[1] * B->X[1] + ctx->g[2] * B->X[2]);
}

void dem_clumps_energy(const dem_ctx *ctx, double *k, double *r, double *u, double p[3])
{
    const struct dem_clumps *C = ctx->cl;
    double K = 0, Rr = 0, U = 0, P[3] = {0, 0, 0};
    for (long b = 0; C && b < C->nb; b++) {
        const dem_body *B = &C->b[b];
        if (!B->alive) continue;
        double a, c, d;
        body_energy(ctx, B, &a, &c, &d);
        K += a;
        Rr += c;
        U += d;
        for (int q = 0; q < 3; q++) P[q] += C->types[B->type].M * B->V[q];
    }
    *k = K;
    *r = Rr;
    *u = U;
    memcpy(p, P, sizeof P);
}

void dem_clumps_energy_above(const dem_ctx *ctx, int64_t id_after, double *k, double *r,
                             double *u)
{
    const struct dem_clumps *C = ctx->cl;
    double K = 0, Rr = 0, U = 0;
    for (long b = 0; C && b < C->nb; b++) {
        const dem_body *B = &C->b[b];
        if (!B->alive || B->id0 <= id_after) continue;
        double a, c, d;
        body_energy(ctx, B, &a, &c, &d);
        K += a;
        Rr += c;
        U += d;
    }
    *k = K;
    *r = Rr;
    *u = U;
}

long dem_clumps_escape(dem_ctx *ctx)
{
    struct dem_clumps *C = ctx->cl;
    const dem_store *s = &ctx->p;
    long dead = 0;
    for (long b = 0; b < C->nb; b++) {
        dem_body *B = &C->b[b];
        if (!B->alive) continue;
        const dem_clump_type_rec *T = &C->types[B->type];
        int out = 0;
        for (int k = 0; k < T->n && !out; k++) {
            const size_t i = (size_t)ctx->idx_of_id[B->id0 + k];
            out = s->x[i] < ctx->dom_lo[0] || s->x[i] > ctx->dom_hi[0] ||
                  s->y[i] < ctx->dom_lo[1] || s->y[i] > ctx->dom_hi[1] ||
                  s->z[i] < ctx->dom_lo[2] || s->z[i] > ctx->dom_hi[2];
        }
        if (!out) continue;
        double a, c, d;
        body_energy(ctx, B, &a, &c, &d);
        ctx->lost += T->n;
        ctx->lost_mass += T->M;
        ctx->lost_energy += a + c + d;
        B->alive = 0;
        dead++;
    }
    return dead;
}

void dem_clumps_materials(const dem_ctx *ctx, unsigned char used[DEM_MAX_MATERIALS])
{
    for (int k = 0; ctx->cl && k < ctx->cl->ntypes; k++) used[ctx->cl->types[k].material] = 1;
}

void dem_clumps_radius_range(const dem_ctx *ctx, double *r_min, double *r_max)
{
    for (int k = 0; ctx->cl && k < ctx->cl->ntypes; k++)
        for (int m = 0; m < ctx->cl->types[k].n; m++) {
            const double r = ctx->cl->types[k].r[m];
            if (r < *r_min) *r_min = r;
            if (r > *r_max) *r_max = r;
        }
}

void dem_clumps_free(dem_ctx *ctx)
{
    if (!ctx->cl) return;
    free(ctx->cl->types);
    free(ctx->cl->b);
    free(ctx->cl->fstash);
    free(ctx->cl->ins);
    free(ctx->cl);
    ctx->cl = NULL;
}

/* ---- restart state ----
 * Layout: magic, version, ntypes, per type (n, material, offsets, radii: checked against the
 * case), nbodies, the bodies (all fields), nins, per inserter placed. Bodies are replaced
 * wholesale; the store's clump[] is rebuilt from the bodies' member ids. */
#define CL_MAGIC 0x504d4c43u /* "CLMP" */

size_t dem_clumps_state_pack(const dem_ctx *ctx, void *buf, size_t cap)
{
    const struct dem_clumps *C = ctx->cl;
    if (!C) return 0;
    dem_blob_w w = {buf, 0, cap};
    const uint32_t magic = CL_MAGIC, ver = 2;
    const int32_t nt = C->ntypes, ni = C->nins;
    const int64_t nb = C->nb;
    dem_blob_put(&w, &magic, sizeof magic);
    dem_blob_put(&w, &ver, sizeof ver);
    dem_blob_put(&w, &nt, sizeof nt);
    for (int k = 0; k < C->ntypes; k++) {
        const dem_clump_type_rec *T = &C->types[k];
        const int32_t n = T->n, mat = T->material;
        dem_blob_put(&w, &n, sizeof n);
        dem_blob_put(&w, &mat, sizeof mat);
        dem_blob_put(&w, T->t, (size_t)T->n * sizeof T->t[0]);
        dem_blob_put(&w, T->r, (size_t)T->n * sizeof T->r[0]);
    }
    dem_blob_put(&w, &nb, sizeof nb);
    for (long b = 0; b < C->nb; b++) {
        const dem_body *B = &C->b[b];
        const int32_t ty = B->type, al = B->alive;
        const uint64_t mo = B->mo;
        dem_blob_put(&w, &ty, sizeof ty);
        dem_blob_put(&w, &al, sizeof al);
        dem_blob_put(&w, &B->id0, sizeof B->id0);
        dem_blob_put(&w, &mo, sizeof mo);
        dem_blob_put(&w, B->X, sizeof B->X);
        dem_blob_put(&w, B->V, sizeof B->V);
        dem_blob_put(&w, B->q, sizeof B->q);
        dem_blob_put(&w, B->L, sizeof B->L);
        dem_blob_put(&w, B->F, sizeof B->F);
        dem_blob_put(&w, B->T, sizeof B->T);
    }
    dem_blob_put(&w, &ni, sizeof ni);
    for (int k = 0; k < C->nins; k++) { /* version 2: the schedules' state after placed */
        const dem_clump_ins *I = &C->ins[k];
        const int64_t pl = I->placed, fl = I->failed;
        const int32_t nt = I->next_type, dn = I->done;
        dem_blob_put(&w, &pl, sizeof pl);
        dem_blob_put(&w, &I->mass, sizeof I->mass);
        dem_blob_put(&w, &fl, sizeof fl);
        dem_blob_put(&w, &nt, sizeof nt);
        dem_blob_put(&w, &dn, sizeof dn);
    }
    return w.n;
}

int dem_clumps_state_unpack(dem_ctx *ctx, const void *buf, size_t n)
{
    struct dem_clumps *C = ctx->cl;
    /* the restart's store has no `mass` (the file keeps m): a free sphere's is its m, the
     * members' are set from their types below */
    for (size_t i = 0; i < ctx->p.n; i++) ctx->p.mass[i] = ctx->p.m[i];
    if (n == 0) {
        if (C && C->nb)
            return DEM_FAIL(ctx, DEM_E_INPUT, "restart: the case has %ld clump bodies, the "
                            "restart none", C->nb);
        return DEM_OK;
    }
    if (!C) return DEM_FAIL(ctx, DEM_E_INPUT, "restart has clumps, the case defines none");
    dem_blob_r r = {.p = buf, .len = n};
    uint32_t magic, ver;
    int32_t nt;
    dem_blob_get(&r, &magic, sizeof magic);
    dem_blob_get(&r, &ver, sizeof ver);
    dem_blob_get(&r, &nt, sizeof nt);
    if (r.bad || magic != CL_MAGIC || (ver != 1 && ver != 2))
        return DEM_FAIL(ctx, DEM_E_INPUT, "restart: clump state is not readable (magic %08x, "
                        "version %u)", magic, ver);
    if (nt != C->ntypes)
        return DEM_FAIL(ctx, DEM_E_INPUT, "restart has %d clump types, the case %d", (int)nt,
                        C->ntypes);
    for (int k = 0; k < nt; k++) {
        const dem_clump_type_rec *T = &C->types[k];
        int32_t m, mat;
        double t[DEM_CLUMP_MAX_MEMBERS][3], rr[DEM_CLUMP_MAX_MEMBERS];
        dem_blob_get(&r, &m, sizeof m);
        dem_blob_get(&r, &mat, sizeof mat);
        if (r.bad || m != T->n || mat != T->material)
            return DEM_FAIL(ctx, DEM_E_INPUT, "restart: clump type %d ('%s') differs from the "
                            "case (members %d vs %d)", k, T->name, (int)m, T->n);
        dem_blob_get(&r, t, (size_t)m * sizeof t[0]);
        dem_blob_get(&r, rr, (size_t)m * sizeof rr[0]);
        if (r.bad || memcmp(t, T->t, (size_t)m * sizeof t[0]) ||
            memcmp(rr, T->r, (size_t)m * sizeof rr[0]))
            return DEM_FAIL(ctx, DEM_E_INPUT, "restart: clump type %d ('%s'): member offsets "
                            "or radii differ from the case", k, T->name);
    }
    int64_t nb;
    dem_blob_get(&r, &nb, sizeof nb);
    if (r.bad || nb < 0 || (uint64_t)nb > ctx->p.n)
        return DEM_FAIL(ctx, DEM_E_INPUT, "restart: %lld clump bodies for %zu particles",
                        (long long)nb, ctx->p.n);
    dem_body *nbv = malloc((size_t)(nb ? nb : 1) * sizeof *nbv);
    if (!nbv) return DEM_FAIL(ctx, DEM_E_NOMEM, "restart: out of memory for clumps");
    size_t nmem = 0;
    for (int64_t b = 0; b < nb; b++) {
        dem_body *B = &nbv[b];
        int32_t ty, al;
        uint64_t mo;
        dem_blob_get(&r, &ty, sizeof ty);
        dem_blob_get(&r, &al, sizeof al);
        dem_blob_get(&r, &B->id0, sizeof B->id0);
        dem_blob_get(&r, &mo, sizeof mo);
        dem_blob_get(&r, B->X, sizeof B->X);
        dem_blob_get(&r, B->V, sizeof B->V);
        dem_blob_get(&r, B->q, sizeof B->q);
        dem_blob_get(&r, B->L, sizeof B->L);
        dem_blob_get(&r, B->F, sizeof B->F);
        dem_blob_get(&r, B->T, sizeof B->T);
        if (r.bad || ty < 0 || ty >= nt || mo != nmem) {
            free(nbv);
            return DEM_FAIL(ctx, DEM_E_INPUT, "restart: clump body %lld is damaged", (long long)b);
        }
        B->type = ty;
        B->alive = al != 0;
        B->mo = (size_t)mo;
        nmem += (size_t)C->types[ty].n;
        for (int k = 0; B->alive && k < C->types[ty].n; k++) {
            const int64_t id = B->id0 + k;
            if (id <= 0 || (size_t)id >= ctx->id_cap || ctx->idx_of_id[id] < 0) {
                free(nbv);
                return DEM_FAIL(ctx, DEM_E_INPUT, "restart: member %d (id %lld) of clump body "
                                "%lld is not in the restart's particles", k, (long long)id,
                                (long long)b);
            }
        }
    }
    int32_t ni;
    dem_blob_get(&r, &ni, sizeof ni);
    if (r.bad || ni != C->nins) {
        free(nbv);
        return DEM_FAIL(ctx, DEM_E_INPUT, "restart has %d clump inserters, the case %d",
                        (int)ni, C->nins);
    }
    typedef struct {
        int64_t placed, failed;
        double mass;
        int32_t next_type, done;
    } ins_state;
    ins_state *ist = calloc((size_t)(ni > 0 ? ni : 1), sizeof *ist);
    if (!ist) {
        free(nbv);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "restart: out of memory for clumps");
    }
    for (int k = 0; k < ni; k++) {
        ins_state *q = &ist[k];
        dem_blob_get(&r, &q->placed, sizeof q->placed);
        if (ver == 1) { /* all at once at init only: placed then */
            q->next_type = -1;
            q->done = 1;
            continue;
        }
        dem_blob_get(&r, &q->mass, sizeof q->mass);
        dem_blob_get(&r, &q->failed, sizeof q->failed);
        dem_blob_get(&r, &q->next_type, sizeof q->next_type);
        dem_blob_get(&r, &q->done, sizeof q->done);
        if (q->next_type < -1 || q->next_type >= nt) r.bad = 1;
    }
    if (r.bad || r.n != n) {
        free(nbv);
        free(ist);
        return DEM_FAIL(ctx, DEM_E_INPUT, "restart: clump state has %zu bytes, %zu read", n, r.n);
    }
    /* apply */
    if (reserve_bodies(ctx, (long)nb, nmem)) {
        free(nbv);
        free(ist);
        return DEM_FAIL(ctx, DEM_E_NOMEM, "restart: out of memory for clumps");
    }
    if (nb) memcpy(C->b, nbv, (size_t)nb * sizeof *nbv);
    free(nbv);
    C->nb = (long)nb;
    C->nmem = nmem;
    for (int k = 0; k < ni; k++) {
        dem_clump_ins *I = &C->ins[k];
        I->placed = (long)ist[k].placed;
        I->failed = (long)ist[k].failed;
        I->next_type = ist[k].next_type;
        I->done = ist[k].done != 0;
        /* version 1 kept no mass: the placed bodies' mass is the types' (one type each) */
        I->mass = ver == 1 ? (double)I->placed * C->types[I->type].M : ist[k].mass;
    }
    free(ist);
    dem_store *s = &ctx->p;
    for (size_t i = 0; i < s->n; i++) s->clump[i] = -1;
    for (long b = 0; b < C->nb; b++) {
        const dem_body *B = &C->b[b];
        if (!B->alive) continue;
        for (int k = 0; k < C->types[B->type].n; k++) {
            const size_t i = (size_t)ctx->idx_of_id[B->id0 + k];
            s->clump[i] = (int32_t)b;
            /* from the type: a restart written before the members' m was the body's carries
             * the share there */
            member_masses(s, i, &C->types[B->type], k);
        }
    }
    /* the member forces of the last evaluation are in the store (put back after the step) */
    for (long b = 0; b < C->nb; b++) {
        const dem_body *B = &C->b[b];
        double *st = C->fstash + 6 * B->mo;
        for (int k = 0; k < C->types[B->type].n; k++) {
            if (!B->alive) {
                memset(st + 6 * k, 0, 6 * sizeof *st);
                continue;
            }
            const size_t i = (size_t)ctx->idx_of_id[B->id0 + k];
            st[6 * k] = s->fx[i];
            st[6 * k + 1] = s->fy[i];
            st[6 * k + 2] = s->fz[i];
            st[6 * k + 3] = s->tx[i];
            st[6 * k + 4] = s->ty[i];
            st[6 * k + 5] = s->tz[i];
        }
    }
    return DEM_OK;
}
