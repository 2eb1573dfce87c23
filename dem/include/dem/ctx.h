/* dem/ctx.h: the DEM solver object. One dem_ctx is one particle system with its materials,
 * machine parts, inserters, neighbour list, RNG stream and last error (docs/style.md §1). Lifecycle:
 * dem_ctx_create -> dem_ctx_set_* / dem_material_add / dem_particle_add / dem_part_* ->
 * dem_ctx_init -> dem_ctx_step ... -> dem_ctx_free. Not thread-safe: one thread drives a ctx
 * (the solver itself runs its loops on n_threads OpenMP threads). */
#ifndef ELEVSIM_DEM_CTX_H
#define ELEVSIM_DEM_CTX_H

#include <stddef.h>
#include <stdint.h>
#include <dem/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dem_ctx dem_ctx;

/* Gravity presets (m/s^2, acting along -z). */
#define DEM_GRAVITY_EARTH_M_S2 9.80665
#define DEM_GRAVITY_MARS_M_S2 3.72076
#define DEM_GRAVITY_MOON_M_S2 1.62

/* Create an empty system (Earth gravity along -z, dt from the Rayleigh step at 20 %, skin
 * 0.4 * smallest radius, one thread, seed 1). MDL_E_NOMEM, or DEM_E_INTERNAL when ODE was not
 * built in double precision. *out owns everything it allocates. */
int dem_ctx_create(dem_ctx **out);
/* Free the system and all it owns (NULL-safe; sets *ctx = NULL). */
void dem_ctx_free(dem_ctx **ctx);
/* Handler called on every failure with code, function and message (NULL: store only). */
int dem_ctx_set_err_handler(dem_ctx *ctx, dem_err_handler fn, void *user);
/* Message of the last failure ("" if none), owned by ctx. */
const char *dem_ctx_errmsg(const dem_ctx *ctx);

/* Gravity vector [m/s^2]. */
int dem_ctx_set_gravity(dem_ctx *ctx, const double g_m_s2[3]);
int dem_ctx_get_gravity(const dem_ctx *ctx, double g_m_s2[3]);
/* Gravity preset by name: "earth", "mars", "moon" (along -z). */
int dem_ctx_set_gravity_preset(dem_ctx *ctx, const char *name);
/* Fixed time step [s]; 0 (default) means fraction * Rayleigh step (dem_ctx_set_dt_fraction). */
int dem_ctx_set_dt(dem_ctx *ctx, double dt_s);
/* Fraction of the Rayleigh critical step T_R (seed eq 2.14) used as dt; default 0.2. Values
 * above 1 are refused at init as unstable. */
int dem_ctx_set_dt_fraction(dem_ctx *ctx, double fraction);
/* Largest impact speed expected in the run [m/s]; init refuses a dt giving fewer than 10 steps
 * per Hertz contact at that speed. Default 5 m/s. */
int dem_ctx_set_max_impact_speed(dem_ctx *ctx, double v_m_s);
/* Verlet skin [m]; default 0 means 0.4 * smallest particle radius. */
int dem_ctx_set_skin(dem_ctx *ctx, double skin_m);
/* Smallest and largest particle radius the run will ever hold [m] (inserters report theirs;
 * this widens the range for particles added later by the caller). */
int dem_ctx_set_radius_range(dem_ctx *ctx, double r_min_m, double r_max_m);
/* OpenMP threads for the force and integration loops (>= 1). Results are bit-identical for a
 * given seed and thread count. May be called between steps, also after init (the per-thread
 * buffers grow; the thread blocks are cut anew): a run stays deterministic for a given sequence
 * of thread counts. */
int dem_ctx_set_threads(dem_ctx *ctx, int n_threads);
/* The instruction set of the sphere-sphere contact kernel, selected by name: "auto" (the
 * default: the widest the CPU has), "avx512" (AVX-512F, 8 lanes), "avx2" (4), "sse2" (2) or
 * "scalar". Every kernel gives the scalar one's bits (each lane does the scalar operations in
 * their order, without fused multiply-add), so the choice changes the speed only. DEM_E_INPUT
 * for an unknown name or a set this CPU (or a non-x86-64 build) lacks. */
