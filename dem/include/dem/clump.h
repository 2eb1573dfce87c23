/* dem/clump.h: multi-sphere clumps -- rigid bodies made of overlapping or touching spheres, for
 * non-spherical grains (a cube of 8 spheres, the book's 5x5x8 mm and 10x10x14 mm steel grit).
 *
 * A clump *type* is a template: member spheres (centres in the template frame, radii) and one
 * material. dem_clump_type_add computes the body's mass, centre of mass and principal inertia
 * by integrating the *union* of the members (overlaps counted once) on a grid of columns, with
 * the error estimate in dem_clump_props (docs/clumps.md). A clump *body* is an instance: pose
 * (centre of mass, unit quaternion), velocity and angular velocity.
 *
 * The members are ordinary particles of the store (they appear in dem_particle_get_view, in
 * snapshots, in part contacts), so the contact law and the neighbour search are those of free
 * spheres; pairs of members of one body are never in contact. The contact law sees a member
 * as a sphere of its radius with the whole body's mass (m* of its contacts, as in LAMMPS /
 * LIGGGHTS multisphere; docs/clumps.md "Contact mass"); its m in the particle view and in
 * snapshots is its share of the body's mass (by member sphere volume; the shares add up to
 * the body mass, so mass sums over the particle view stay right).
 * The body moves as a rigid body: member forces and torques are summed onto it (F, r x F +
 * member torques), it is integrated by velocity Verlet for the translation and a kick / free
 * rotation / kick splitting with an energy- and momentum-conserving free rotation for the
 * attitude, and the members' positions, velocities and spins are set from it.
 *
 * Lifecycle: dem_clump_type_add (before or after init) -> dem_clump_add (bodies; before init,
 * or between steps) -> dem_ctx_init -> dem_ctx_step. A run without clumps does no clump work.
 * Not thread-safe (one thread drives a ctx, as for every dem_* call). */
#ifndef ELEVSIM_DEM_CLUMP_H
#define ELEVSIM_DEM_CLUMP_H

#include <stddef.h>
#include <stdint.h>
#include <dem/ctx.h>
#include <dem/insert.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Most members a clump type may have. */
#define DEM_CLUMP_MAX_MEMBERS 64

/* A clump template, as the caller fills it (arrays are copied by dem_clump_type_add). */
typedef struct {
    const char *name;              /* unique, for messages and the case file (copied) */
    size_t n;                      /* members, 1..DEM_CLUMP_MAX_MEMBERS */
    const double (*offset_m)[3];   /* member centres in the template frame [m] */
    const double *radius_m;        /* member radii [m], > 0 */
    int material;                  /* material of every member (dem_material_find) */
    int grid;                      /* columns per axis of the mass-property integration over the
                                      template's bounding box; 0: default 400 (>= 16) */
} dem_clump_template;

/* Mass properties of a clump type, computed by dem_clump_type_add. */
typedef struct {
    double volume_m3;              /* volume of the union of the members */
    double mass_kg;                /* density * volume */
    double com_m[3];               /* centre of mass in the template frame [m] */
    double inertia_kg_m2[3];       /* principal moments about the centre of mass, ascending */
    double axes[3][3];             /* principal axes as rows, unit vectors in the template frame
                                      (dimensionless), right-handed; axes[k] belongs to
                                      inertia_kg_m2[k] */
    double rel_error;              /* estimated relative error of volume and inertia: the
                                      largest relative change from the grid at half resolution
                                      (the error falls at least as fast as the grid step) */
    double bounding_radius_m;      /* largest distance of a member's surface from the centre
                                      of mass [m] */
} dem_clump_props;

/* Add a clump type; *type (if non-NULL) gets its index (0, 1, ...). DEM_E_INPUT names the type
 * and the field (bad count, non-finite or non-positive radius, unknown material, duplicate
 * name). Members need not touch (a cube8 with r < a/4 is a rigid set of separate spheres). */
int dem_clump_type_add(dem_ctx *ctx, const dem_clump_template *t, int *type);
/* Index of the type with this name; DEM_E_INPUT (message lists the known names) if none. */
int dem_clump_type_find(dem_ctx *ctx, const char *name, int *type);
/* Number of clump types. */
int dem_clump_type_count(const dem_ctx *ctx);
/* Mass properties of type `type` (DEM_E_INPUT for a bad index). */
int dem_clump_type_get_props(const dem_ctx *ctx, int type, dem_clump_props *out);
/* Template of type `type`: name (owned by ctx), member count, and up to `cap` member offsets
 * and radii copied out (either array may be NULL). */
int dem_clump_type_get_members(const dem_ctx *ctx, int type, const char **name, size_t *n,
                               double (*offset_m)[3], double *radius_m, size_t cap);

/* Preset shapes, filled into caller arrays of capacity `cap` (*n gets the member count;
 * DEM_E_INPUT via the return value only -- no ctx -- for an unknown name or bad sizes):
 *   "cube8":          8 spheres of radius r at the corners of a cube, centres at +-(a/2 - r)
 *                     so that the union's bounding box is the cube of edge a = edge_m;
 *                     radius_m = 0 gives r = a/4 (neighbours just touch, no overlap).
 *   "grit_5x5x8":     the book's steel-grit grain 5 x 5 x 8 mm: 2 x 2 members of radius
 *                     a/4 = 1.25 mm across, 4 layers along the 8 mm axis (z), bounding box
 *                     exactly 5 x 5 x 8 mm (edge_m, radius_m ignored; 16 members).
 *   "grit_10x10x14":  10 x 10 x 14 mm, the same rule: r = 2.5 mm, 3 layers (12 members).
 * Members of a grit preset are spaced evenly along z from r to c - r, as few layers as keep the
 * gap between neighbours' centres <= 2r (neighbours touch or overlap). Returns DEM_OK or
 * DEM_E_INPUT. The known names: dem_clump_presets(). */
