/* tests/coupling/cpl_fixture.h: a small coupled system for the coupling tests: the validation
 * elevator's drive train (models/data/validation-elevator.yaml, overridable), the sheet's
 * bucket on every belt bucket, ABS spheres of Table 6.1/6.2 (G scaled down for the step, stated
 * per test) placed in one bucket's cavity. Header-only so each test stays one .c file. */
#ifndef ELEVSIM_TESTS_CPL_FIXTURE_H
#define ELEVSIM_TESTS_CPL_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "lab_bucket.h"

#include <cpl/sim.h>
#include <dem/dem.h>
#include <dem/part.h>
#include <drive/ctx.h>
#include <mdl/bucket.h>
#include <mdl/machine.h>

typedef struct {
    double f_Hz;          /* converter frequency, held */
    double v0_m_s;        /* initial belt speed (no start-up transient) */
    double G_scale;       /* particle and bucket shear modulus factor (speed) */
    int n_particles;      /* spheres in the cavity of bucket `fill_bucket` */
    int fill_bucket;
    int exchange_every;
    double EA_scale;      /* belt stiffness factor (consistency check: very stiff belt) */
    int prescribed;       /* cpl_settings.prescribed_speed_m_s = v0 when set */
    unsigned long seed;
} fix_opts;

static inline fix_opts fix_defaults(void)
{
    fix_opts o = {.f_Hz = 40, .v0_m_s = 0.79, .G_scale = 0.01, .n_particles = 60,
                  .fill_bucket = 12, .exchange_every = 1, .EA_scale = 1, .seed = 7};
    return o;
}

static inline int fix_drive(mdl_ctx *m, const fix_opts *o, drive_ctx **out)
{
    char path[4096];
    drive_params p;
    *out = NULL;
    if (mdl_machine_path(m, "validation-elevator", path, sizeof path) ||
        mdl_machine_load(m, path, &p)) {
        fprintf(stderr, "machine: %s\n", mdl_ctx_errmsg(m));
        return -1;
    }
    p.belt_EA_N *= o->EA_scale;
    if (drive_ctx_create(&p, out)) {
        fprintf(stderr, "drive: %s\n", drive_ctx_errmsg(*out));
        return -1;
    }
    const double t[1] = {0}, f[1] = {o->f_Hz};
    if (drive_set_schedule(*out, 1, t, f) || drive_set_initial_speed(*out, o->v0_m_s)) {
        fprintf(stderr, "drive: %s\n", drive_ctx_errmsg(*out));
        return -1;
    }
    return 0;
}

/* The ABS spheres (Table 6.1, G scaled by G_scale) and the printed ABS of buckets and belt face
 * (density rho_printed_kg_m3) with Table 6.2's pairs (rolling friction only when `rolling`), 3 mm
 * spheres, impacts up to 3 m/s, seed `seed`: material indices in *mp, *mb. */
static inline int fix_abs_dem(dem_ctx *d, double G_scale, double rho_printed_kg_m3, int rolling,
                              unsigned long seed, int *mp, int *mb)
{
    const dem_material abs_p = {"ABS particles", 1780, 0, 8.89e8 * G_scale, 0.35};
    const dem_material abs_b = {"ABS printed", rho_printed_kg_m3, 0, 8.89e8 * G_scale, 0.35};
    int rc = dem_material_add(d, &abs_p, mp) || dem_material_add(d, &abs_b, mb);
    dem_pair pp = dem_pair_default(), pb = dem_pair_default(), bb = dem_pair_default();
    pp.restitution = 0.49, pp.mu_s = 0.40, pp.mu_r = rolling ? 0.021 : 0;
    pb.restitution = 0.34, pb.mu_s = 0.54, pb.mu_r = rolling ? 0.024 : 0;
    if (!rc) rc = dem_pair_set(d, *mp, *mp, &pp) || dem_pair_set(d, *mp, *mb, &pb) ||
                  dem_pair_set(d, *mb, *mb, &bb);
    if (!rc) rc = dem_ctx_set_seed(d, seed) || dem_ctx_set_radius_range(d, 0.003, 0.003) ||
                  dem_ctx_set_max_impact_speed(d, 3.0);
    return rc;
}

/* The fixture's drive (fix_defaults) and a new DEM of the ABS spheres and the printed ABS of
 * buckets and belt face (2180 kg/m3, G / 100; fix_abs_dem, seed 3): the set-up of the drum and
 * belt-leg tests. Both are handed over on success; on failure the caller frees what is set. */
static inline int fix_drive_dem(int rolling, drive_ctx **drv, dem_ctx **d, int *mp, int *mb)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    const fix_opts o = fix_defaults();
    *drv = NULL, *d = NULL;
    int rc = fix_drive(m, &o, drv);
    mdl_ctx_free(&m);
    if (!rc) rc = dem_ctx_create(d);
    if (!rc) rc = fix_abs_dem(*d, 0.01, 2180, rolling, 3, mp, mb);
    return rc;
}

/* The settings of the belt-leg tests: no buckets in the DEM, the belt on the legs as DEM parts
 * of material mb, 0.12 m wide, its face `face` outward of the pitch line, `back` deep. */
