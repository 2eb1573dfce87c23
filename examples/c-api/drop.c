/* A program on elevsim's C libraries, built against an installed tree (README.md here):
 *   - reads the shipped validation elevator (found in the data directory, mdl/data.h) and prints
 *     its drum radius and head height;
 *   - drops one 6 mm ABS sphere onto a steel plane with the DEM and prints where it rests.
 * Exit status 0 when both work and the sphere rests on the plane (z = r within 1 %). */
#include <math.h>
#include <stdio.h>

#include <dem/dem.h>
#include <dem/material.h>
#include <dem/part.h>
#include <dem/particle.h>
#include <drive/params.h>
#include <mdl/ctx.h>
#include <mdl/data.h>
#include <mdl/machine.h>

int main(void)
{
    /* the machine from the data directory */
    mdl_ctx *m = NULL;
    char path[4200];
    drive_params P;
    if (mdl_ctx_create(&m)) return 1;
    if (mdl_machine_path(m, "validation-elevator", path, sizeof path) ||
        mdl_machine_load(m, path, &P)) {
        fprintf(stderr, "drop: %s\n", mdl_ctx_errmsg(m));
        mdl_ctx_free(&m);
        return 1;
    }
    printf("machine %s: drum radius %.4g m, head height %.4g m (data %s)\n", path,
           P.drum_radius_m, P.head_height_m, mdl_data_dir());
    mdl_ctx_free(&m);

    /* one sphere on a plane */
    dem_ctx *d = NULL;
    int abs_id, steel, plane, rc = dem_ctx_create(&d);
    const dem_material abs_m = {"abs", 1040, 0, 0.9e9, 0.35}, steel_m = {"steel", 7800, 0, 79e9, 0.3};
    const double g[3] = {0, 0, -9.81}, pt[3] = {0, 0, 0}, up[3] = {0, 0, 1};
    if (!rc) rc = dem_material_add(d, &abs_m, &abs_id);
    if (!rc) rc = dem_material_add(d, &steel_m, &steel);
    dem_pair pr = dem_pair_default();
    pr.restitution = 0.3;
    if (!rc) rc = dem_pair_set(d, abs_id, steel, &pr);
    if (!rc) rc = dem_pair_set(d, abs_id, abs_id, &pr);
    if (!rc) rc = dem_ctx_set_gravity(d, g);
    if (!rc) rc = dem_part_create_plane(d, pt, up, steel, &plane);
    const dem_particle s = {.x_m = {0, 0, 0.02}, .radius_m = 0.003, .material = abs_id};
    int64_t id = 0;
    if (!rc) rc = dem_particle_add(d, &s, 0, &id);
    if (!rc) rc = dem_ctx_init(d);
    if (!rc) rc = dem_ctx_step(d, (long)ceil(0.5 / dem_ctx_get_dt(d)));
    dem_particle out = {0};
    if (!rc) rc = dem_particle_get(d, id, &out);
    if (rc) {
        fprintf(stderr, "drop: %s\n", dem_ctx_errmsg(d));
        dem_ctx_free(&d);
        return 1;
    }
    printf("sphere after %.3f s: z = %.6f m (radius %.4f m)\n", dem_ctx_get_time(d), out.x_m[2],
           out.radius_m);
    dem_ctx_free(&d);
    return fabs(out.x_m[2] - s.radius_m) < 0.01 * s.radius_m ? 0 : 1;
}
