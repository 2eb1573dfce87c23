/* The filling observer's settings of a coupled elevator case (cpl/filling.h). */
#include <cpl/filling.h>

#include <math.h>

#include <dem/dem.h>
#include <drive/ctx.h>

/* The return box of the circulation: the down shaft between the down-leg buckets' reach
 * (+ 8 mm) and the outer wall (- 0.01 m), as wide as a bucket + 20 mm each side, from 0.4 r to
 * 2.4 r above the boot axis; the particles slide down the boot slope into the trough, as from
 * a return chute. They re-enter as the first particle of the run (radius, material). */
static void circulation_box(cpl_filling_settings *fs, cpl_sim *sim,
                            const mdl_elevator_settings *S)
{
    dem_particle_view v;
    dem_particle_get_view(cpl_sim_get_dem(sim), &v);
    const double r = drive_get_params(cpl_sim_get_drive(sim))->drum_radius_m;
    const double hy = S->cavity_half_width_m + 0.02;
    const double lo[3] = {r + S->cavity_reach_m + 0.008, -hy, 0.4 * r},
                 hi[3] = {S->discharge_x_m - 0.01, hy, 2.4 * r};
    for (int q = 0; q < 3; q++) fs->return_lo_m[q] = lo[q], fs->return_hi_m[q] = hi[q];
    fs->return_radius_m = v.n ? v.r[0] : 0.003;
    fs->return_material = v.n ? v.mat[0] : 0;
    fs->return_seed = 1;
}

void cpl_filling_settings_for_case(cpl_filling_settings *fs, cpl_sim *sim,
                                   const mdl_elevator_settings *S, int circulate)
{
    fs->bucket_vert = S->bucket_vert, fs->bucket_nv = S->bucket_nv;
    fs->bucket_tri = S->bucket_tri, fs->bucket_nt = S->bucket_nt;
    if (isnan(fs->discharge_x_m)) fs->discharge_x_m = S->discharge_x_m;
    if (isnan(fs->bulk_density_kg_m3)) fs->bulk_density_kg_m3 = S->bulk_density_kg_m3;
    if (circulate) circulation_box(fs, sim, S);
}
