/* belt_legs.c: the belt on the legs as DEM parts (belt_legs.h). */
#include "belt_legs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/part.h>
#include <dem/particle.h>

/* one segment: the box between grid points g and g + 1 of a leg, over the current interval */
typedef struct {
    double face[3];   /* middle of the outer face (torque point) */
    double v[3];      /* material velocity of the belt there */
    double wy;        /* angular velocity about +y (the chord's tilt rate) */
    double t[3];      /* unit tangent, towards +z */
    double acc[6];    /* sum over the interval's steps of the particles' F and M (about face) */
} seg;

struct cpl_legs {
    cpl_belt_legs cfg;
    int M, nseg;      /* span grid points per leg; segments per leg = M + 1 */
    int first;        /* first part (up leg, g = 0), then up to g = M, then the down leg */
    double r, H;
    seg *s;           /* 2 nseg */
    double *z, *w, *wd; /* M + 2 scratch */
    double *fn;       /* 2 M transverse grid forces for the drive */
    double work;
    double u;         /* the boot drum's take-up travel at the last placing (down) [m] */
    int64_t *ids;     /* scratch of cpl_legs_take_inside */
    size_t cap_ids;
};

int cpl_legs_create(dem_ctx *d, const drive_ctx *drive, const cpl_belt_legs *cfg,
                    cpl_legs **out)
{
    *out = NULL;
    if (!cfg->on) return DEM_OK;
    const drive_params *p = drive_get_params(drive);
    cpl_legs *L = calloc(1, sizeof *L);
    if (!L) return DEM_E_NOMEM;
    L->cfg = *cfg;
    L->M = p->n_span_points, L->nseg = L->M + 1;
    L->r = p->drum_radius_m, L->H = p->head_height_m;
    L->s = calloc(2 * (size_t)L->nseg, sizeof *L->s);
    L->z = calloc((size_t)L->M + 2, sizeof *L->z);
    L->w = calloc((size_t)L->M + 2, sizeof *L->w);
    L->wd = calloc((size_t)L->M + 2, sizeof *L->wd);
    L->fn = calloc(2 * (size_t)L->M, sizeof *L->fn);
    if (!L->s || !L->z || !L->w || !L->wd || !L->fn) {
        cpl_legs_free(&L);
        return DEM_E_NOMEM;
    }
    /* boxes of the grid interval's length (the chord grows by sqrt(1 + w'^2) - 1 < 1e-4 at the
     * slopes the spans reach; the joints of two chords then overlap or gap by microns) */
    const double h = L->H / (L->M + 1);
    const double half[3] = {0.5 * cfg->back_m, 0.5 * cfg->width_m, 0.5 * h};
    int rc = 0;
    for (int k = 0; k < 2 * L->nseg && !rc; k++) {
        int part = 0;
        rc = dem_part_create_box(d, half, cfg->material, &part);
        if (!rc && k == 0) L->first = part;
        if (!rc) {
            char nm[48];
            snprintf(nm, sizeof nm, "%s-leg belt %d of %d", k < L->nseg ? "up" : "down",
                     k % L->nseg + 1, L->nseg);
            rc = dem_part_set_name(d, part, nm);
        }
    }
    if (rc) {
        cpl_legs_free(&L);
        return rc;
    }
    *out = L;
    return DEM_OK;
}

void cpl_legs_free(cpl_legs **legs)
{
    if (!legs || !*legs) return;
    cpl_legs *L = *legs;
    free(L->s), free(L->z), free(L->w), free(L->wd), free(L->fn), free(L->ids);
    free(L);
    *legs = NULL;
}

/* Pose and velocity of one segment: the chord from (x0, z0) to (x1, z1) of the face line, its
 * deflection rates wd0, wd1 at the ends; o = +1 for the down leg (outward is +x), -1 for the up
 * leg; dir the running direction along z (+1 up, -1 down); v the belt speed. */
static int seg_place(cpl_legs *L, dem_ctx *d, int part, seg *S, double x0, double z0,
                     double x1, double z1, double wd0, double wd1, double o, double dir, double v)
{
    const double h = z1 - z0, phi = atan2(x1 - x0, h), c = cos(phi), sn = sin(phi);
    /* rotation about +y by phi: local z -> (sin, 0, cos) (the tangent), local x -> (cos, 0,
     * -sin) (the face normal on the down leg, its opposite on the up leg) */
    const double R[9] = {c, 0, sn, 0, 1, 0, -sn, 0, c};
    const double n[3] = {o * c, 0, -o * sn}, b = 0.5 * L->cfg.back_m;
    S->face[0] = 0.5 * (x0 + x1), S->face[1] = 0, S->face[2] = 0.5 * (z0 + z1);
    S->t[0] = sn, S->t[1] = 0, S->t[2] = c;
    /* the belt's material velocity at the face: along the chord at the belt speed, across at
     * the deflection's rate; the chord turns at the rate of its slope (phi ~ w') */
    S->wy = (wd1 - wd0) / h;
    for (int q = 0; q < 3; q++) S->v[q] = dir * v * S->t[q];
    S->v[0] += 0.5 * (wd0 + wd1);
    const double pos[3] = {S->face[0] - b * n[0], 0, S->face[2] - b * n[2]};
    /* the part's velocity is given at its origin (the box centre): v_face + w x (c - face) */
    const double rc[3] = {pos[0] - S->face[0], 0, pos[2] - S->face[2]};
    const double vc[3] = {S->v[0] + S->wy * rc[2], 0, S->v[2] - S->wy * rc[0]};
    const double w[3] = {0, S->wy, 0};
    memset(S->acc, 0, sizeof S->acc);
    int e = dem_part_set_pose(d, part, pos, R);
    if (!e) e = dem_part_set_velocity(d, part, vc, w);
    if (!e) e = dem_part_set_torque_point(d, part, S->face);
    return e;
}