int dem_clump_preset(const char *name, double edge_m, double radius_m, double (*offset_m)[3],
                     double *r_m, size_t cap, size_t *n);
/* NULL-terminated list of the preset names (static). */
const char *const *dem_clump_presets(void);

/* A clump body. */
typedef struct {
    int type;                      /* clump type index */
    double x_m[3];                 /* centre of mass [m] */
    double q[4];                   /* orientation: unit quaternion (w, x, y, z), dimensionless,
                                      rotating template-frame vectors into the world frame
                                      (normalised by dem_clump_add; {1,0,0,0} = as templated) */
    double v_m_s[3];               /* velocity of the centre of mass [m/s] */
    double w_rad_s[3];             /* angular velocity, world frame [rad/s] */
} dem_clump;

/* Add a clump body; its members get consecutive particle ids. *index (if non-NULL) gets the
 * body index (0, 1, ...; never reused). DEM_E_INPUT for a bad type, non-finite fields, a zero
 * quaternion, or (check_overlap non-zero) a member overlapping an existing particle or part. */
int dem_clump_add(dem_ctx *ctx, const dem_clump *c, int check_overlap, long *index);
/* Number of bodies added so far (removed ones included: indices stay valid). */
long dem_clump_count(const dem_ctx *ctx);
/* State of body `index` now: pose, velocity, angular velocity (the template-frame quaternion,
 * as given to dem_clump_add). DEM_E_INPUT for a bad index; 1 (a normal outcome) when the body
 * was removed on leaving the domain (*out then holds its last state). */
int dem_clump_get(const dem_ctx *ctx, long index, dem_clump *out);
/* Angular momentum of body `index` about its centre of mass, world frame [kg m^2/s]. */
int dem_clump_get_angular_momentum(const dem_ctx *ctx, long index, double L_kg_m2_s[3]);
/* Body of the particle with id `id`: *index gets the body index or -1 for a free sphere.
 * DEM_E_INPUT if no such particle. */
int dem_clump_of_particle(const dem_ctx *ctx, int64_t id, long *index);

/* Random insertion of clumps into a volume region: positions uniform in the region with every
 * member wholly inside it, orientations uniform on SO(3) (Shoemake 1992), both from the
 * context's RNG stream, so a run is a function of its seed; no member may overlap a particle,
 * another member or a part. Schedules, as the sphere inserters' (dem/insert.h):
 *   all at once (count_per_s = mass_rate_kg_s = 0): `count` bodies at dem_ctx_init (after the
 *     explicit particles and bodies, before the sphere inserters), or in the first step at or
 *     after start_s > 0;
 *   count rate (count_per_s > 0): one body due at start_s and count_per_s per second after,
 *     until `count` are placed;
 *   mass rate (mass_rate_kg_s > 0, count 0): from start_s for duration_s (0: to the end of the
 *     run); a body is due once rate * time has reached the mass placed + half its mass, so the
 *     placed mass stays within half a body of the schedule.
 * Rate schedules insert in dem_ctx_step (after the sphere inserters, before the forces); each
 * body's type is drawn from the stream when it is due and kept until it is placed; a body that
 * finds no room in max_attempts is counted in `failed` and tried again at the next step. */
typedef struct {
    const char *name;              /* label for messages (copied); NULL: "clump insert <i>" */
    dem_region region;             /* "box" or "cylinder" (dem/insert.h) */
    int type;                      /* clump type index (unless n_types > 0, below) */
    long count;                    /* bodies to insert, > 0 */
    double v_m_s[3];               /* initial velocity of every body */
    double w_rad_s[3];             /* initial angular velocity */
    int max_attempts;              /* trial poses per body (0: 1000) */
    /* A distribution over several types instead of `type` (n_types > 0): the types (up to
     * DEM_CLUMP_MAX_TYPES_PER_INSERT, copied) with their mass fractions (copied, normalised to
     * sum 1; the number fraction of a type follows as fraction / mass). Each body's type is
     * drawn from the RNG stream; bodies are placed heaviest first (as the sphere inserters
     * place the largest first: the small fill the gaps). */
    size_t n_types;
    const int *types;
    const double *mass_fraction;
    /* Schedule (all zero: all at once at init). */
    double count_per_s;            /* > 0: a count rate [1/s] */
    double mass_rate_kg_s;         /* > 0: a mass rate (count must be 0, count_per_s 0) */
    double duration_s;             /* mass rate only: 0 = to the end of the run */
    double start_s;                /* >= 0 */
} dem_clump_insert_spec;
#define DEM_CLUMP_MAX_TYPES_PER_INSERT 16
/* Register a clump inserter (before dem_ctx_init; DEM_E_INPUT names the inserter and field). */
int dem_clump_insert_add(dem_ctx *ctx, const dem_clump_insert_spec *spec, int *id);
/* Bodies placed by inserter `id` (valid after init); DEM_E_INPUT for a bad id. */
int dem_clump_insert_get_placed(const dem_ctx *ctx, int id, long *placed);
/* Progress of clump inserter `id`. */
typedef struct {
    long placed;                   /* bodies placed */
    double mass_kg;                /* their mass */
    long failed;                   /* placement failures (rate schedules: retried next step) */
    int done;                      /* 1 when the schedule has ended */
} dem_clump_insert_stats;
int dem_clump_insert_get_stats(const dem_ctx *ctx, int id, dem_clump_insert_stats *out);


#ifdef __cplusplus
}
#endif
#endif
