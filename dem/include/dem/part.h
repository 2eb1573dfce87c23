/* dem/part.h: machine parts (walls, buckets, casings). A part is rigid geometry the particles
 * collide with: an infinite plane (half-space), a box, a capped cylinder, or a triangle mesh
 * (given as arrays or read from an STL file). The solver computes sphere-part contacts with the
 * same contact law as between particles (dem_pair_set of the particle's and the part's
 * material), and accumulates the load of the particles on every part and every triangle.
 *
 * Frames: each part has a local frame in which its geometry is given. Its pose (position p and
 * rotation R, world = p + R local) starts as the identity and is set from outside, as are its
 * linear velocity v (of the local origin p) and angular velocity w: a point c of the part moves
 * at v + w x (c - p). Poses and velocities are held over a step (the coupling sets them before
 * each dem_ctx_step; the step evaluates contact forces at its end, t + dt, so that is the pose
 * to set). Parts have no mass: the solver never moves them.
 *
 * Contact: the particle-particle law (dem_pair_set of the two materials) with the part rigid
 * and infinitely massive, R* = particle radius. A mesh is a two-sided surface, not a solid: a
 * sphere touching it from either side is pushed away from its nearest point, back to the side
 * the contact began on. A contact keeps that side while it lasts, so a sphere squeezed against a
 * sheet until its centre passes the surface (overlap > radius) is still pushed back, as by the
 * half-space of a plane, instead of being shot out on the far side (dem_part_set_sheet_side).
 * Contacts of
 * one sphere with the triangles of one smooth or convex patch of a mesh are merged into one
 * (dem_part_set_smooth_angle); a sphere keeps at most 4 contacts with one part (the deepest).
 *
 * Triangles: every part exposes a triangulated surface for output and per-triangle loads. For a
 * mesh these are its own triangles; a box has 12 (2 per face), a cylinder 4 * 32 (side and caps
 * in 32 sectors), a plane 2 (a display square of side 1 m about its point, see
 * dem_part_set_display_size). A contact's load goes to the triangle nearest its contact point.
 *
 * Not thread-safe: one thread drives a ctx. The first part of a ctx initialises ODE (reference
 * counted; its counter is not atomic, so do not create or free contexts with parts from several
 * threads at once). Parts may be created before or after dem_ctx_init;
 * poses, velocities and the torque point may be changed at any time between steps. */
#ifndef ELEVSIM_DEM_PART_H
#define ELEVSIM_DEM_PART_H

#include <stddef.h>

#include <dem/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Part shapes (dem_part_get_shape). */
enum { DEM_PART_PLANE = 0, DEM_PART_BOX = 1, DEM_PART_CYLINDER = 2, DEM_PART_TRIMESH = 3 };

/* An infinite plane through point_m with outward unit normal `normal` (normalised here; must be
 * non-zero), in the part's local frame. The solid is the half-space behind the plane: a sphere
 * whose centre lies behind it is still pushed out along the normal. `material` is an index from
 * dem_material_add. *part gets the part index (0, 1, ... in creation order). DEM_E_INPUT on a
 * non-finite value, zero normal or unknown material; DEM_E_NOMEM. */
int dem_part_create_plane(dem_ctx *ctx, const double point_m[3], const double normal[3],
                          int material, int *part);
/* A box centred on the local origin, axis-aligned in the local frame, half extents > 0 [m]. */
int dem_part_create_box(dem_ctx *ctx, const double half_extent_m[3], int material, int *part);
/* A capped (flat-ended) cylinder centred on the local origin, axis along local z, radius and
 * total length > 0 [m]. */
int dem_part_create_cylinder(dem_ctx *ctx, double radius_m, double length_m, int material,
                             int *part);
/* A triangle mesh: nv vertices (x, y, z per vertex, [m], local frame) and nt triangles (3
 * vertex indices per triangle, counter-clockwise seen from outside). The arrays are copied.
 * The mesh may be open (a sheet, a bucket shell) but must be manifold and consistently
 * oriented. DEM_E_INPUT names the first bad triangle (0-based) and what is wrong with it:
 * index out of range, non-finite vertex, degenerate (zero area), an edge shared by more than
 * two triangles (non-manifold), or an edge traversed the same way by two triangles
 * (inconsistent orientation). */
int dem_part_create_trimesh(dem_ctx *ctx, const double *vertices_m, size_t nv, const int *tri,
                            size_t nt, int material, int *part);
/* Read an STL file (ASCII or binary, detected from the content) as a mesh; coordinates are
 * multiplied by `scale` (> 0; e.g. 1e-3 for a file in mm). Vertices with bit-identical
 * coordinates are merged. DEM_E_IO when the file cannot be opened; DEM_E_INPUT with
 * "path: triangle k: what" (k 0-based; the line for ASCII) for a truncated file, a non-finite
 * number, a syntax error, or any fault listed for dem_part_create_trimesh. */
int dem_part_load_stl(dem_ctx *ctx, const char *path, double scale, int material, int *part);

/* Number of parts. */
int dem_part_count(const dem_ctx *ctx);
/* Shape of a part (DEM_PART_*), or DEM_E_INPUT for a bad index. */
int dem_part_get_shape(const dem_ctx *ctx, int part, int *shape);

