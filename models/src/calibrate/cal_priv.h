/* cal_priv.h: the layout of mdl_cal, shared by calibrate.c, discriminate.c and report.c. */
#ifndef ELEVSIM_MDL_CAL_PRIV_H
#define ELEVSIM_MDL_CAL_PRIV_H

#include <mdl/machine.h>

#include "cal_impl.h"

/* One fitted parameter: a declared one (eff < 0, key = index in the declared table) or an
 * effect's (eff = type index, key = parameter index). The fit works in scaled units
 * z = (x - null) / scale, so that z = 0 is the declared model and z ~ 1 a typical size. */
typedef struct {
    int eff, key;
    double null, scale;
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
    size_t N;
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
    long n_replays;
};

/* Replay recording i of cal at parameters x of space s into y (rows may be NULL). */
int cal_replay_rec(const mdl_cal *cal, int i, const cal_space *s, const double *x, double *const *y,
                   const cal_qs_inputs *in);
/* Name the measurement that best tells fitted models (sa, xa) and (sb, xb) apart into buf. */
void cal_discriminate(mdl_cal *cal, const cal_space *sa, const double *xa, const cal_space *sb,
                      const double *xb, char *buf, size_t len);

#endif
