/* Archard wear account (dem/wear.h) against an analytic case: a 6 mm ABS sphere slides at a
 * constant 0.2 m/s, without spin, across a tessellated steel square (h = 2 mm cells, each split
 * along its diagonal) under gravity, mu_s = 0.4. The test holds the sphere's velocity at
 * (0.2, 0, 0) m/s and its spin at 0 after every step, so the contact is in gross sliding the
 * whole time: |F_t| = mu F_n, F_n = m g, slip speed 0.2 m/s.
 *
 * Claims (tolerance 1 %, the brief's figure; the sources of error are the tessellated contact,
 * exact to rounding, and the velocity drift within a step, mu g dt / 2 = 1e-6 m/s):
 *  - total sliding work = mu m g d, with d the distance the sphere travelled;
 *  - load-distance integral = m g d, normal impulse = m g T, worn volume = k_w W / H;
 *  - the work lands where the sphere went: zero (exactly) on every triangle the path of the
 *    contact point does not touch; mu m g h on each of the 10 cells it crosses; within a cell,
 *    the share of the triangle below the diagonal is the fraction of the path under it (0.7);
 *  - a restart written half-way continues the account bit for bit;
 *  - bad constants are refused, a part without wear has no account, reset zeroes it. */
#include <dem/dem.h>
#include <dem/part.h>
#include <dem/wear.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "parts_common.h"

#define MU 0.4
#define H_CELL 2e-3
#define N_HALF 8          /* square [-16, 16] mm */
#define V_SLIDE 0.2       /* m/s */
#define X_START (-10e-3)  /* a grid line */
#define Y_PATH (0.3 * H_CELL)
#define K_W 1e-4
#define HARD_PA 2e9

typedef struct {
    dem_ctx *ctx;
    int mesh, plane;
    int64_t id;
    size_t nt;
} wcase;

static int make_case(wcase *c)
{
    setup s = make_ctx(0.5, MU);
    c->ctx = s.ctx;
    double *v;
    int *t;
    size_t nv;
    tess_square(N_HALF, H_CELL, &v, &nv, &t, &c->nt);
    int rc = dem_part_create_trimesh(c->ctx, v, nv, t, c->nt, s.steel, &c->mesh);
    free(v);
    free(t);
    if (fail_msg(c->ctx, rc, "trimesh")) return rc;
    /* a second part, far below, without wear */
    const double p0[3] = {0, 0, -1}, n[3] = {0, 0, 1};
    if (fail_msg(c->ctx, dem_part_create_plane(c->ctx, p0, n, s.steel, &c->plane), "plane"))
        return 1;
    if (fail_msg(c->ctx, dem_part_set_wear(c->ctx, c->mesh, K_W, HARD_PA), "wear")) return 1;
    const double mg = sphere_mass(R_SPHERE) * DEM_GRAVITY_EARTH_M_S2;
    dem_particle p = {.x_m = {X_START, Y_PATH, R_SPHERE - hertz_overlap(mg, R_SPHERE)},
                      .v_m_s = {V_SLIDE, 0, 0}, .radius_m = R_SPHERE, .material = s.abs};
    if (fail_msg(c->ctx, dem_particle_add(c->ctx, &p, 0, &c->id), "add")) return 1;
    return fail_msg(c->ctx, dem_ctx_init(c->ctx), "init");
}

/* n steps of the driven slide. */
static int slide(wcase *c, long n)
{
    const double v[3] = {V_SLIDE, 0, 0}, w[3] = {0, 0, 0};
    for (long k = 0; k < n; k++) {
        if (fail_msg(c->ctx, dem_ctx_step(c->ctx, 1), "step")) return 1;
        dem_particle_set_velocity(c->ctx, c->id, v, w);
    }
    return 0;
}

