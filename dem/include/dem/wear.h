/* dem/wear.h: Archard-type wear of machine parts (buckets, casings, chutes).
 *
 * Model: Archard (1953), "Contact and rubbing of flat surfaces", J. Appl. Phys. 24, 981-988:
 * the volume worn off a surface is proportional to the load and the sliding distance and
 * inversely proportional to the hardness of the softer surface, V = K F_n s / H. We use it in
 * its energy (shear-work) form, V = k_w W_slide / H, with W_slide the work of the tangential
 * contact force over the slip, sum -F_t . v_t dt over the steps in gross sliding (|F_t| at the
 * Coulomb limit mu F_n). Then F_t = mu F_n, so the two forms agree with K = mu k_w, and the
 * energy form needs no friction coefficient at the wear stage. A sticking contact adds
 * nothing: its tangential spring loads and unloads elastically and removes no material (and
 * counting |F_t . v_t| there would charge a sphere at rest in a vibrating bucket). The sliding
 * work is part of the contacts' dissipation, so the wear account never holds more energy
 * than the contacts dissipated. The load-distance integral of Archard's own form,
 * sum F_n |v_t| dt over the same sliding steps, is kept as well, so either can be used.
 *
 * Per part: the constants k_w and H belong to a part (a part has one material; give two parts
 * of one material the same constants). Per triangle of the part's surface (dem/part.h: a
 * mesh's own triangles, the display tessellation of a primitive), from the moment wear is
 * switched on, the solver adds at every step, for each sphere contact whose load goes to that
 * triangle (the triangle nearest the contact point):
 *   sliding work        W [J]     += -F_t . v_t dt   (gross sliding; 0 in stick)
 *   load-distance       L [N m]   += F_n |v_t| dt    (gross sliding; 0 in stick)
 *   normal impulse      J [N s]   += F_n dt
 * with F_n the normal force, F_t the tangential force and v_t the tangential slip velocity of
 * the sphere's surface point relative to the part's material point (part motion included). The
 * worn volume is V = k_w W / H [m^3] and the mean worn depth V / A [m] (A the triangle area).
 *
 * Cost: nothing per step for a part without wear (one pointer test per contact); with wear,
 * one dot product per contact and three additions per contact into per-triangle arrays.
 * The account is part of the restart (dem_io_restart_write), so a resumed run keeps it.
 *
 * Not thread-safe: call between steps from the thread that drives the ctx. */
#ifndef ELEVSIM_DEM_WEAR_H
#define ELEVSIM_DEM_WEAR_H

#include <stddef.h>

#include <dem/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Switch the wear account of a part on, with wear coefficient k_w (dimensionless, >= 0,
 * finite) and hardness H (> 0, finite) [Pa]. The account starts at zero; calling it again on a
 * part with wear changes only the constants (the account is kept; V uses the new constants).
 * DEM_E_INPUT (no such part, constant out of range), DEM_E_NOMEM. */
int dem_part_set_wear(dem_ctx *ctx, int part, double k_w, double hardness_Pa);

/* Whether the part has wear (*enabled 1 or 0) and its constants (0 when off). Any pointer may
 * be NULL. DEM_E_INPUT for a bad part. */
int dem_part_get_wear_params(const dem_ctx *ctx, int part, int *enabled, double *k_w,
                             double *hardness_Pa);

/* The wear account per triangle (nt must equal dem_part_get_triangle_count): sliding work
 * [J], load-distance integral [N m], normal impulse [N s] and Archard worn volume k_w W / H
 * [m^3]. Any pointer may be NULL. DEM_E_INPUT for a bad part or nt, or a part without wear. */
int dem_part_get_wear(const dem_ctx *ctx, int part, double *sliding_work_J,
                      double *load_distance_N_m, double *normal_impulse_N_s,
                      double *worn_volume_m3, size_t nt);

/* Zero the wear account of a part (the constants stay). DEM_E_INPUT for a bad part or a part
 * without wear. */
int dem_part_reset_wear(dem_ctx *ctx, int part);

/* Write the wear maps of all parts with wear to `<prefix>_wear.h5` and `<prefix>_wear.xdmf`
 * (atomically each): per part a group `part_<k>` with the surface at the current pose
 * (vertex_m, nv x 3; triangle, nt x 3 vertex indices) and per triangle (Cell-centred in the
 * XDMF, which ParaView opens) area_m2, sliding_work_J, load_distance_N_m, normal_impulse_N_s,
 * worn_volume_m3 and worn_depth_m, with attributes time_s, step, k_w and hardness_Pa. Layout:
 * docs/output-format.md. The files are rewritten at each call (the account is cumulative).
 * `prefix` may contain a directory, which must exist. DEM_E_INPUT (empty prefix, no part has
 * wear), DEM_E_IO (names the path and the call), DEM_E_NOMEM. */
int dem_io_wear_write(dem_ctx *ctx, const char *prefix);

#ifdef __cplusplus
}
#endif
#endif