/* Pose: position of the local origin [m] and rotation matrix R (row-major, world = p + R
 * local). R must be orthonormal with det +1 within 1e-9; DEM_E_INPUT otherwise. A moving part
 * forces a neighbour rebuild once |dp| + (rotation chord) * (largest distance of the part from
 * its local origin) exceeds the skin, so give meshes a local origin inside or near them. */
int dem_part_set_pose(dem_ctx *ctx, int part, const double pos_m[3], const double R[9]);
int dem_part_get_pose(const dem_ctx *ctx, int part, double pos_m[3], double R[9]);
/* Velocity of the local origin [m/s] and angular velocity [rad/s], both in world axes. They
 * enter the contact's relative velocity only: the solver does not move the part (set the pose
 * as well). */
int dem_part_set_velocity(dem_ctx *ctx, int part, const double v_m_s[3], const double w_rad_s[3]);
/* Point (world) about which dem_part_get_load reports the torque [m]. Default: the origin. */
int dem_part_set_torque_point(dem_ctx *ctx, int part, const double p_m[3]);
/* Side of the display square of a plane [m] (output and per-triangle loads only), > 0. */
int dem_part_set_display_size(dem_ctx *ctx, int part, double size_m);
/* Display rectangle of a plane (output and per-triangle loads only): the smallest rectangle in
 * the plane that covers the projection of the box lo_m..hi_m (local axes), so a cover is drawn
 * at the size of the casing it closes. lo_m <= hi_m componentwise, finite; DEM_E_INPUT for a
 * part that is not a plane. */
int dem_part_set_display_box(dem_ctx *ctx, int part, const double lo_m[3], const double hi_m[3]);
/* Name of a part for output (geometry snapshots and wear maps show it): copied, at most 63
 * bytes kept; NULL or "" clears it. dem_part_get_name gives "" for a part without a name. */
int dem_part_set_name(dem_ctx *ctx, int part, const char *name);
int dem_part_get_name(const dem_ctx *ctx, int part, const char **name);

/* Force [N] and torque about the torque point [N m] of the particles on the part, at the last
 * force evaluation (the last step, or dem_ctx_init). */
int dem_part_get_load(const dem_ctx *ctx, int part, double F_N[3], double T_N_m[3]);
/* Number of contacts between particles and this part at the last evaluation. */
int dem_part_get_contacts(const dem_ctx *ctx, int part, long *n);

/* Number of triangles of the part's surface (see the file comment). */
int dem_part_get_triangle_count(const dem_ctx *ctx, int part, size_t *nt);
/* The surface in world coordinates at the current pose: xyz_m gets 9 doubles per triangle
 * (three vertices, counter-clockwise from outside). nt must equal the triangle count. */
int dem_part_get_triangles(const dem_ctx *ctx, int part, double *xyz_m, size_t nt);
/* Per triangle, at the last evaluation: sum of the normal force magnitudes fn_N[k] and of the
 * tangential force magnitudes ft_N[k] of the contacts attributed to it [N]. nt as above; either
 * pointer may be NULL. */
int dem_part_get_triangle_loads(const dem_ctx *ctx, int part, double *fn_N, double *ft_N,
                                size_t nt);
/* Per triangle, accumulated since the part was created (or dem_part_reset_triangle_work):
 * shear work sum |F_t| |v_t| dt [J] (v_t the tangential slip velocity), Archard integral
 * sum F_n |v_t| dt [N m] (wear volume = k / H times this, Archard 1953), and normal impulse
 * sum F_n dt [N s]. Any pointer may be NULL. */
int dem_part_get_triangle_work(const dem_ctx *ctx, int part, double *shear_work_J,
                               double *archard_N_m, double *normal_impulse_N_s, size_t nt);
/* Zero the accumulated per-triangle work of a part. */
int dem_part_reset_triangle_work(dem_ctx *ctx, int part);

/* Smoothness threshold for merging mesh contacts [rad], default 0.35 (20 degrees): contacts
 * of one sphere with triangles that meet at a convex edge/vertex, or whose normals differ by
 * less than this angle, are merged into one (the closest point on that patch), so that edges
 * and vertices of a tessellated surface add no stiffness; triangles meeting at a sharper
 * concave edge (an inner corner) each keep a contact. Range [0, pi/2]. */
int dem_part_set_smooth_angle(dem_ctx *ctx, int part, double angle_rad);

/* Sheet side of a mesh part's contacts: 1 (default) a contact keeps the side of the surface it
 * began on while it lasts. The closest point of a zero-thickness sheet is continuous as a
 * sphere centre passes through the surface, but the direction c - q flips there: with keep = 0
 * (the normal follows c - q) a sphere pressed into a sheet
 * beyond overlap = radius is pushed out on the far side with the elastic energy of a contact
 * at overlap ~ radius, an unphysical passage through the part (a bucket, a trough). With
 * keep = 1 the signed distance is continued through the surface (overlap = radius + depth
 * behind it, the half-space contact of a plane part), chosen each step as the sign that is
 * continuous with the contact's previous signed distance. Diagnostics of such contacts:
 * dem/diag.h. DEM_E_INPUT for a bad part or keep not 0/1; no effect on other shapes. */
int dem_part_set_sheet_side(dem_ctx *ctx, int part, int keep);

#ifdef __cplusplus
}
#endif
#endif