/* The end segment next to a drum where the span deflects inward. The drive's span ends at the
 * drum's tangent point whatever its deflection, so there the chord cuts into the drum's belt
 * face and meets it at a thin re-entrant wedge, which both surfaces run into (a sphere carried
 * in was pressed 1.47 R deep at 1.58 m/s, the span 15 mm inward 64 mm above the boot drum).
 * The belt itself leaves the drum tangentially: the segment goes on the tangent from its inner
 * grid point P = (px, pz) to the belt-face circle (centre (0, zc), radius rho), its length h
 * from the tangent point; a P on or inside the circle is first moved out onto it (the chord
 * from there cut 0.8 mm into the drum and pressed a sphere 1.18 R deep). o: the leg's outward
 * sign; head: the segment reaches up to the head drum (else down to the boot). Chord ends in
 * *x0, *z0 (lower) and *x1, *z1 (upper). */
static void end_on_tangent(double px, double pz, double zc, double rho, double o, double h,
                           int head, double *x0, double *z0, double *x1, double *z1)
{
    double dx = px, dz = pz - zc, Ld = hypot(dx, dz);
    if (!(Ld > 0)) return;
    if (Ld < rho * (1 + 1e-6)) { /* P pressed onto the drum (the drive's drum support holds it
                                  * there to within load / stiffness): start from its radial
                                  * projection, whose tangent is the circle's own */
        const double f = rho * (1 + 1e-6) / Ld;
        dx *= f, dz *= f, Ld *= f;
        px = dx, pz = zc + dz;
    }
    const double c = rho / Ld, sn = sqrt(1 - c * c), ux = dx / Ld, uz = dz / Ld;
    double tx = 0, tz = 0, best = -1e9;
    for (int k = -1; k <= 1; k += 2) { /* the two tangent points; the one on the leg's side */
        const double x = rho * (c * ux - k * sn * uz), z = zc + rho * (c * uz + k * sn * ux);
        if (o * x > best) best = o * x, tx = x, tz = z;
    }
    const double lx = head ? tx - px : px - tx, lz = head ? tz - pz : pz - tz, l = hypot(lx, lz);
    if (!(l > 0)) return;
    /* the box ends at the tangent point, its end face along the drum's radius there and so
     * inside the drum, and reaches past P into the next segment (behind its face where the span
     * bends there as it does under a load). Ending at P instead put the far end past the
     * tangent point, 0.8 mm proud of the drum, an end face moving along its own normal. */
    if (l <= h) {
        if (head) *x1 = tx, *z1 = tz, *x0 = tx - h * lx / l, *z0 = tz - h * lz / l;
        else *x0 = tx, *z0 = tz, *x1 = tx + h * lx / l, *z1 = tz + h * lz / l;
    } else if (head) {
        *x0 = px, *z0 = pz, *x1 = px + h * lx / l, *z1 = pz + h * lz / l;
    } else {
        *x1 = px, *z1 = pz, *x0 = px - h * lx / l, *z0 = pz - h * lz / l;
    }
}

int cpl_legs_place(cpl_legs *L, dem_ctx *d, const drive_ctx *drive, double prescribed_v,
                   int at_rest)
{
    double u = 0; /* the boot drum's take-up travel (down) */
    if (!(prescribed_v > 0) && drive_get_drum_state(drive, NULL, NULL, &u)) return DEM_E_INPUT;
    const double face = L->cfg.face_m;
    L->u = u;
    for (int leg = 0; leg < 2; leg++) {
        double v = prescribed_v;
        if (prescribed_v > 0) {
            for (int g = 0; g <= L->M + 1; g++)
                L->z[g] = g * L->H / (L->M + 1), L->w[g] = L->wd[g] = 0;
        } else {
            int e = drive_get_span_state(drive, leg, L->z, L->w, L->wd, &v);
            if (e) return DEM_E_INPUT;
        }
        if (at_rest) {
            v = 0;
            memset(L->wd, 0, ((size_t)L->M + 2) * sizeof *L->wd);
        }
        const double o = leg == 0 ? -1 : 1, dir = leg == 0 ? 1 : -1, xp = o * L->r;
        const double rho = L->r + face, h = L->H / (L->M + 1);
        for (int g = 0; g < L->nseg; g++) {
            const int k = leg * L->nseg + g;
            double x0 = xp + L->w[g] + o * face, z0 = L->z[g];
            double x1 = xp + L->w[g + 1] + o * face, z1 = L->z[g + 1];
            if (g == 0 && o * L->w[1] < 0) /* inward at the boot end */
                end_on_tangent(x1, z1, -u, rho, o, h, 0, &x0, &z0, &x1, &z1);
            if (g == L->nseg - 1 && o * L->w[g] < 0) /* inward at the head end */
                end_on_tangent(x0, z0, L->H, rho, o, h, 1, &x0, &z0, &x1, &z1);
            int e = seg_place(L, d, L->first + k, &L->s[k], x0, z0, x1, z1, L->wd[g],
                              L->wd[g + 1], o, dir, v);
            if (e) return e;
        }
    }
    return DEM_OK;
}

