/* cpl/sim.h: the coupled simulation. A cpl_sim owns one dem_ctx (particles, machine parts) and
 * one drive_ctx (belt, drums, take-up, motor) and exchanges, every `exchange_every` DEM steps:
 *   bucket poses and velocities from the belt state -> DEM steps (bucket parts follow the belt
 *   kinematics within the interval) -> mean force and moment of the particles on each bucket
 *   over the interval (impulse-consistent) -> drive advanced over the same interval.
 * Lifecycle: cpl_sim_create -> cpl_sim_init -> cpl_sim_advance_to ... -> cpl_sim_free. */
#ifndef ELEVSIM_CPL_SIM_H
#define ELEVSIM_CPL_SIM_H

#include <stddef.h>
#include <cpl/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cpl_sim cpl_sim;
struct dem_ctx;
struct drive_ctx;

/* The belt on the legs as DEM parts (coupling/src/lib/belt_legs.h): each free span as boxes on
 * the chords of the drive's span grid, moving with the belt; their loads go to the drive as
 * span loads (drive_set_span_loads). Off by default. */
typedef struct {
    int on;
    int material;              /* DEM material of the belt face */
    double width_m;            /* belt width: the parts span |y| <= width / 2 */
    double face_m;             /* outer face outward of the pitch line (half the belt thickness) */
    double back_m;             /* depth of the parts inward of the face */
} cpl_belt_legs;

typedef struct {
    int exchange_every;        /* DEM steps per exchange, >= 1 (default 1) */
    int bucket_material;       /* DEM material index of the buckets */
    const double *bucket_vert; /* bucket mesh in the bucket frame (mdl/bucket.h): copied */
    size_t bucket_nv;
    const int *bucket_tri;
    size_t bucket_nt;
    int buckets_in_dem;        /* 1: every bucket is a DEM part (default); 0: none (drive only) */
    /* > 0: prescribed kinematics. The buckets run rigidly along the nominal belt path (two
     * straight legs and two half wraps of the drum radius, no take-up travel) at this constant
     * speed from their initial belt positions; the drive is not advanced. The reference run of
     * the consistency check (a DEM run with the bucket motion given, as the book's EDEM runs). */
    double prescribed_speed_m_s;
    int borrow_dem;            /* 1: the caller keeps the dem ctx (e.g. a case owns it) */
    /* DEM parts of the boot and head drum (cylinders about y through the drum axes, the belt
     * on them), or -1. Each exchange turns them at the drive's drum speeds and moves the boot
     * drum with the take-up travel. The particles' torque on each drum part (the mean over the
     * interval, as the bucket loads) is fed back to the drive as a resisting torque on that
     * drum (drive_set_drum_loads): the drum parts stand for the belt on the drums, so a
     * particle that the bucket lips drive along the wrap faster than the belt pushes the belt
     * on. Their work on the particles is reported as drum_work_J. */
    int drum_part[2];
    cpl_belt_legs belt_legs;   /* the belt between the drums in the DEM (default off) */
    /* The belt under each bucket's back plate, as a box part moving with the bucket: centre
     * (x, y, z) and half extents (x, y, z) in the bucket frame [m]; off while the x half
     * extent is 0 (default). On a wrap the bucket's plate is tangent to the belt at its
     * attachment point (drive_get_bucket_pose), so its leading end stands off the drum part
     * (by 19.6 mm for the sheet's 0.070 m plate on the 0.125 m drums): a sphere that enters
     * that wedge is crushed when the plate comes back onto the straight leg. The box fills the
     * wedge. Its loads are the bucket's (same torque point). */
    double bucket_backing[6];
    /* wear: 1 switches the Archard wear account (dem/wear.h) on for every bucket part with
     * these constants (default 0: no account, no cost) */
    int wear_buckets;
    double wear_k_w, wear_hardness_Pa;
} cpl_settings;

/* The belt box under a bucket's back plate (cpl_settings.bucket_backing) for a parametric bucket
 * whose rear face lies rear_offset_m outward of the pitch line, width_m wide, its plate
 * plate_m long (the bucket's height): depth_m deep behind the rear face. The wedge between the
 * plate and the drum's belt face on a wrap is (r + w0) - sqrt((r + w0)^2 - plate^2) deep at
 * the plate's leading end: 21.0 mm for the sheet's bucket on the 0.125 m drums, so
 * CPL_BUCKET_BACKING_DEPTH_M = 25 mm covers it (tests/coupling/bucket_backing.c). */
