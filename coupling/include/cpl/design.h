/* cpl/design.h: the design answer for one machine at one duty (docs/sizing.md): the motor power
 * with its breakdown, the start-up, the take-up force as a feasible set with its counterweight and
 * travel, the belt's safety factor and the up-leg deflection, each with a verdict against the
 * limit it was held to; beside them the hand rule an engineer would use (Q H / 367 with its
 * allowances). The fast path: the drive train with the analytic load of a drive case (content
 * weight, eq 4.11 filling drag) and, when the case gives a digging map, the scooping resistance
 * of the boot as a torque on the boot drum.
 *
 *   cpl_design *d;
 *   if (cpl_design_create("case.yaml", &d)) { puts(cpl_design_errmsg(d)); ... }
 *   cpl_design_run(d, progress, user);
 *   const cpl_design_result *r = cpl_design_get_result(d);
 *   cpl_design_write_report(d, "out/case");  // _design.html, .md, .json and the plots' PNGs
 *   cpl_design_free(&d);
 *
 * One object is one design; not thread-safe (the plots use PLplot's current stream). */
#ifndef ELEVSIM_CPL_DESIGN_H
#define ELEVSIM_CPL_DESIGN_H

#include <stddef.h>
#include <stdio.h>

#include <cpl/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct cpl_design cpl_design;

typedef enum { CPL_VERDICT_PASS = 0, CPL_VERDICT_FAIL = 1, CPL_VERDICT_UNCHECKED = 2 } cpl_verdict;

enum { CPL_DESIGN_MAX_ROWS = 16, CPL_DESIGN_MAX_CHECKS = 16, CPL_DESIGN_MAX_SETS = 32,
       CPL_DESIGN_MAX_INPUTS = 32 };

/* One assumed input of the uncertainty: its value, the relative range it was varied by, and the
 * change of the electric input and of the capstan take-up minimum at value (1 - rel) and
 * (1 + rel) (NaN where that value is outside the key's range). */
typedef struct {
    char name[64];
    double value, rel;
    double dP_lo_W, dP_hi_W, dF_lo_N, dF_hi_N;
} cpl_design_input;

/* One line of the power breakdown: a power [W] and how it was obtained. */
typedef struct {
    char name[48];
    double power_W;
    char how[160];
} cpl_design_row;

/* One check: value against limit (unit), the verdict and what the limit rests on. */
typedef struct {
    char name[64];
    double value, limit;
    char unit[16];
    int upper;          /* 1: value must stay at or below the limit; 0: at or above */
    cpl_verdict verdict;
    char basis[320];
} cpl_design_check;

/* A start from rest: direct on line (the full frequency at t = 0) or the converter's ramp. */
typedef struct {
    double duration_s, ramp_s;           /* run length; ramp time (0: DOL) */
    double peak_current_A, peak_motor_torque_N_m, peak_head_torque_N_m, peak_power_W;
    double peak_tight_N, min_slip_margin, t95_s; /* t95: the belt at 95 % of its steady speed */
    double capstan_min_N; /* the take-up force the start needs to run slip-free (capstan) */
} cpl_design_start;

/* The take-up sizing at the duty: one run per force. */
typedef struct {
    int n;
    double force_N[256], defl_max_m[256], margin_min[256], tight_max_N[256];
    double travel_min_m[256], travel_max_m[256];
    unsigned fails[256]; /* MDL_SWEEP_FAIL_* bits (mdl/drive_sweep.h) */
    int n_sets;          /* the feasible set as intervals [lo, hi] (a gap: two or more) */
    double set_lo_N[CPL_DESIGN_MAX_SETS], set_hi_N[CPL_DESIGN_MAX_SETS];
    double min_N;        /* the smallest feasible force (NaN: none) */
    double recommended_N;/* the smallest feasible force >= (1 + takeup_margin) min_N (NaN: none) */
    double counterweight_kg; /* gravity take-up: hanging mass for the recommended force less the
                                carriage (NaN: other types) */
    double spring_preload_N; /* spring and air-spring take-ups: the force at nominal (NaN: gravity) */
    double travel_needed_m;  /* stroke from the slack belt to the running maximum + creep (+ heat) */
    double travel_available_m;
} cpl_design_takeup;

/* The design point checked by a full coupled run (elevsim design --coupled): what the coupled
 * run's summary gives (elevsim run's <prefix>_summary.json; means over its second half, extremes
 * over the whole run) and the tolerance the electric input is held to. */
typedef struct {
    int given;
    char summary[1024];
    double simulated_s, power_W, head_torque_N_m, belt_speed_m_s, tension_max_N;
    double deflection_max_m, slip_margin_min, content_kg, filling_factor, tolerance;
} cpl_design_coupled;

