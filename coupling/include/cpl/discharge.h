/* cpl/discharge.h: discharge analysis of a coupled run (the head of the elevator; book ch. 4.1,
 * 8-10). An observer object that a run or a sweep calls every exchange or every k steps:
 *   cpl_discharge_create -> cpl_discharge_set_* -> cpl_discharge_observe(sim) ... ->
 *   cpl_discharge_get_result / _get_trajectory / _get_field / _get_image -> cpl_discharge_free.
 * Nothing is computed unless observe is called: a run without an observer pays nothing.
 *
 * Angles. The bucket rotation angle theta is the bucket's path coordinate past the entry of the
 * head-drum wrap divided by the drum radius: 0 when the bucket enters the wrap (attachment point
 * level with the drum axis on the up side), 90 deg at the top dead centre, 180 deg on leaving
 * the wrap; on the down leg it goes on growing at the same rate (an "equivalent rotation", the
 * time axis of the book's camera windows 30-220 deg). It is the angle gamma of eq 4.7-4.10:
 * a particle leaving at gamma moves at speed v in the direction gamma from the vertical
 * (x = v sin(gamma) t, z = v cos(gamma) t - g t^2 / 2), and eq 4.8 gives gamma = 90 deg at the
 * mixed boundary (r_s omega^2 = g), earlier for faster drums.
 *
 * Content. A bucket's content is the particles whose centres lie in its cavity (bucket frame of
 * mdl/bucket.h: rear wall to the tilted front wall, across the width, bottom to rim plus a
 * margin for the heap) when the bucket passes the reference angle (default -5 deg, just before
 * the wrap). A member leaves when its centre is no longer in the cavity; it is then followed
 * until its fate is known: the discharge chute (x beyond chute_x_m, or removed from the domain
 * on the down side), the up shaft or the return shaft (z below shaft_z_m on x < 0 or x > 0), or
 * still undecided when the observer stops; members never leaving are retained (carried down).
 *
 * Not thread-safe; one observer per sim. Frame: x from the up leg to the down leg, z up, head
 * drum axis at (0, 0, head_height_m) (models/data/validation-elevator.yaml). */
#ifndef ELEVSIM_CPL_DISCHARGE_H
#define ELEVSIM_CPL_DISCHARGE_H

#include <stddef.h>

#include <cpl/sim.h>
#include <cpl/status.h>
#include <mdl/bucket.h>
#include <mdl/elevator.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cpl_discharge cpl_discharge;

/* Discharge regimes (book 4.1.1-4.1.3). */
enum { CPL_REGIME_NONE = 0, CPL_REGIME_GRAVITY, CPL_REGIME_MIXED, CPL_REGIME_CENTRIFUGAL };
/* "gravity", "mixed", "centrifugal", or "none" (static string). */
const char *cpl_discharge_regime_name(int regime);

/* Geometry the observer needs, [m] and [m/s^2]. */
typedef struct {
    double drum_radius_m, head_height_m; /* head drum pitch radius and axis height */
    double gravity_m_s2;                 /* magnitude, along -z */
    /* cavity in the bucket frame: rear wall at x = rear_x_m, front wall at
     * x = rear_x_m + bottom_depth_m + z tan_front (0 <= z <= height_m), |y| < half_width_m */
    double rear_x_m, bottom_depth_m, height_m, half_width_m, tan_front;
    double rim_margin_m;   /* content counted up to this above the rim (default 0.01) */
    double chute_x_m;      /* a thrown particle beyond this x has reached the discharge chute */
    double shaft_z_m;      /* below this z it has fallen back down a shaft */
} cpl_discharge_geom;

/* The geometry of bucket b (mdl/bucket.h) on a head drum of radius r at height H, gravity g;
 * chute_x_m and shaft_z_m from the machine's casing (outer wall of the down shaft, bottom of
 * the discharge opening: mdl_casing_for_machine or the case's). CPL_E_INPUT on non-positive
 * sizes. */
int cpl_discharge_geom_default(const mdl_bucket *b, const mdl_casing *casing,
                               double drum_radius_m, double head_height_m, double gravity_m_s2,
                               cpl_discharge_geom *out);

/* Radii from the head drum axis of the bucket's inner edge (top of the rear wall) and outer
 * edge (front lip) on the wrap [m]: the r of the pole method. */
void cpl_discharge_edge_radii(const cpl_discharge_geom *g, double *r_inner_m, double *r_outer_m);

/* Pole method (eq 4.2-4.4): pole distance l_p = g / omega^2 [m] (eq 4.3) into *pole_m (may be
 * NULL); returns the regime: gravity when l_p >= r_outer, centrifugal when l_p <= r_inner, mixed
 * between (the radii of the bucket's outer and inner edge; the book's r1/r2 naming is swapped
 * between text and figure). CPL_REGIME_NONE for omega <= 0 or r_inner > r_outer. */
int cpl_discharge_pole_regime(double g_m_s2, double omega_rad_s, double r_inner_m,
                              double r_outer_m, double *pole_m);

