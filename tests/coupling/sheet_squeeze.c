/* A sphere squeezed between a kinematically driven sheet (zero-thickness, two-sided trimesh, as
 * a bucket) and a rigid wall must not pass through the sheet, and the DEM's energy account must
 * close with no dissipation where none is possible (docs/coupled-run.md, shaped-boot scooping:
 * spheres jammed between a bucket and the trough lost from the domain, the DEM's dissipation
 * counter negative).
 *
 * Set-up (zero gravity, restitution 1, no friction, no rolling resistance: the contacts are
 * purely elastic Hertz springs, so all the work the sheet puts in is stored or returned):
 * a 3 mm ABS sphere resting on a steel plane z = 0; a soft sheet (G = 2e6 Pa, a tessellated
 * 20 x 20 mm square, normals +z, the sphere on its -z side) comes down at V = 0.05 m/s from
 * z = 2R + 0.2 mm to z = 0.3 R, holds 2 ms, and goes back up at V to where it started. The
 * sheet is 400x softer than the wall contact, so the sphere stays on the wall (overlap there
 * ~1e-2 R) and the sheet's overlap reaches 1.7 R: the sheet passes the sphere centre at
 * z = R.
 *
 * Checks:
 * (1) the sphere is not shot through the sheet: its centre never rises above the sheet's start
 *     height z0 and ends where it began, on the wall (z = R within 1 %). With the contact that
 *     follows the closest point to either side (dem_part_set_sheet_side 0) the normal flips as
 *     the sheet passes the centre and the sphere leaves through the sheet with the elastic
 *     energy of an overlap of one radius (0.09 J here: measured, it flies 4 m in the run);
 * (2) at the end (sheet back at the start, no contact) the sphere is nearly at rest: its
 *     kinetic energy is below 1e-3 of the largest elastic energy of the squeeze (the spring
 *     gives back what it took; 1e-3 covers the wall contact's oscillation, no damping);
 * (3) dissipated energy of the DEM's account |D| < 1e-3 of the largest elastic energy
 *     (elastic contacts: D is the integrator's energy error only) and the sheet's net work
 *     W_in (= kinetic + elastic + D at the end) below the same bound: what the sheet put in on
 *     the way down it took back on the way up;
 * (4) the diagnostics (dem/diag.h) see it: deepest sphere-part overlap 1.7 R within 2 %,
 *     contact-steps behind the sheet > 0. */
#include <dem/dem.h>
#include <dem/diag.h>
#include <dem/part.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"

#define R_S 0.003

typedef struct {
    double zmax;        /* largest sphere centre height over the run [m] */
    double z_end;       /* at the end */
    double U_max;       /* largest elastic energy [J] */
    double ke_end, diss_end, win_end, U_end;
    double ov_max_R;
    long behind;
} result;