static inline cpl_settings fix_legs_settings(int mb, double face, double back)
{
    cpl_settings s = cpl_settings_default();
    s.buckets_in_dem = 0;
    s.bucket_material = mb;
    s.belt_legs = (cpl_belt_legs){.on = 1, .material = mb, .width_m = 0.12, .face_m = face,
                                  .back_m = back};
    return s;
}

/* Create, init and run the coupled sim of d and drv (both handed over) to t_end_s; prints the
 * coupling's message on failure. The caller frees *sim in any case. */
static inline int fix_run_sim(dem_ctx *d, drive_ctx *drv, const cpl_settings *s, double t_end_s,
                          cpl_sim **sim)
{
    int rc = cpl_sim_create(d, drv, s, sim);
    if (!rc) rc = cpl_sim_init(*sim);
    if (!rc) rc = cpl_sim_advance_to(*sim, t_end_s);
    if (rc) fprintf(stderr, "cpl: %s\n", cpl_sim_errmsg(*sim));
    return rc;
}

/* Fill: spheres on a cubic lattice inside the cavity of bucket k at its initial pose. */
static inline int fix_fill(dem_ctx *d, mdl_ctx *m, const fix_opts *o, int mat, const mdl_bucket *b)
{
    if (o->n_particles <= 0) return 0;
    drive_ctx *tmp = NULL;
    if (fix_drive(m, o, &tmp) || drive_ctx_init(tmp)) {
        drive_ctx_free(&tmp);
        return -1;
    }
    double pos[3], a, vb[3], om;
    drive_get_bucket_pose(tmp, o->fill_bucket, pos, &a, vb, &om);
    drive_ctx_free(&tmp);
    double R[9];
    cpl_bucket_rotation(a, R);
    const double rad = 0.003, gap = 2.05 * rad;
    /* cavity box: x (outward) from rear wall + wall to ~ bottom depth, y within the width */
    const double x0 = b->rear_offset_m + b->wall_m + rad * 1.1;
    const double x1 = b->rear_offset_m + b->projection_m - b->height_m * tan(b->front_tilt_rad);
    const double y0 = -0.5 * b->width_m + b->wall_m + rad * 1.1;
    const double z0 = b->wall_m + rad * 1.1;
    int nx = (int)((x1 - x0) / gap), ny = (int)((-2 * y0) / gap) + 1, added = 0;
    if (nx < 1) nx = 1;
    for (int kz = 0; added < o->n_particles && kz < 40; kz++)
        for (int ky = 0; added < o->n_particles && ky < ny; ky++)
            for (int kx = 0; added < o->n_particles && kx < nx; kx++) {
                double l[3] = {x0 + kx * gap, y0 + ky * gap, z0 + kz * gap}, w[3];
                for (int i = 0; i < 3; i++)
                    w[i] = pos[i] + R[3 * i] * l[0] + R[3 * i + 1] * l[1] + R[3 * i + 2] * l[2];
                /* riding with the bucket from the start (on the up leg om ~ 0) */
                dem_particle p = {.x_m = {w[0], w[1], w[2]}, .v_m_s = {vb[0], vb[1], vb[2]},
                                  .radius_m = rad, .material = mat};
                if (dem_particle_add(d, &p, 0, NULL)) return -1;
                added++;
            }
    return 0;
}

/* The coupled sim of the fixture. */
static inline int fix_sim(const fix_opts *o, cpl_sim **out)
{
    *out = NULL;
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    drive_ctx *drv = NULL;
    dem_ctx *d = NULL;
    int rc = fix_drive(m, o, &drv);
    if (!rc) rc = dem_ctx_create(&d);
    int mp = 0, mb = 0;
    if (!rc) rc = fix_abs_dem(d, o->G_scale, 1780, 1, o->seed, &mp, &mb);
    mdl_bucket b = lab_bucket();
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    if (!rc) rc = mdl_bucket_mesh(m, &b, vert, tri);
    if (!rc) rc = fix_fill(d, m, o, mp, &b);
    if (!rc && o->n_particles <= 0) { /* one idle sphere far off, so the DEM has a step */
        dem_particle p = {.x_m = {1, 0, -1}, .radius_m = 0.003, .material = mp};
        const double g0[3] = {0, 0, 0};
        rc = dem_particle_add(d, &p, 0, NULL) || dem_ctx_set_gravity(d, g0);
    }
    if (rc) {
        fprintf(stderr, "fixture: %s %s\n", mdl_ctx_errmsg(m), d ? dem_ctx_errmsg(d) : "");
        mdl_ctx_free(&m);
        dem_ctx_free(&d);
        drive_ctx_free(&drv);
        return -1;
    }
    mdl_ctx_free(&m);
    cpl_settings s = cpl_settings_default();
    s.exchange_every = o->exchange_every;
    s.bucket_material = mb;
    s.bucket_vert = vert, s.bucket_nv = MDL_BUCKET_NV;
    s.bucket_tri = tri, s.bucket_nt = MDL_BUCKET_NT;
    if (o->prescribed) s.prescribed_speed_m_s = o->v0_m_s;
    rc = cpl_sim_create(d, drv, &s, out);
    if (!rc) rc = cpl_sim_init(*out);
    if (rc) {
        fprintf(stderr, "cpl: %s\n", cpl_sim_errmsg(*out));
        cpl_sim_free(out);
        return -1;
    }
    return 0;
}

#endif