int dem_ctx_set_simd(dem_ctx *ctx, const char *name);
/* The kernel in use: "avx512", "avx2", "sse2" or "scalar". */
const char *dem_ctx_get_simd(const dem_ctx *ctx);
/* Seed of the context's RNG stream (insertion). */
int dem_ctx_set_seed(dem_ctx *ctx, unsigned long seed);
/* Particles that leave this box [m] are removed (counted in dem_ctx_get_lost). Default: none. */
int dem_ctx_set_domain(dem_ctx *ctx, const double lo_m[3], const double hi_m[3]);
/* Sort particles by cell for memory locality every n neighbour rebuilds (default 1; 0 = never). */
int dem_ctx_set_sort_every(dem_ctx *ctx, int n_rebuilds);

/* Check the combination (materials and pairs complete, time step stable) and build the
 * neighbour list. DEM_E_UNSTABLE names the numbers that make the step unstable. */
int dem_ctx_init(dem_ctx *ctx);
/* Advance n steps of dt. Part poses and velocities are those last set (dem_part_set_*). */
int dem_ctx_step(dem_ctx *ctx, long n_steps);

double dem_ctx_get_time(const dem_ctx *ctx);   /* [s] */
double dem_ctx_get_dt(const dem_ctx *ctx);     /* [s], valid after init */
/* Rayleigh critical time step T_R [s] of the smallest particle (valid after init). */
double dem_ctx_get_rayleigh_dt(const dem_ctx *ctx);
int64_t dem_ctx_get_step(const dem_ctx *ctx);
/* Neighbour-list rebuilds so far. */
long dem_ctx_get_rebuilds(const dem_ctx *ctx);
/* Particles removed on leaving the domain, and their total mass [kg]. */
long dem_ctx_get_lost(const dem_ctx *ctx, double *mass_kg);
/* Particles taken out with dem_particle_remove, and their total mass [kg]. */
long dem_ctx_get_taken(const dem_ctx *ctx, double *mass_kg);

/* Energies [J]: translational + rotational kinetic, gravitational potential (about z = 0), the
 * energy dissipated since init by the contacts (damping, sliding, rolling resistance; particle-
 * particle and parts), the kinetic + potential energy carried away by particles removed on
 * leaving the domain, and the elastic energy stored in the contacts now. The dissipation is
 * what the contacts took from the bodies and do not hold: work of moving parts on the particles
 * minus the work of all contact forces on the particles minus the change of elastic energy;
 * with velocity Verlet's own work measure it closes the particles' energy balance to the
 * integrator's energy error. contact_loss_J is the other measure of the same loss: the
 * contacts' damping, sliding and rolling power summed over the steps (first order in dt). In a
 * sound run the two agree to some tens of percent; far more contact loss than dissipation is
 * energy the integration created and the contacts then burnt (a sphere pinched between parts
 * and rattling there, a step too long for the stiffness): mdl_dem_energy_gain. */
typedef struct {
    double kinetic_J, rotational_J, potential_J, dissipated_J, removed_J, elastic_J;
    double contact_loss_J;
} dem_energy;
int dem_ctx_get_energy(const dem_ctx *ctx, dem_energy *out);
/* Energy now of the particles with id > id_after (kinetic_J, rotational_J, potential_J; the
 * other fields 0), each clump body counted once as a rigid body -- translation of its centre
 * of mass 1/2 M V^2, rotation 1/2 L.w with its union's inertia, potential -M g.X -- when its
 * first member's id is > id_after (a body's ids are consecutive: it is wholly above or below),
 * free spheres as in dem_ctx_get_energy (1/2 m v^2, 1/2 I w^2 with I = 0.4 m r^2, -m g.x).
 * With id_after = dem_particle_max_id() taken at some moment it is the energy the particles
 * inserted since then have now (e.g. at their insertion: the energy inserters brought in). */
int dem_ctx_get_energy_above_id(const dem_ctx *ctx, int64_t id_after, dem_energy *out);
/* Total linear momentum of the particles [kg m/s]. */
int dem_ctx_get_momentum(const dem_ctx *ctx, double p_kg_m_s[3]);
/* Number of particle-particle contacts (overlap > 0) at the last force evaluation. */
long dem_ctx_get_contacts(const dem_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