/* Discharge start angle of eq 4.8: gamma = asin(g / (r_s omega^2)) [deg], the bucket rotation
 * past the wrap entry (see the file comment); NAN when g > r_s omega^2 (no centrifugal start:
 * the content stays in until gravity tips it out past the top). */
double cpl_discharge_start_angle_eq48(double g_m_s2, double r_s_m, double omega_rad_s);

/* Create an observer for geometry g (copied). *out owns all it allocates. CPL_E_INPUT,
 * CPL_E_NOMEM. */
int cpl_discharge_create(const cpl_discharge_geom *g, cpl_discharge **out);
/* Free (NULL-safe; sets *o = NULL). */
void cpl_discharge_free(cpl_discharge **o);
/* Message of the last failure ("" if none). */
const char *cpl_discharge_errmsg(const cpl_discharge *o);
/* Install a handler called on every failure of o (NULL: store only). */
int cpl_discharge_set_err_handler(cpl_discharge *o, cpl_err_handler fn, void *user);

/* Follow only these n buckets (indices of the drive's buckets; copied). Default: all. */
int cpl_discharge_set_buckets(cpl_discharge *o, int n, const int *buckets);
/* Reference angle at which the content is taken, and the angle after which a pass ends [deg]
 * (defaults -5 and 250). A pass also waits up to settle_s (default 0.5 s) after the stop angle
 * for thrown particles to reach the chute or a shaft. */
int cpl_discharge_set_angles(cpl_discharge *o, double ref_deg, double stop_deg, double settle_s);

/* Speed fields as the rig's high-speed camera saw them (book ch. 8: 500 fps, raster in the
 * head, bucket rotation 30-220 deg in 10 deg steps). Particle speeds in the x-z plane
 * (|(v_x, v_z)|, what PIV measures in the camera plane) are averaged, over the frames in which
 * the field bucket's angle lies within half a step of angle_j, in every raster cell and in each
 * named window (a rectangle of the x-z plane). */
#define CPL_DISCHARGE_MAX_WINDOWS 8
typedef struct {
    int bucket;                 /* the bucket whose angle drives the field (-1: the first
                                   bucket found with content) */
    double x0_m, x1_m, z0_m, z1_m, cell_m; /* raster (x-z plane) */
    double angle0_deg, angle_step_deg;
    int n_angles;
    int n_windows;
    char window_name[CPL_DISCHARGE_MAX_WINDOWS][16];
    double window_m[CPL_DISCHARGE_MAX_WINDOWS][4]; /* x0, x1, z0, z1 */
} cpl_discharge_field_spec;
/* Defaults for drum radius r and head height H: raster x in [-0.30, 0.30], z in [H - 0.20,
 * H + 0.30], 10 mm cells; angles 30, 40, ... 220 deg; windows "start" (above the drum top, where
 * the discharge begins), "middle" (between the top and the down-side wall) and "end" (in front
 * of the discharge chute). Field bucket -1. */
cpl_discharge_field_spec cpl_discharge_field_default(double drum_radius_m, double head_height_m);
/* Switch the field on (spec copied; CPL_E_INPUT on an empty raster or angle list). */
int cpl_discharge_set_field(cpl_discharge *o, const cpl_discharge_field_spec *spec);
/* Keep a picture of the head (every particle's x, z and in-plane speed, the field bucket's
 * cavity outline) the first time the field bucket reaches each of these n angles [deg]. */
int cpl_discharge_set_image_angles(cpl_discharge *o, int n, const double *angles_deg);

/* Look at the sim now (call after cpl_sim_advance_to, every exchange or every k steps; the
 * resolution of every angle and time below is that interval). CPL_E_NOMEM, CPL_E_INPUT for a
 * bucket index the sim does not have. */
int cpl_discharge_observe(cpl_discharge *o, cpl_sim *sim);
/* 1 when every followed bucket that took content has finished its pass (the caller may stop),
 * else 0. */
int cpl_discharge_done(const cpl_discharge *o);

/* Result of one pass of one bucket over the head. Angles [deg] as in the file comment, times [s]
 * of the sim; NAN where not reached. */