#define CPL_BUCKET_BACKING_DEPTH_M 0.025
void cpl_bucket_backing_box(double rear_offset_m, double width_m, double plate_m,
                            double depth_m, double box[6]);

/* Bucket frame -> world rotation R (row-major, world = p + R local) for the belt tangent angle
 * a (from +x towards +z): local z along the running direction (cos a, 0, sin a), local x
 * outward (-sin a, 0, cos a), local y = -world y (right-handed). The frame of mdl/bucket.h. */
void cpl_bucket_rotation(double angle_rad, double R[9]);

/* Nominal belt path (rigid, no take-up travel) of drum radius r and head height H: the point at
 * path coordinate s [m] (0 at the up-leg tangent point of the boot drum (-r, 0), increasing in
 * the running direction, taken modulo the loop length 2H + 2 pi r), its tangent angle and the
 * rate of change of that angle per metre of path (-1/r on a wrap, 0 on a leg). */
void cpl_path_eval(double r, double H, double s, double pos[3], double *angle_rad,
                   double *dangle_ds);
/* Inverse of cpl_path_eval for a point near the path: the path coordinate of its closest
 * point. */
double cpl_path_locate(double r, double H, const double pos[3]);

/* Defaults: exchange every step, buckets in the DEM, no mesh (must be given). */
cpl_settings cpl_settings_default(void);

/* Take ownership of dem (set up, not yet initialised; unless s->borrow_dem) and drive (created,
 * not yet initialised); both are freed with the sim, also on failure. *out owns all. CPL_OK, CPL_E_INPUT, CPL_E_NOMEM. */
int cpl_sim_create(struct dem_ctx *dem, struct drive_ctx *drive, const cpl_settings *s,
                   cpl_sim **out);
void cpl_sim_free(cpl_sim **sim);
/* The message of the last failure ("" if none). Owned by sim, valid until the next failure. */
const char *cpl_sim_errmsg(const cpl_sim *sim);
/* Install a handler called on every failure of sim and of the observers and writers made from
 * it afterwards (cpl_filling, cpl_geom_out, cpl_wear_run_output); NULL: store only. */
int cpl_sim_set_err_handler(cpl_sim *sim, cpl_err_handler fn, void *user);

/* Initialise the drive, place one bucket part per bucket at its belt pose, initialise the DEM
 * and take the energy reference. */
int cpl_sim_init(cpl_sim *sim);
/* Advance both solvers to t_s (rounded down to whole exchange intervals). */
int cpl_sim_advance_to(cpl_sim *sim, double t_s);
double cpl_sim_get_time(const cpl_sim *sim);
/* Let the particles settle for duration_s of DEM time with the machine parked: every bucket at
 * rest at its initial pose, the drums at rest; the drive is not advanced (its time stays). Then
 * cpl_sim_rebase: the coupled run starts from the settled bed with the energy audit, impulses
 * and work counters at zero. Only after init and before the first cpl_sim_advance_to.
 * *kinetic_J (may be NULL): the particles' kinetic + rotational energy at the end, the measure
 * of how settled the bed is. CPL_OK, CPL_E_INPUT, CPL_E_UNSTABLE. */
int cpl_sim_settle(cpl_sim *sim, double duration_s, double *kinetic_J);
/* Take the energy reference (stored energies, the DEM's dissipation and carried-out counters),
 * zero the bucket impulses and work counters, and take the present particles as the initial
 * ones, as at init: after the DEM state was replaced (dem_io_restart_read of a settled bed).
 * Only before the first cpl_sim_advance_to. CPL_OK, CPL_E_INPUT. */
int cpl_sim_rebase(cpl_sim *sim);
/* The solvers (borrowed; valid while the sim lives). */
struct dem_ctx *cpl_sim_get_dem(cpl_sim *sim);
struct drive_ctx *cpl_sim_get_drive(cpl_sim *sim);
/* DEM part index of bucket k. */
int cpl_sim_get_bucket_part(const cpl_sim *sim, int k, int *part);
/* DEM part index of the belt box under bucket k (cpl_settings.bucket_backing), -1 without. */
int cpl_sim_get_bucket_backing_part(const cpl_sim *sim, int k, int *part);
/* The belt's leg parts (cpl_settings.belt_legs): first part index and parts per leg (the up
 * leg's from the boot up, then the down leg's); -1 and 0 without them. */
