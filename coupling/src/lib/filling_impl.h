/* filling_impl.h: the layout of the filling observer (cpl/filling.h), shared by filling.c, its
 * writer filling_io.c and its plots filling_plot.c. Private to coupling/src/lib. */
#ifndef ELEVSIM_CPL_FILLING_IMPL_H
#define ELEVSIM_CPL_FILLING_IMPL_H

#include <stddef.h>

#include <cpl/filling.h>
#include <dem/ctx.h>
#include <mdl/bucket_volume.h>
#include <mdl/ctx.h>

#include "bucket_content.h"
#include "err.h"

typedef struct {
    double J[3];     /* impulse at the last observation */
    double p[3];     /* attachment point at the last observation */
    double s;        /* nominal path coordinate there */
    int in_zone;
    int open;        /* a pass is being accumulated */
    cpl_filling_pass cur;
    double A;        /* work since create */
    double *F, *S, *W; /* series per window: force, path coordinate, work since create */
    unsigned char *Z;  /* in the zone at the window's end */
} bucket_obs;

struct cpl_filling {
    cpl_filling_settings s;
    cpl_bucket_content bc;  /* the content test, V_k and brim (bucket_content.h) */
    double r, H, L;         /* drum radius, head height, loop length of the nominal path */
    double pitch;
    int nb;
    int *part;
    bucket_obs *b;
    double t;               /* last observation */
    double t_first;
    dem_ctx *dem;           /* the sim's (borrowed) */
    /* series: nobs windows, their end times (the buckets hold the rest) */
    size_t nobs, capobs;
    double *ts;
    double v_sum;           /* sum of |dp| / dt over windows and buckets, for the mean speed */
    size_t v_n;
    cpl_filling_pass *pass;
    size_t npass, cappass;
    unsigned char *flag;    /* by particle id: seen beyond the discharge plane */
    size_t capflag;
    double delivered;
    double *dlv_t, *dlv_m;  /* delivered mass (cumulative) at each observation */
    double *pw, *tq, *bed;  /* at each observation: electric power [W], head-shaft torque
                               [N m], the boot bed (particles below the boot axis) [kg] */
    long lost_seen;         /* circulation: the DEM's removed count at the last look */
    long owed, returned;
    double returned_kg, return_mass;
    unsigned long long rng; /* xorshift64* state for the re-entry points */
    cpl_err err;               /* last failure and handler (err.h) */
};

/* Every series (times, delivered mass, each bucket's force, path, work, zone flag) with room
 * for cap windows (filling.c; the observer and the checkpoint's unpack). CPL_OK or
 * CPL_E_NOMEM (the series that grew keep their contents). */
int cpl_filling_reserve(cpl_filling *f, size_t cap);

#endif
