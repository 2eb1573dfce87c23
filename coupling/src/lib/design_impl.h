/* design_impl.h: the design object's layout, shared by design.c (reading, the drive runs),
 * design_takeup.c (take-up sizing, belt and deflection checks, verdicts) and design_report.c /
 * design_html.c (the report). Private to coupling/src/lib. */
#ifndef ELEVSIM_CPL_DESIGN_IMPL_H
#define ELEVSIM_CPL_DESIGN_IMPL_H

#include <cpl/design.h>
#include <drive/drive.h>
#include <mdl/drive_case.h>
#include <mdl/drive_sweep.h>
#include <mdl/motor.h>

#include "err.h"

/* A run's samples: time and the channels the report plots. */
typedef struct {
    size_t n, cap;
    double *t, *power, *head_torque, *tight, *slack, *defl, *travel, *current, *speed;
} design_series;

/* The digging map: the mean resistance F(v, m) = F0 + c v^2 + k (m - m_ref) a bucket meets over
 * the boot zone's path path_m (the filling observer's work per pass / path) in a boot holding a
 * bed of m kg (k = 0 without a bed term), valid over [v_min, v_max] x [bed_min, bed_max]; bed_kg
 * is the duty's bed (design.boot_bed_kg; m_ref when not given). */
typedef struct {
    int given, has_bed;
    double F0_N, c_N_s2_m2, path_m, v_min_m_s, v_max_m_s;
    double k_N_kg, bed_ref_kg, bed_min_kg, bed_max_kg, bed_kg;
    char source[256];
} design_digging;

struct cpl_design {
    cpl_err err;
    mdl_ctx *m;
    mdl_drive_case dc;
    mdl_nameplate np;
    char path[1024], machine_path[4096];
    /* the `design:` section */
    double f_Hz, power_margin, defl_limit_m, sf_min, strength_N_mm, gear_rated_N_m, belt_width_m;
    int defl_given;
    double takeup_min_N, takeup_max_N, takeup_step_N, takeup_margin, creep, heat_strain;
    double ramp_s, allow_lo, allow_hi, vfd_overload;
    int loops;
    design_digging dig;
    char coupled_case[4096];   /* design.coupled_case, resolved ("" when not given) */
    double coupled_duration_s, coupled_tol;
    double bolts, bolt_pullout_N, bolt_lever_m; /* buckets.bolts, .bolt_pullout_N, .bolt_lever_m */
    double hand_Ah, hand_ck, hand_secondary; /* the resistance sum's A_h, c_k, allowance */
    double unc_rel;            /* design.uncertainty_rel: every assumed input's range */
    int n_unc;                 /* design.uncertainty: per-input ranges */
    char unc_name[CPL_DESIGN_MAX_INPUTS][64];
    double unc_value[CPL_DESIGN_MAX_INPUTS];
    /* what the runs found */
    cpl_design_result r;
    design_series steady, dol, ramp;
    int n_span;               /* grid points of the up leg */
    double *span_z, *span_w, *span_wmax, *tens_s, *tens_T;
    int n_tens;
    int ran;
};

/* design_series: append one sample of d's outputs (0, or CPL_E_NOMEM). */
int design_series_add(design_series *s, drive_ctx *d);
void design_series_free(design_series *s);
/* The digging map's resistance at belt speed v and the duty's bed, and its boot-drum torque (0
 * without a map). */
double design_digging_force(const cpl_design *d, double v);
double design_digging_torque(const cpl_design *d, double v);
/* design.c: a drive train of the case on parameters p with the schedule (ts, fs), started at v0. */
int design_make_drive(cpl_design *d, const drive_params *p, size_t n, const double *ts,
                      const double *fs, double v0, drive_ctx **c);
/* design.c: advance c one sample to t with the case's load and the digging map. */
int design_step(cpl_design *d, drive_ctx *c, double t);
/* design.c: the capstan's slip-free take-up force with the present head tensions. */
double design_capstan_force(const drive_params *p, const drive_outputs *o);
/* design_uncertainty.c: the sensitivities and intervals into d->r. */
int design_uncertainty(cpl_design *d, void (*progress)(void *, const char *, double), void *user);
/* design_takeup.c: the take-up sizing at the duty into d->r.takeup. */
int design_takeup_run(cpl_design *d, void (*progress)(void *, const char *, double), void *user);
/* design_takeup.c: the belt, deflection, motor, start and take-up checks into d->r.check. */
void design_checks(cpl_design *d);
/* design_takeup.c: one check into r->check (unchecked when value or limit is not finite). */
void design_check_add(cpl_design_result *r, const char *name, double value, double limit,
                      int upper, const char *unit, const char *basis);
/* design_bolts.c: the bucket bolts' pull-out load into d->r (nothing without buckets.bolts). */
int design_bolts(cpl_design *d);
/* design_hand.c: the hand rule and the resistance sum into d->r (after the steady run). */
void design_hand(cpl_design *d);
/* design_hand.c: their section of the Markdown report. */
void design_md_hand(const cpl_design *d, FILE *f);
/* design_coupled.c: the coupled run's section of the Markdown report (nothing without one). */
void design_md_coupled(const cpl_design *d, FILE *f);
/* design_report.c: the Markdown and JSON reports into f. */
int design_write_md(const cpl_design *d, FILE *f, const char *const *png, int n_png);
int design_write_json(const cpl_design *d, FILE *f);
/* design_html.c: the plots (PNG paths into png[]) and the HTML page. */
int design_plots(cpl_design *d, const char *prefix, char png[][2200], int *n_png);
int design_write_html(const cpl_design *d, FILE *f, const char png[][2200], int n_png);

#endif