void cpl_sim_get_leg_parts(const cpl_sim *sim, int *first, int *per_leg);
/* Mean load of the particles on bucket k over the last interval (world frame, moment about the
 * bucket's attachment point). */
int cpl_sim_get_bucket_load(const cpl_sim *sim, int k, double F_N[3], double M_N_m[3]);

/* Impulse of the particles on bucket k since init: integral of force [N s] and of moment
 * about the attachment point [N m s] (world frame). Differences over a window divided by its
 * length give the window's mean load, independent of the exchange interval. */
int cpl_sim_get_bucket_impulse(const cpl_sim *sim, int k, double J_N_s[3], double H_N_m_s[3]);

/* Energy audit since init [J]. The balance closes when
 *   electric_in + inserted = d_stored_drive + d_stored_particles +
 *                            dissipated_drive + dissipated_dem + carried_out
 * The two sides meet through the buckets, the drums and the belt's leg parts: the drive sees
 * the held loads' work load_work, the DEM the parts' work bucket_work + drum_work + leg_work;
 * their sum exchange_J is the coupling's own error and is part of residual_J. In a prescribed
 * run drum_work and leg_work are not seen by the drive and are an input on the left instead.
 * `residual_J` is left minus right; `relative` is residual / electric_in. */
typedef struct {
    double electric_in_J;
    double d_stored_drive_J;     /* kinetic + potential + elastic of belt, buckets, drums, motor */
    double d_stored_particles_J; /* kinetic + rotational + potential of the particles and the
                                    elastic energy held in their contacts */
    double dissipated_drive_J;   /* motor, gear, belt damping, slip, effects, stops */
    struct {                     /* dissipated_drive_J by channel (drive_energy) */
        double motor_J, gear_J, belt_damping_J, slip_J, effects_J, stop_J;
    } drive_loss;
    double dissipated_dem_J;     /* contact damping, sliding, rolling resistance */
    double carried_out_J;        /* kinetic + potential energy of particles that left the domain */
    double inserted_J;           /* kinetic + potential energy of particles inserted since init */
    double bucket_work_J;        /* work of the buckets on the particles (DEM side) */
    double load_work_J;          /* work of the held bucket and drum loads on the belt and
                                    drums (drive side) */
    double drum_work_J;          /* work of the drum parts on the particles (DEM side) */
    double leg_work_J;           /* work of the belt's leg parts on the particles (DEM side) */
    double exchange_J;           /* bucket + drum + leg + load work: energy the staggered
                                    exchange creates (> 0) or destroys; 0 for an exact one */
    double residual_J, relative;
    double exchange_correction_J; /* work of the exchange's energy correction (part of
                                     load_work): the error the staggered exchange would have
                                     made without it (sim.c, exchange_correct) */
    int drum_work_is_input;       /* 1: drum_work and leg_work were not fed to the drive (an
                                     input above) */
} cpl_energy;
int cpl_sim_get_energy(cpl_sim *sim, cpl_energy *out);

/* Where the wall time went since init [s]: DEM steps, drive integration, the exchange itself
 * (placing the bucket parts, collecting loads, energy bookkeeping); exchanges and DEM steps. */
typedef struct {
    double dem_s, drive_s, exchange_s;             /* wall (CLOCK_MONOTONIC) */
    double dem_cpu_s, drive_cpu_s, exchange_cpu_s; /* process CPU time (all threads): the
                                                      robust measure on a shared machine;
                                                      estimated: wall x CPU/wall of the
                                                      exchange intervals sampled (1 in 16)
                                                      (reading the CPU clock every step
                                                      cost more than the exchange) */
    long n_exchanges, n_dem_steps;
    double dem_settle_s, dem_settle_cpu_s;         /* cpl_sim_settle (not in the above) */
    double total_s, total_cpu_s; /* all of cpl_sim_advance_to, measured (not estimated): the
                                    figure to compare with a prescribed (DEM-alone) run */
} cpl_timing;
int cpl_sim_get_timing(const cpl_sim *sim, cpl_timing *out);

#ifdef __cplusplus
}
#endif
#endif