static void run(int keep_side, result *res)
{
    dem_ctx *c = NULL;
    dem_ctx_create(&c);
    const dem_material a = {.name = "abs", .density_kg_m3 = 1780, .G_Pa = 8.89e8, .nu = 0.35};
    const dem_material st = {.name = "steel", .density_kg_m3 = 7850, .G_Pa = 8.08e10, .nu = 0.30};
    const dem_material so = {.name = "soft-sheet", .density_kg_m3 = 1000, .G_Pa = 2e6, .nu = 0.35};
    int ma, ms, mo;
    dem_material_add(c, &a, &ma);
    dem_material_add(c, &st, &ms);
    dem_material_add(c, &so, &mo);
    dem_pair p = dem_pair_default();
    p.restitution = 1.0;
    p.mu_s = 0.0;
    p.mu_r = 0.0;
    p.rolling = "none";
    for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++) dem_pair_set(c, i, j, &p);
    const double g0[3] = {0, 0, 0};
    dem_ctx_set_gravity(c, g0);
    dem_ctx_set_max_impact_speed(c, 1.0);
    dem_ctx_set_dt(c, 2e-6); /* 0.14 T_R of the sphere; ~30 steps per period of the wall spring
                              * at the deepest squeeze */
    const double p0[3] = {0, 0, 0}, n[3] = {0, 0, 1};
    int wall, sheet;
    dem_part_create_plane(c, p0, n, ms, &wall);
    /* 20 x 20 mm square, 4 x 4 cells, normals +z */
    double v[3 * 25];
    int t[3 * 32], nt = 0;
    for (int j = 0; j < 5; j++)
        for (int i = 0; i < 5; i++) {
            v[3 * (5 * j + i)] = -0.01 + 0.005 * i;
            v[3 * (5 * j + i) + 1] = -0.01 + 0.005 * j;
            v[3 * (5 * j + i) + 2] = 0;
        }
    for (int j = 0; j < 4; j++)
        for (int i = 0; i < 4; i++) {
            const int a0 = 5 * j + i, a1 = a0 + 1, b0 = a0 + 5, b1 = b0 + 1;
            const int q[6] = {a0, a1, b1, a0, b1, b0};
            for (int k = 0; k < 6; k++) t[3 * nt + k] = q[k];
            nt += 2;
        }
    if (dem_part_create_trimesh(c, v, 25, t, (size_t)nt, mo, &sheet)) {
        printf("FAIL trimesh: %s\n", dem_ctx_errmsg(c));
        exit(1);
    }
    dem_part_set_sheet_side(c, sheet, keep_side);
    const double z0 = 2 * R_S + 2e-4, z1 = 0.3 * R_S, V = 0.05, hold = 2e-3;
    const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    {
        const double pos[3] = {0, 0, z0};
        dem_part_set_pose(c, sheet, pos, I);
    }
    dem_particle sp = {.x_m = {0, 0, R_S}, .radius_m = R_S, .material = ma};
    int64_t id;
    dem_particle_add(c, &sp, 0, &id);
    if (dem_ctx_init(c) || dem_diag_enable(c, 1)) {
        printf("FAIL init: %s\n", dem_ctx_errmsg(c));
        exit(1);
    }
    const double dt = dem_ctx_get_dt(c), T1 = (z0 - z1) / V, T = 2 * T1 + hold;
    const long nst = (long)ceil(T / dt);
    res->zmax = -INFINITY;
    res->U_max = 0;
    for (long k = 0; k < nst; k++) {
        /* the sheet's pose at the end of the step (forces are evaluated there) */
        const double te = (k + 1) * dt;
        double z, vz;
        if (te < T1) z = z0 - V * te, vz = -V;
        else if (te < T1 + hold) z = z1, vz = 0;
        else if (te < T) z = z1 + V * (te - T1 - hold), vz = V;
        else z = z0, vz = 0;
        const double pos[3] = {0, 0, z}, vel[3] = {0, 0, vz}, w[3] = {0, 0, 0};
        dem_part_set_pose(c, sheet, pos, I);
        dem_part_set_velocity(c, sheet, vel, w);
        if (dem_ctx_step(c, 1)) {
            printf("FAIL step: %s\n", dem_ctx_errmsg(c));
            exit(1);
        }
        dem_particle q;
        if (dem_particle_get(c, id, &q)) break; /* left (no domain set: cannot) */
        if (q.x_m[2] > res->zmax) res->zmax = q.x_m[2];
        res->z_end = q.x_m[2];
        dem_energy e;
        dem_ctx_get_energy(c, &e);
        if (e.elastic_J > res->U_max) res->U_max = e.elastic_J;
    }
    dem_energy e;
    dem_ctx_get_energy(c, &e);
    res->ke_end = e.kinetic_J + e.rotational_J;
    res->diss_end = e.dissipated_J;
    res->U_end = e.elastic_J;
    res->win_end = res->ke_end + res->U_end + res->diss_end; /* zero gravity: no potential */
    dem_diag_contacts dc;
    dem_diag_get_contacts(c, &dc);
    res->ov_max_R = dc.part_overlap_R;
    res->behind = dc.behind_steps;
    printf("# keep_side %d: sphere height max %.4g mm, end %.4g mm; U max %.4g J; end: kinetic %.4g J, "
           "elastic %.3g J, dissipated %.4g J, sheet work %.4g J; deepest part overlap %.4f R; "
           "behind-sheet contact-steps %ld\n", keep_side, 1e3 * res->zmax, 1e3 * res->z_end, res->U_max,
           res->ke_end, res->U_end, res->diss_end, res->win_end, res->ov_max_R, res->behind);
    dem_ctx_free(&c);
}

int main(void)
{
    result r;
    run(1, &r);
    EXPECT_TRUE(r.zmax < 2 * R_S + 2e-4, "the sphere centre stays below the sheet's start height");
    EXPECT_REL(r.z_end, R_S, 0.01, "the sphere's height at the end (on the wall) [m]");
    EXPECT_ABS(r.ke_end / r.U_max, 0.0, 1e-3, "kinetic energy at the end / largest elastic energy");
    EXPECT_ABS(r.diss_end / r.U_max, 0.0, 1e-3, "dissipated (elastic contacts) / largest elastic");
    EXPECT_ABS(r.win_end / r.U_max, 0.0, 1e-3, "net work of the sheet / largest elastic energy");
    EXPECT_REL(r.ov_max_R, 1.7, 0.02, "deepest sphere-part overlap / R (sheet at 0.3 R)");
    EXPECT_TRUE(r.behind > 0, "diagnostics count contact-steps with the centre behind the sheet");
    /* the contact that follows the closest point to either side: shown, not asserted */
    result o;
    run(0, &o);
    return check_summary();
}
