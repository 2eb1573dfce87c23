/* cpl/filling.h: the book's filling analyses (boot) from a coupled run, as an observer the run
 * calls between advances (docs/analyses.md, section Filling; Gelnar & Zegzulka 2019, ch. 4):
 *   - per bucket pass through the filling zone: the particles' force on the bucket along its
 *     running direction vs time (digging force when scooping, direct-flow force when filled from
 *     the chute), the work A = int F ds (eq 4.16), the mean drag F_hs = A / s, the content when
 *     the bucket leaves the zone, its filling factor k_phi = m / (rho_v V_k) and the specific
 *     work A_h = A / (V_k k_phi rho_v z_k) (eq 4.15, z_k = 1 per pass);
 *   - over the run: the mean k_phi, the throughput Q_h of eq 4.1 (Q_h = V_k k_phi v / t_k 3.6
 *     rho_s [t/h]) vs the throughput measured as the mass crossing the discharge plane per time,
 *     and the direct-flow drag of eq 4.11 for comparison when a fall height is given.
 * V_k and the content test come from the bucket mesh (mdl/bucket_volume.h).
 *
 * Lifecycle: cpl_filling_create -> (cpl_sim_advance_to; cpl_filling_observe)* ->
 * cpl_filling_get_results / _write / _plot -> cpl_filling_free. The force of a window is the
 * impulse difference over it (cpl_sim_get_bucket_impulse), so observing every millisecond gives
 * millisecond means whatever the exchange interval. */
#ifndef ELEVSIM_CPL_FILLING_H
#define ELEVSIM_CPL_FILLING_H

#include <stddef.h>

#include <cpl/sim.h>
#include <mdl/elevator.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cpl_filling cpl_filling;

typedef struct {
    /* bucket surface in the bucket frame (mdl/bucket.h), copied; required (the coupled case's
     * bucket: mdl_elevator_settings) */
    const double *bucket_vert;
    size_t bucket_nv;
    const int *bucket_tri;
    size_t bucket_nt;
    double bulk_density_kg_m3; /* rho_v = rho_s of eqs 4.1, 4.11, 4.15 of the fed material
                                  (no default: the case's, mdl_elevator_settings) */
    /* The filling zone as nominal belt path coordinates [m] (cpl_path_eval: 0 at the up-leg
     * tangent point of the boot drum, increasing in the running direction, modulo the loop).
     * Default (both NaN), in drum radii r so that it scales with the machine: from z = 2 r on
     * the down leg (2H + pi r - 2 r: descending buckets plough into the boot bed before the
     * wrap) to z = 5.2 r on the up leg (0.25 and 0.65 m on the rig's 0.125 m drums: its feed
     * outlet 0.35 m + 0.30 m, where the run summary samples k_phi). A pass ends, and
     * its content is taken, when the bucket leaves the zone. */
    double zone_from_m, zone_to_m;
    double heap_m;             /* particles up to this far above the brim count as content (0) */
    /* The discharge plane: a particle counts as delivered when first seen at x > discharge_x_m
     * and z > discharge_z_m (defaults NaN: x = 1.64 drum radii, beyond the down-leg buckets'
     * reach on buckets projecting up to 0.6 r (0.205 m on the rig), z = H / 2; a case with
     * larger buckets gives it). */
    double discharge_x_m, discharge_z_m;
    /* The measured throughput is taken over t >= this [s] (NaN: the second half of the observed
     * span, the first being start-up). */
    double measure_from_s;
    double fall_height_m;      /* h1 of eq 4.12 for the eq 4.11 reference drag (0: none) */
    /* Circulation (the book's runs with the discharged material fed back to the boot): when
     * return_radius_m > 0, each particle the DEM removed on leaving the domain since the last
     * observation re-enters at rest at a free random point of the box return_lo_m ..
     * return_hi_m (where the return chute would end), as a sphere of this radius and DEM
     * material return_material (one radius: for the monodisperse cases). The return's transit
     * time and the hopper are not modelled. Off by default. */
    double return_lo_m[3], return_hi_m[3];
    double return_radius_m;
    int return_material;
    unsigned long return_seed;  /* the re-entry points' random stream (deterministic) */
} cpl_filling_settings;

/* Defaults as documented on the fields. */
cpl_filling_settings cpl_filling_settings_default(void);

/* The settings of case S's analyses on sim: the case's bucket mesh, and its discharge plane x
 * and bulk density where *fs leaves them NaN; with circulate, the circulation's return box in
 * the down shaft above the boot (x from the buckets' reach + 8 mm to the outer wall - 0.01 m,
 * |y| < the bucket's half width + 0.02 m, z from 0.4 r to 2.4 r), the re-entering spheres as
 * the run's first particle (filling_case.c). */
void cpl_filling_settings_for_case(cpl_filling_settings *fs, cpl_sim *sim,
                                   const mdl_elevator_settings *S, int circulate);

/* The direct-flow filling drag of eq 4.11 [N]: F_s = m_b (v_1 + v) v / t_k, with m_b the
 * content per bucket [kg] (V_k k_phi rho_v), v_1 the material's entry speed into the bucket
 * and v the belt speed [m/s], t_k the bucket pitch [m]. */
double cpl_filling_eq411_N(double m_b_kg, double v1_m_s, double v_m_s, double pitch_m);