void cpl_legs_step(cpl_legs *L, const dem_ctx *d, double dt)
{
    for (int k = 0; k < 2 * L->nseg; k++) {
        double F[3], Mo[3];
        dem_part_get_load(d, L->first + k, F, Mo);
        seg *S = &L->s[k];
        /* work of the part on the particles: -(F . v + M . w) dt at the torque point */
        L->work -= (F[0] * S->v[0] + F[1] * S->v[1] + F[2] * S->v[2] + Mo[1] * S->wy) * dt;
        for (int q = 0; q < 3; q++) S->acc[q] += F[q], S->acc[3 + q] += Mo[q];
    }
}

int cpl_legs_feed(cpl_legs *L, drive_ctx *drive, int m)
{
    double along[2] = {0, 0};
    const int M = L->M;
    memset(L->fn, 0, 2 * (size_t)M * sizeof *L->fn);
    for (int leg = 0; leg < 2; leg++) {
        const double dir = leg == 0 ? 1 : -1;
        for (int g = 0; g < L->nseg; g++) {
            const seg *S = &L->s[leg * L->nseg + g];
            const double F[3] = {S->acc[0] / m, S->acc[1] / m, S->acc[2] / m};
            const double My = S->acc[4] / m, h = L->H / (M + 1);
            /* along the belt: a force on the belt in the running direction drives it */
            along[leg] -= dir * (F[0] * S->t[0] + F[2] * S->t[2]);
            /* across: F_x and M_y as forces at the chord's ends g and g + 1 (their power
             * f_g wd_g + f_g+1 wd_g+1 = F_x (wd_g + wd_g+1) / 2 + M_y (wd_g+1 - wd_g) / h, the
             * segment's); the ends g = 0 and M + 1 are fixed and take theirs without work */
            const double f0 = 0.5 * F[0] - My / h, f1 = 0.5 * F[0] + My / h;
            if (g >= 1) L->fn[leg * M + g - 1] += f0;
            if (g + 1 <= M) L->fn[leg * M + g] += f1;
        }
    }
    return drive_set_span_loads(drive, along, L->fn);
}

/* Inside the belt loop: within the belt's width, between the legs' inner faces, between the
 * drum axes and outside both drums' belt-face circles. */
static int inside_loop(const cpl_legs *L, double x, double y, double z)
{
    const double rho = L->r + L->cfg.face_m, zb = -L->u, zh = L->H;
    if (!(fabs(y) < 0.5 * L->cfg.width_m && fabs(x) < rho - L->cfg.back_m && z > zb && z < zh))
        return 0;
    return hypot(x, z - zb) > rho && hypot(x, z - zh) > rho;
}

int cpl_legs_take_inside(cpl_legs *L, dem_ctx *d, long *n, double *mass_kg)
{
    *n = 0, *mass_kg = 0;
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    size_t k = 0;
    for (size_t i = 0; i < v.n; i++) {
        if (!inside_loop(L, v.x[i], v.y[i], v.z[i]) || (v.clump && v.clump[i] >= 0)) continue;
        if (k == L->cap_ids) {
            const size_t cap = L->cap_ids ? 2 * L->cap_ids : 64;
            int64_t *p = realloc(L->ids, cap * sizeof *p);
            if (!p) return DEM_E_NOMEM;
            L->ids = p, L->cap_ids = cap;
        }
        L->ids[k++] = v.id[i];
        *mass_kg += v.m[i];
    }
    for (size_t j = 0; j < k; j++) {
        const int rc = dem_particle_remove(d, L->ids[j]);
        if (rc) return rc;
    }
    *n = (long)k;
    return DEM_OK;
}

double cpl_legs_work(const cpl_legs *L) { return L ? L->work : 0; }

void cpl_legs_reset_work(cpl_legs *L)
{
    if (L) L->work = 0;
}

void cpl_legs_parts(const cpl_legs *L, int *first, int *per_leg)
{
    *first = L ? L->first : -1;
    *per_leg = L ? L->nseg : 0;
}

void cpl_legs_set_work(cpl_legs *L, double work_J)
{
    if (L) L->work = work_J;
}
