/* cal_priv.h: the layout of mdl_cal, shared by calibrate.c, discriminate.c and report.c. */
#ifndef ELEVSIM_MDL_CAL_PRIV_H
#define ELEVSIM_MDL_CAL_PRIV_H

#include <mdl/machine.h>

#include "cal_impl.h"

/* How a parameter's physical domain maps to the unconstrained fit variable z (calibrate.c,
 * cal_x_of_z): affine (x = null + scale z), log (positive), logistic (in (lo, hi)), softplus
 * (above lo: a loss >= 0). */
enum { CAL_T_AFFINE, CAL_T_LOG, CAL_T_LOGISTIC, CAL_T_SOFTPLUS };

/* One fitted parameter: a declared one (eff < 0, key = index in the declared table) or an
 * effect's (eff = type index, key = parameter index). null: the value that switches the effect
 * off (declared: the sheet's value); scale: a typical size; prior_sd > 0: a prior
 * N(prior_mean, prior_sd) enters the residual. */
typedef struct {
    int eff, key;
    double null, scale;
    int kind;
    double lo, hi;
    double prior_mean, prior_sd;
    double start;              /* softplus: the lowest start of a fit (0: lo + scale / 10) */
    char name[80];
} cal_pspec;

typedef struct {
    int np;
    cal_pspec sp[MDL_CAL_MAX_PAR];
} cal_space;

typedef struct {
    int np;
    double x[MDL_CAL_MAX_PAR], se[MDL_CAL_MAX_PAR];
    double corr[MDL_CAL_MAX_PAR][MDL_CAL_MAX_PAR];
    double chi2, bic;
    double chi2_data;          /* chi^2 of the data alone (priors left out) */
    double free_step[MDL_CAL_MAX_PAR]; /* Gauss-Newton step from x with no bound (bounds note) */
    size_t N;
    int converged, status, niter;
} cal_fitres;

typedef struct {
    const mdl_recording *rec;
    drive_params p;            /* machine + header overrides */
    mdl_machine_effects eff;   /* the machine file's declared effects (on in every model) */
    int fit;
    int torque_input;          /* 1: coupled recording, shaft_torque_Nm replayed as the load */
    size_t n;
    const double *t;
    cal_qs_inputs in;
    const double *y[NCH];      /* measured (NULL: channel absent) */
    double noise[NCH];
    double *before[NCH], *after[NCH], *work[NCH];
    double *st[NST];           /* declared-model states */
    double *takeup_scaled;     /* scratch for the discrimination experiments */
} cal_rec;

struct mdl_cal {
    mdl_ctx *ctx;
    mdl_cal_options o;
    int nrec;
    cal_rec r[MDL_CAL_MAX_REC];
    char machine_path[4096];
    mdl_cal_result res;
    cal_space final;
    double xfinal[MDL_CAL_MAX_PAR];
    int decl_held[16];         /* declared parameters these recordings do not determine: held */
    int sensor_held[DRIVE_EFFECT_MAX_PARAMS]; /* sensor parameters a fit drove to their
                                                 plausibility bound: held at their null */
    long n_replays;
};

double cal_x_of_z(const cal_pspec *q, double z);
double cal_z_of_x(const cal_pspec *q, double x);
/* The declared parameters refitted with every model: count, flat name, machine-file key. */
int cal_n_declared(void);
const char *cal_declared_name(int d);
const char *cal_declared_file_key(int d);
/* What form the final model's residual has (residual_form.c): writes a description into buf
 * ("" if none) and returns the amplitude of the strongest form in noise units. */
double cal_residual_forms(const mdl_cal *cal, char *buf, size_t len);

/* Replay recording i of cal at parameters x of space s into y (rows may be NULL). */
int cal_replay_rec(const mdl_cal *cal, int i, const cal_space *s, const double *x, double *const *y,
                   const cal_qs_inputs *in);
/* Name the measurement that best tells fitted models (sa, xa) and (sb, xb) apart into buf. */
void cal_discriminate(mdl_cal *cal, const cal_space *sa, const double *xa, const cal_space *sb,
                      const double *xb, char *buf, size_t len);

#endif