/* One bucket's pass through the filling zone. */
typedef struct {
    int bucket;
    double t_in_s, t_out_s;  /* the observations before entering and on leaving the zone */
    double path_m;           /* distance run by the bucket's attachment point in the zone */
    double work_J;           /* A = int F ds against the particles' force (eq 4.16) */
    double force_mean_N;     /* F_hs = A / s (eq 4.16) */
    double force_peak_N;     /* largest observation-window mean */
    double content_kg;       /* particles inside the bucket on leaving the zone */
    long content_count;
    double k_phi;            /* content_kg / (rho_v V_k), dimensionless */
    double A_h_J_kg;         /* A / (V_k k_phi rho_v), z_k = 1 (eq 4.15); 0 for an empty bucket */
} cpl_filling_pass;

/* Figures over the run so far. */
typedef struct {
    double V_k_m3;               /* the bucket's water volume (brim) */
    double brim_m;               /* brim level in the bucket frame */
    double bulk_density_kg_m3;
    double pitch_m;              /* t_k: belt length / bucket count */
    double belt_speed_m_s;       /* mean speed of the buckets over the observations */
    size_t n_passes;
    const cpl_filling_pass *pass;/* borrowed, valid until the next observe or free */
    double k_phi_mean;           /* mean over the passes */
    double Q_h_eq41_t_h;         /* eq 4.1 with k_phi_mean, belt speed, t_k, rho_s */
    double delivered_kg;         /* mass that crossed the discharge plane since create */
    double measure_from_s, measure_to_s;
    double Q_h_measured_t_h;     /* delivered mass per time over [measure_from, measure_to] */
    double left_domain_kg;       /* the DEM's count of particles removed on leaving the domain */
    double work_total_J, content_total_kg;
    double A_h_J_kg;             /* eq 4.15 over all passes: sum A / sum content (z_k passes) */
    double F_s_eq411_N;          /* eq 4.11 with k_phi_mean, v, v_1 = sqrt(2 g h1); 0 if h1 = 0 */
    long returned;               /* circulation: particles re-entered, their mass [kg], and */
    double returned_kg;          /* those still owed (no free point found yet) */
    long return_owed;
    /* over the measuring window: the drive's electric power and head-shaft torque, the boot bed
     * (particles below the boot axis); the power's scatter is the standard deviation of its
     * means over successive bucket pitches (power_pitch_means of them) */
    double power_mean_W, power_sd_W, torque_mean_N_m, bed_mean_kg;
    size_t power_pitch_means;
} cpl_filling_results;

/* Create an observer of sim (borrowed: must be initialised and outlive the observer; the
 * buckets must be DEM parts). Takes the first observation at once. CPL_E_INPUT names the
 * setting or the mesh fault; CPL_E_NOMEM. *out owns all it allocates (and is NULL on failure,
 * the message then in *msg when msg is non-NULL, up to msg_size bytes). */
int cpl_filling_create(cpl_sim *sim, const cpl_filling_settings *s, cpl_filling **out,
                       char *msg, size_t msg_size);
/* Free (NULL-safe); sets *f = NULL. */
void cpl_filling_free(cpl_filling **f);
/* The message of the last failure. */
const char *cpl_filling_errmsg(const cpl_filling *f);
/* Install a handler called on every failure of f (NULL: store only; a new observer reports to
 * its sim's handler). */
int cpl_filling_set_err_handler(cpl_filling *f, cpl_err_handler fn, void *user);

/* Observe the sim at its current time (after cpl_sim_advance_to): the window since the last
 * observation gives each bucket's mean force along its running direction, passes are opened
 * and closed as buckets enter and leave the zone, and crossings of the discharge plane are
 * counted; with circulation on, the particles that left the domain re-enter (the sim's DEM gets
 * new particles). Calls at the same time as the last are ignored. CPL_E_INPUT if the sim went
 * back in time; CPL_E_NOMEM. */
int cpl_filling_observe(cpl_filling *f, cpl_sim *sim);

/* The observer's whole state as a block for a coupled checkpoint (cpl_sim_checkpoint_write's
 * user block): *out malloc'd (free it), *len its size. CPL_OK or CPL_E_NOMEM. */
int cpl_filling_pack(cpl_filling *f, void **out, size_t *len);
/* Replace the state of f (created on the same case and sim) by a block of cpl_filling_pack,
 * after cpl_sim_checkpoint_read has restored the sim: the resumed observer continues as the
 * uninterrupted one. CPL_E_INPUT (not a filling block, or another case's: the message says
 * which), CPL_E_NOMEM. */
int cpl_filling_unpack(cpl_filling *f, const void *buf, size_t len);

/* Results so far (see cpl_filling_results). */
int cpl_filling_get_results(const cpl_filling *f, cpl_filling_results *out);
/* Force series of bucket k: n observation windows, window end times [s], mean force along the
 * running direction [N] (positive against the motion), nominal path coordinate at the window
 * end [m] and the work since create [J]. Borrowed, valid until the next observe or free. */
int cpl_filling_get_series(const cpl_filling *f, int k, size_t *n, const double **time_s,
                           const double **force_N, const double **path_m,
                           const double **work_J);

/* Write <prefix>_fill_passes.csv (one row per pass), <prefix>_fill_force.csv (time_s, bucket,
 * path_m, force_run_N, work_J, in_zone per observation and bucket, and the mass delivered
 * since create, delivered_kg) and
 * <prefix>_fill_summary.json, each atomically (temp file + rename). CPL_E_IO names the path. */
int cpl_filling_write(cpl_filling *f, const char *prefix);
/* PNG plots: <prefix>_fill_force_bNN.png per bucket that ran through the zone (force vs time,
 * the zone windows shaded by their passes' mean drag) and <prefix>_fill_kphi.png (k_phi per
 * pass). CPL_E_IO names the path. */
int cpl_filling_plot(cpl_filling *f, const char *prefix);

#ifdef __cplusplus
}
#endif
#endif
