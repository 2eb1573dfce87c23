/* dem/particle.h: particles (spheres). The store is a structure of arrays; views borrow it. */
#ifndef ELEVSIM_DEM_PARTICLE_H
#define ELEVSIM_DEM_PARTICLE_H

#include <dem/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double x_m[3];
    double v_m_s[3];
    double w_rad_s[3];
    double radius_m;
    int material;
} dem_particle;

/* Add one particle; *id (if non-NULL) gets its id (ids start at 1, never reused).
 * DEM_E_INPUT when it overlaps an existing particle or part (`check_overlap` non-zero), has a
 * non-finite field, or names no material. */
int dem_particle_add(dem_ctx *ctx, const dem_particle *p, int check_overlap, int64_t *id);
/* Number of particles now. */
size_t dem_particle_count(const dem_ctx *ctx);
/* The largest particle id issued so far (0 before the first particle). Ids are issued in
 * increasing order (explicit particles, clump members, inserters alike) and never reused. */
int64_t dem_particle_max_id(const dem_ctx *ctx);

/* A read-only view of the store, valid until the next step, add or removal. Particle order is
 * the solver's (cell-sorted); use id[] to identify particles. */
typedef struct {
    size_t n;
    const double *x, *y, *z;
    const double *vx, *vy, *vz;
    const double *wx, *wy, *wz;
    const double *fx, *fy, *fz; /* total force of the last evaluation, without gravity [N] */
    const double *r, *m;
    const int *mat;
    const int64_t *id;
    /* clump body index of each particle (dem/clump.h), -1 for a free sphere. A member's m is
     * its share of the body mass (the shares add up to the body's; its contacts see the whole
     * body's mass, dem/clump.h), its v and w are the body's
     * rigid motion at its centre; its force is the contact force on it (before the body sums) */
    const int32_t *clump;
} dem_particle_view;
int dem_particle_get_view(const dem_ctx *ctx, dem_particle_view *out);

/* Current state of the particle with this id (DEM_E_INPUT if no such particle). */
int dem_particle_get(const dem_ctx *ctx, int64_t id, dem_particle *out);
/* Overwrite velocity and spin of a particle (tests, explicit set-up). For a clump member the
 * body's motion overwrites it at the next step: set the body instead (dem/clump.h). */
int dem_particle_set_velocity(dem_ctx *ctx, int64_t id, const double v_m_s[3],
                              const double w_rad_s[3]);
/* Take a free sphere out of the simulation between steps (a sink: where a caller's model does
 * not follow the material). Its kinetic and potential energy join the energy removed with the
 * particles (dem_energy.removed_J) and it is counted by dem_ctx_get_taken, not as lost; the
 * neighbour list is rebuilt at the next step. DEM_E_INPUT for no such particle or a clump
 * member; DEM_E_NOMEM. */
int dem_particle_remove(dem_ctx *ctx, int64_t id);

#ifdef __cplusplus
}
#endif
#endif
