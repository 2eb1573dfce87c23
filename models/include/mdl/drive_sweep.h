/* mdl/drive_sweep.h: stand-alone drive-train sweeps on a machine (no particles; docs/drive.md).
 *  1. power vs belt speed over converter frequencies, empty and with the analytic load of
 *     drive/load.h (content weight + direct-flow drag);
 *  2. take-up sizing at one frequency and load: the take-up forces for which the belt does not
 *     slip on the drive drum (slip margin > 0), the up-leg deflection stays under a limit and
 *     the tight-side tension under the belt's allowance.
 * Each run starts at the synchronous belt speed, holds its frequency and lasts at least one
 * belt loop. Made with mdl_drive_sweep_create, then the frequencies, the load and the take-up
 * range set, then run point by point. */
#ifndef ELEVSIM_MDL_DRIVE_SWEEP_H
#define ELEVSIM_MDL_DRIVE_SWEEP_H

#include <stddef.h>
#include <drive/load.h>
#include <drive/params.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { MDL_DRIVE_SWEEP_MAX_FREQ = 256 };

typedef struct mdl_drive_sweep mdl_drive_sweep;

/* Why a take-up sizing run fails (bits of mdl_drive_sweep_point.fails). */
enum {
    MDL_SWEEP_FAIL_SLIP = 1,       /* the belt slips on the drive drum (slip margin <= 0) */
    MDL_SWEEP_FAIL_DEFLECTION = 2, /* the up-leg deflection reaches the limit */
    MDL_SWEEP_FAIL_TENSION = 4,    /* the tight-side tension reaches the belt's allowance */
    MDL_SWEEP_FAIL_TRAVEL = 8,     /* the take-up travel leaves the machine's travel range */
    MDL_SWEEP_FAIL_NOCONV = 16     /* the drive train refused the point or failed (message in ctx) */
};
/* The figures of one run: power and belt speed averaged over its second half, the extremes
 * after its first fifth; steady 0 when the power never settled within 4 x its length; fails
 * the limits a take-up sizing run misses (0 for a speed run). */
typedef struct {
    double power_W, speed_m_s, margin_min, defl_max_m, tight_max_N;
    double travel_min_m, travel_max_m; /* take-up travel, positive down */
    int steady;
    unsigned fails;
} mdl_drive_sweep_point;
/* The failures of a point as words ("slip, deflection"), "" for none, into buf. */
void mdl_drive_sweep_fails_format(unsigned fails, char *buf, size_t len);

/* The machine of drive case case_path (NULL: none) or `machine` (a name or file; NULL: the
 * case's, else validation-elevator) with the case's overrides and its `load:` section. The
 * sweep reports through ctx, which must outlive it. MDL_OK, or MDL_E_INPUT / MDL_E_IO naming
 * file, line and key. */
int mdl_drive_sweep_create(mdl_ctx *ctx, const char *case_path, const char *machine,
                           mdl_drive_sweep **out);
void mdl_drive_sweep_free(mdl_drive_sweep **sw);
const drive_params *mdl_drive_sweep_machine(const mdl_drive_sweep *sw);
/* The machine file's path (absolute where it resolves), and the machine as it was named. */
const char *mdl_drive_sweep_machine_path(const mdl_drive_sweep *sw);
const char *mdl_drive_sweep_machine_name(const mdl_drive_sweep *sw);

/* The frequencies of the speed sweep (n = 0: the converter's range in 5 Hz steps) and the
 * take-up sizing's f0_Hz (NaN: the converter's rated frequency). MDL_E_INPUT for a frequency
 * outside the converter's range. */
int mdl_drive_sweep_set_frequencies(mdl_drive_sweep *sw, const double *f_Hz, int n,
                                    double f0_Hz);
int mdl_drive_sweep_n_frequencies(const mdl_drive_sweep *sw);
double mdl_drive_sweep_frequency(const mdl_drive_sweep *sw, int i); /* i = n: f0 */