typedef struct {
    int bucket;
    int finished;            /* 1: the pass ended (stop angle + settling); 0: still running */
    double t_ref_s;          /* when the content was taken */
    double mass_kg;          /* content then */
    double r_s_m;            /* radius of the content's centre of mass from the drum axis */
    double omega_rad_s;      /* bucket angular speed over the wrap (mean, from the angle) */
    double content_speed_m_s;/* r_s omega: the content moves faster than the belt */
    double start_deg, end_deg;        /* first and last member leaving */
    double p10_deg, p50_deg, p90_deg; /* 10 / 50 / 90 % of the content's mass left */
    double start_s, end_s, t10_s, t90_s;
    double discharge_time_s;          /* t90 - t10 */
    double front_fraction;   /* mass fraction leaving over the front half of the opening
                                (towards the front lip: thrown outward) */
    int regime_flow;         /* from front_fraction: gravity < 0.3 <= mixed <= 0.7 < centrifugal */
    double pole_m, r_inner_m, r_outer_m;
    int regime_pole;         /* cpl_discharge_pole_regime at omega_rad_s */
    double eq48_deg;         /* cpl_discharge_start_angle_eq48(g, r_s, omega) */
    double chute_kg, up_shaft_kg, return_shaft_kg, retained_kg, undecided_kg;
    double spread_max_m;     /* largest RMS radius of the thrown cloud about its centre */
    double p01_deg;          /* 1 % of the mass left: the onset of discharge, robust against a
                                single sphere jerked off the heap at the wrap entry */
} cpl_discharge_result;
/* Number of passes recorded so far (one per bucket and passage over the head). */
int cpl_discharge_count(const cpl_discharge *o);
/* Result of pass i (0-based, in order of the reference crossing). CPL_E_INPUT for a bad i. */
int cpl_discharge_get_result(const cpl_discharge *o, int i, cpl_discharge_result *out);

/* One sample of a pass's throw: the centre of mass of its members that have left the bucket and
 * have no fate yet (in flight or sliding in the hood), their RMS radius about it, and the
 * centre of mass of the members still in the bucket. */
typedef struct {
    double t_s, angle_deg;
    double flying_kg, x_m, z_m, vx_m_s, vz_m_s, spread_m;
    double in_bucket_kg, bucket_x_m, bucket_z_m;
} cpl_discharge_sample;
/* The samples of pass i (borrowed; valid until the next observe or free). */
int cpl_discharge_get_trajectory(const cpl_discharge *o, int i, const cpl_discharge_sample **s,
                                 size_t *n);

/* The first moment after release of every member of pass i that left the bucket without
 * contact (net contact force zero): time, position and velocity, for throw analyses of single
 * particles (eq 4.9-4.10). Members followed individually: at most 4096 per pass. */
typedef struct {
    long long id;
    double t_s, angle_deg, x_m[2], v_m_s[2]; /* x-z plane: (x, z) and (v_x, v_z) */
} cpl_discharge_release;
int cpl_discharge_get_releases(const cpl_discharge *o, int i, const cpl_discharge_release **r,
                               size_t *n);
/* Path (t, x, z) every observation of one followed particle id after its release, until its
 * fate is known (set before its release; one particle at a time; 0 = none). */
int cpl_discharge_set_track_id(cpl_discharge *o, long long id);
int cpl_discharge_get_track(const cpl_discharge *o, const double **t_x_z, size_t *n);

/* The speed field (after cpl_discharge_set_field). Arrays are borrowed, laid out
 * [angle][z][x] (nx * nz cells per angle, x fastest); mean in-plane speed, mean v_x and v_z
 * [m/s] (NAN in cells with no sample), particle samples per cell, frames per angle. Windows:
 * [angle][window] mean speed (NAN if empty) and samples. */
typedef struct {
    const cpl_discharge_field_spec *spec;
    int nx, nz;
    const double *speed_m_s, *vx_m_s, *vz_m_s;
    const long *samples;
    const long *frames;            /* per angle */
    const double *window_speed_m_s;
    const long *window_samples;
} cpl_discharge_field;
int cpl_discharge_get_field(cpl_discharge *o, cpl_discharge_field *out);

/* A picture of the head at a chosen angle (cpl_discharge_set_image_angles). */
typedef struct {
    double angle_deg, t_s;    /* asked angle, time taken */
    size_t n;
    const double *x_m, *z_m, *speed_m_s, *radius_m;
    double outline_m[10];     /* field bucket cavity outline: 5 (x, z) points, closed */
    int taken;                /* 0: the bucket never reached the angle */
} cpl_discharge_image;
int cpl_discharge_image_count(const cpl_discharge *o);
int cpl_discharge_get_image(const cpl_discharge *o, int j, cpl_discharge_image *out);

/* Write the speed field and the windows to an HDF5 file (datasets angle_deg, x_m, z_m,
 * speed_m_s, vx_m_s, vz_m_s [angle][z][x], samples, frames, window_names, window_bounds_m,
 * window_speed_m_s [angle][window]; groups angle_NNN with each angle's [z][x] slices for the
 * XDMF), atomically (path.tmp + rename), and beside it the XDMF
 * sidecar <path without .h5>.xdmf that ParaView opens: one grid per angle (the angle [deg] as
 * its Time), cells in the x-z plane. CPL_E_IO, CPL_E_INPUT when no field was set. */
int cpl_discharge_write_field_h5(cpl_discharge *o, const char *path);
/* The same as CSV, one row per cell with samples: angle_deg,x_m,z_m,speed_m_s,vx_m_s,vz_m_s,
 * samples; and the windows as angle_deg,window,speed_m_s,samples in path_windows (may be
 * NULL). Atomic. */
int cpl_discharge_write_field_csv(cpl_discharge *o, const char *path, const char *path_windows);

#ifdef __cplusplus
}
#endif
#endif