/* Everything the design found (SI units). */
typedef struct {
    char case_path[1024], machine[256], version[64];
    double frequency_Hz, belt_speed_m_s, mass_rate_t_h, bucket_content_kg, lift_m;
    double loop_s, window_t0_s, window_t1_s; /* steady window: whole belt loops after the start */
    int loops;
    double electric_W, electric_sd_W, electric_peak_W; /* over the window */
    double motor_shaft_W, head_shaft_W, head_torque_N_m, head_torque_peak_N_m;
    double rated_power_W, power_margin, required_rating_W, loading; /* loading: shaft / rated */
    int n_rows;
    cpl_design_row row[CPL_DESIGN_MAX_ROWS];
    double audit_residual_W; /* electric - sum of the rows (the stored change is a row) */
    /* the hand rule: P_lift = Q H / 367 [kW] at the head shaft, H the centre distance, times the
     * allowance range; the electric input after the gear and motor efficiencies */
    double hand_lift_W, hand_allow_lo, hand_allow_hi, hand_shaft_lo_W, hand_shaft_hi_W;
    double hand_electric_lo_W, hand_electric_hi_W, implied_allowance;
    /* the resistance sum, in the manner of DIN 22101's sum of resistances, each from what an
     * engineer has by hand: the lift m' g (H + r - h_feed), the acceleration of the feed to belt
     * speed (direct flow: eq 4.11, m' (v_1 + v) v), the scooping c_k A_h m' (eq 4.13-4.20, A_h
     * read off a chart: design.hand_scooping_work_J_kg; NaN when not given), the drums' and
     * belt's secondary resistances as a fraction of those; then the gear and the motor's rated
     * efficiency */
    double res_lift_W, res_feed_W, res_scoop_W, res_secondary_W, res_shaft_W, res_gear_W;
    double res_motor_W, res_electric_W;
    int digging;         /* 1: the digging map was applied */
    double digging_force_N, digging_in_range;
    double digging_bed_kg, digging_bed_in_range; /* the duty's bed (NaN: no bed term) */
    cpl_design_start dol, ramp;
    double tight_max_N, belt_allow_N, belt_strength_N, safety_factor, safety_factor_min;
    double defl_max_m, defl_limit_m;
    /* the bucket bolts' pull-out load per bolt: the largest (NaN: buckets.bolts not given), and on
     * the head wrap, the boot wrap (with the lip force) and the up leg; where the largest is; the
     * lever the bolts take the moments at */
    double bolt_load_N, bolt_head_N, bolt_boot_N, bolt_up_N, bolt_lever_m, bolt_rated_N;
    char bolt_where[96];
    /* the take-up force for slip-free running by the capstan (Euler-Eytelwein) with the run's own
     * head tensions: F + 2 (T1 - e^(mu pi) T2) / (e^(mu pi) - 1), the largest over the window */
    double capstan_min_N;
    cpl_design_takeup takeup;
    int n_checks;
    cpl_design_check check[CPL_DESIGN_MAX_CHECKS];
    /* uncertainty: local sensitivities to the machine file's [assumed] inputs, one at a time,
     * each over one belt loop; the interval adds the larger change of each input in quadrature
     * (independent inputs; each range read as one standard deviation) */
    int n_inputs;
    cpl_design_input input[CPL_DESIGN_MAX_INPUTS];
    double power_lo_W, power_hi_W, capstan_lo_N, capstan_hi_N;
    cpl_design_coupled coupled;
    double wall_s;       /* the design's run time */
} cpl_design_result;

/* Read the drive case at path (docs/machine-format.md, "Drive cases") with its optional
 * `design:` section (docs/sizing.md). CPL_OK, or CPL_E_INPUT / CPL_E_IO naming file, line and
 * key (the message through cpl_design_errmsg; *out is then still set: free it). */
int cpl_design_create(const char *path, cpl_design **out);
void cpl_design_free(cpl_design **d);
const char *cpl_design_errmsg(const cpl_design *d);

/* Run the design: the steady duty run, the two starts, the take-up sizing; progress (NULL: none)
 * is called with a stage name and the fraction done. CPL_OK, or CPL_E_NOCONV with the drive's
 * message. */
int cpl_design_run(cpl_design *d, void (*progress)(void *user, const char *stage, double frac),
                   void *user);
const cpl_design_result *cpl_design_get_result(const cpl_design *d);

/* Write <prefix>_design.html (self-contained: the plots inline), <prefix>_design.md,
 * <prefix>_design.json and the plots <prefix>_design_*.png, each atomically. CPL_OK or
 * CPL_E_IO naming the path. */
int cpl_design_write_report(cpl_design *d, const char *prefix);

/* The report as Markdown text (the verdicts first, then the power breakdown, the hand rule, the
 * start, the take-up and the belt) into f: what `elevsim design` prints. CPL_OK or CPL_E_IO. */
int cpl_design_write_text(const cpl_design *d, FILE *f);

/* The version text the report's plots and pages carry (the command's `elevsim --version`). */
void cpl_design_set_version(cpl_design *d, const char *version);

/* The digging map from coupled boot runs: the `elevsim fill` summaries (<prefix>
 * _fill_summary.json) of runs at one or more speeds; the passes that closed in each run's
 * measuring window give the mean resistance over the zone's path, fitted as F0 + c v^2 by least
 * squares (a constant at one speed). Writes a table per run and the `design: digging:` section
 * to paste into a design case on out. CPL_OK, or CPL_E_INPUT with the file, line and key in
 * err. */
int cpl_design_fit_digging(const char *const *summaries, int n, FILE *out, char *err,
                           size_t len);

/* The coupled case of design.coupled_case, its path resolved against the design case's
 * directory (NULL when the case gives none), and design.coupled_duration_s into *duration_s (0:
 * the coupled case's own run.duration_s). */
const char *cpl_design_coupled_case(const cpl_design *d, double *duration_s);

/* The design point against a coupled run of it: the run's summary (elevsim run's
 * <prefix>_summary.json) beside the design's figures in the report, and the check that the
 * design's electric input is within design.coupled_tolerance (default 10 %) of the run's. Call
 * after cpl_design_run. CPL_OK, or CPL_E_INPUT naming the file and key. */
int cpl_design_add_coupled(cpl_design *d, const char *summary_json);

/* The verdicts' words. */
const char *cpl_verdict_name(cpl_verdict v);

#ifdef __cplusplus
}
#endif
#endif