int main(void)
{
    wcase c;
    if (make_case(&c)) return 1;
    const double dt = dem_ctx_get_dt(c.ctx), T = 0.1;
    const long n = (long)(T / dt + 0.5);
    if (slide(&c, n)) return 1;
    dem_particle q;
    dem_particle_get(c.ctx, c.id, &q);
    const double d = q.x_m[0] - X_START, m = sphere_mass(R_SPHERE),
                 mg = m * DEM_GRAVITY_EARTH_M_S2;
    printf("slid %.6f m in %.4f s (%ld steps of %.3g s), y drift %.3g m\n", d, n * dt, n, dt,
           q.x_m[1] - Y_PATH);

    const size_t nt = c.nt;
    double *W = calloc(nt, sizeof *W), *L = calloc(nt, sizeof *L), *J = calloc(nt, sizeof *J),
           *V = calloc(nt, sizeof *V), *xyz = malloc(9 * nt * sizeof *xyz);
    EXPECT_CODE(dem_part_get_wear(c.ctx, c.mesh, W, L, J, V, nt), DEM_OK, "get wear");
    dem_part_get_triangles(c.ctx, c.mesh, xyz, nt);
    double Ws = 0, Ls = 0, Js = 0, Vs = 0, W_off = 0;
    /* per cell column crossed: work of the cell, and of its triangle below the diagonal */
    double cellW[2 * N_HALF] = {0}, lowW[2 * N_HALF] = {0};
    for (size_t t = 0; t < nt; t++) {
        Ws += W[t];
        Ls += L[t];
        Js += J[t];
        Vs += V[t];
        const double *a = xyz + 9 * t;
        double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, yc = 0;
        for (int k = 0; k < 3; k++) {
            x0 = fmin(x0, a[3 * k]), x1 = fmax(x1, a[3 * k]);
            y0 = fmin(y0, a[3 * k + 1]), y1 = fmax(y1, a[3 * k + 1]);
            yc += a[3 * k + 1] / 3;
        }
        /* the contact point runs along y = Y_PATH, x in [X_START, X_START + d] */
        const int on_path = y0 <= Y_PATH && y1 >= Y_PATH && x1 >= X_START && x0 <= X_START + d;
        if (!on_path) {
            W_off += W[t];
            continue;
        }
        const int col = (int)floor((x0 - X_START) / H_CELL + 0.5);
        if (col >= 0 && col < 2 * N_HALF) {
            cellW[col] += W[t];
            if (yc < 0.5 * H_CELL) lowW[col] += W[t]; /* (x_i,y_j),(x_i+h,y_j),(x_i+h,y_j+h) */
        }
    }
    EXPECT_REL(Ws, MU * mg * d, 0.01, "sliding work sum = mu m g d [J]");
    EXPECT_REL(Ls, mg * d, 0.01, "load-distance sum = m g d [N m]");
    EXPECT_REL(Js, mg * n * dt, 0.01, "normal impulse sum = m g T [N s]");
    EXPECT_REL(Vs, K_W * MU * mg * d / HARD_PA, 0.01, "worn volume = k_w mu m g d / H [m^3]");
    EXPECT_ABS(W_off, 0.0, 0.0, "work on triangles off the path [J]");
    const int ncol = (int)lround(d / H_CELL);
    EXPECT_TRUE(ncol == 10, "the sphere crossed 10 cells");
    for (int k = 0; k < ncol; k++) {
        char what[96];
        /* the last cell is short of full by the rounding of the travelled distance */
        const double len = fmin(H_CELL, d - k * H_CELL);
        snprintf(what, sizeof what, "cell %d of the path: work = mu m g (path in it) [J]", k);
        EXPECT_REL(cellW[k], MU * mg * len, 0.01, what);
        snprintf(what, sizeof what, "cell %d: share below the diagonal = 0.7", k);
        EXPECT_REL(lowW[k] / cellW[k], 0.7, 0.01, what);
    }

    /* restart half-way: the account continues bit for bit */
    {
        wcase a, b;
        if (make_case(&a) || make_case(&b)) return 1;
        const char *rs = "wear_restart.h5";
        slide(&a, n / 2);
        EXPECT_CODE(dem_io_restart_write(a.ctx, rs), DEM_OK, "restart write");
        slide(&a, n / 2);
        dem_part_reset_wear(b.ctx, b.mesh); /* b has its own (empty) account until the read */
        EXPECT_CODE(dem_io_restart_read(b.ctx, rs), DEM_OK, "restart read");
        slide(&b, n / 2);
        double *Wa = calloc(nt, sizeof *Wa), *Wb = calloc(nt, sizeof *Wb),
               *Ja = calloc(nt, sizeof *Ja), *Jb = calloc(nt, sizeof *Jb);
        dem_part_get_wear(a.ctx, a.mesh, Wa, NULL, Ja, NULL, nt);
        dem_part_get_wear(b.ctx, b.mesh, Wb, NULL, Jb, NULL, nt);
        EXPECT_TRUE(!memcmp(Wa, Wb, nt * sizeof *Wa) && !memcmp(Ja, Jb, nt * sizeof *Ja),
                    "resumed run's wear account bit-identical to the straight run's");
        double s = 0;
        for (size_t t = 0; t < nt; t++) s += Wb[t];
        EXPECT_REL(s, Ws, 1e-12, "resumed run's sliding work = the first run's [J]");
        free(Wa), free(Wb), free(Ja), free(Jb);
        remove(rs);
        dem_ctx_free(&a.ctx);
        dem_ctx_free(&b.ctx);
    }

    /* API contract */
    EXPECT_CODE(dem_part_set_wear(c.ctx, c.mesh, -1.0, HARD_PA), DEM_E_INPUT, "k_w < 0 refused");
    EXPECT_HAS(dem_ctx_errmsg(c.ctx), "k_w", "message names k_w");
    EXPECT_CODE(dem_part_set_wear(c.ctx, c.mesh, K_W, 0.0), DEM_E_INPUT, "H = 0 refused");
    EXPECT_HAS(dem_ctx_errmsg(c.ctx), "hardness_Pa", "message names hardness_Pa");
    EXPECT_CODE(dem_part_get_wear(c.ctx, c.plane, W, NULL, NULL, NULL, 2), DEM_E_INPUT,
                "a part without wear has no account");
    int on;
    double kw, hp;
    dem_part_get_wear_params(c.ctx, c.mesh, &on, &kw, &hp);
    EXPECT_TRUE(on == 1 && kw == K_W && hp == HARD_PA, "constants read back");
    dem_part_reset_wear(c.ctx, c.mesh);
    dem_part_get_wear(c.ctx, c.mesh, W, L, J, V, nt);
    double z = 0;
    for (size_t t = 0; t < nt; t++) z += fabs(W[t]) + fabs(L[t]) + fabs(J[t]) + fabs(V[t]);
    EXPECT_ABS(z, 0.0, 0.0, "reset zeroes the account");
    free(W), free(L), free(J), free(V), free(xyz);
    dem_ctx_free(&c.ctx);
    return check_summary();
}