/* The load of a sweep without a case `load:` section: filling factor k_phi, or the capacity
 * mass_rate_t_h (NaN: not given) at each speed; bucket volume (NaN: the machine's bucket to the
 * rim) and bulk density (NaN: the bulk material's, when named, else none: empty only).
 * MDL_E_INPUT for an unknown material. Call after the frequencies. */
int mdl_drive_sweep_set_load(mdl_drive_sweep *sw, const char *material, double k_phi,
                             double bucket_volume_m3, double bulk_density_kg_m3,
                             double mass_rate_t_h);
/* 1 when the sweep has a load (a case's or the options'). */
int mdl_drive_sweep_loaded(const mdl_drive_sweep *sw);
/* The load at frequency i (i = n: f0), NULL when the sweep has none; *why is NULL, or says why
 * that load cannot be carried at that frequency. */
const drive_analytic_load *mdl_drive_sweep_load(const mdl_drive_sweep *sw, int i,
                                                const char **why);

/* The take-up sizing's limits and range (NaN: a span deflection of H / 320, a belt tension of
 * six times the machine's take-up force, forces 0.1 .. 1.5 x it in steps of 0.1 x it).
 * MDL_E_INPUT for an empty range or a step <= 0. */
int mdl_drive_sweep_set_takeup(mdl_drive_sweep *sw, double deflection_limit_m,
                               double max_tension_N, double min_N, double max_N, double step_N);
/* A resisting torque on the boot drum in the loaded runs (N m, held; 0: none), e.g. the
 * scooping resistance of a digging map (cpl/design.h). */
void mdl_drive_sweep_set_boot_load(mdl_drive_sweep *sw, double torque_N_m);
/* The limits and range in force. */
void mdl_drive_sweep_get_takeup(const mdl_drive_sweep *sw, double *deflection_limit_m,
                                double *max_tension_N, double *min_N, double *max_N,
                                double *step_N);
/* The number of take-up forces of the range. */
int mdl_drive_sweep_n_takeup(const mdl_drive_sweep *sw);

/* A run's length at frequency f: duration_s, or one belt loop at the synchronous speed where
 * that is longer. */
double mdl_drive_sweep_run_s(const mdl_drive_sweep *sw, double duration_s, double f_Hz);

/* One run at frequency i (i = n: f0) on the machine, empty (loaded 0) or with the load at that
 * frequency, of at least duration_s. MDL_OK, or MDL_E_NOCONV with the drive's message. */
int mdl_drive_sweep_run_speed(const mdl_drive_sweep *sw, int i, int loaded,
                              double duration_s, mdl_drive_sweep_point *out);
/* The take-up sizing's run k at f0 (gravity take-up of force min + k step, the load at f0 if
 * any); *force_N and *ok (no failure: slip, deflection, tension and travel within their limits)
 * beside the figures. A point the drive train refuses (a force its take-up travel cannot hold)
 * or cannot integrate is a failing point (MDL_SWEEP_FAIL_NOCONV, the drive's message in ctx),
 * not an error: MDL_OK. */
int mdl_drive_sweep_run_takeup(const mdl_drive_sweep *sw, int k, double duration_s,
                               mdl_drive_sweep_point *out, double *force_N, int *ok);

/* A closed interval of a sampled quantity (a take-up force, a speed). */
typedef struct {
    double lo, hi;
} mdl_interval;
/* The feasible set of a sweep as what it is: the runs of consecutive points x[0 .. n) (ascending)
 * with ok[i] set, each as [x_first, x_last] of its run, into out (room for (n + 1) / 2). A set
 * with a gap (a failing point between passing ones) gives two or more intervals. Returns the
 * count (0: nothing passes). */
int mdl_feasible_intervals(const double *x, const int *ok, int n, mdl_interval *out);
/* The set as text, "500 N, 1500 .. 3000 N" (a one-point interval as its value; "none" for an
 * empty set), into buf. */
void mdl_intervals_format(const mdl_interval *iv, int n, const char *unit, char *buf, size_t len);
#ifdef __cplusplus
}
#endif
#endif
