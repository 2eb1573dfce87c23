/* sim_impl.h (internal): the layout of cpl_sim, shared by sim.c (the loop) and
 * sim_checkpoint.c (its state on disk). */
#ifndef ELEVSIM_CPL_SIM_IMPL_H
#define ELEVSIM_CPL_SIM_IMPL_H

#include <stdint.h>

#include <cpl/sim.h>
#include <dem/ctx.h>
#include <drive/ctx.h>

#include "belt_legs.h"
#include "err.h"

typedef struct {
    double pos[3], vel[3], a, om;
} bucket_state;

struct cpl_sim {
    dem_ctx *dem;
    drive_ctx *drive;
    cpl_settings s;
    int drum_loads_reported_only; /* cpl_sim_set_drum_loads_reported_only */
    double *vert;
    int *tri;
    int nb;
    int *part;       /* DEM part of each bucket */
    int *back;       /* DEM part of the belt box under each bucket (bucket_backing), or -1 */
    double *load;    /* 6 per bucket: mean F and M over the last interval */
    double *acc;     /* 6 per bucket: impulse accumulator */
    double *imp;     /* 6 per bucket: impulse since init */
    double t;
    int initialised;
    double e0_drive, e0_part; /* stored energies at init (or at the last rebase) */
    double e0_diss, e0_removed; /* the DEM's cumulative dissipated / carried-out energy then */
    double bucket_work;       /* sum over steps of -(load . bucket velocity) dt (DEM side) */
    double inserted;          /* energy of particles inserted since init */
    double drum_work;         /* work of the drum parts on the particles */
    double drum_w[2];         /* drum angular velocities over the current interval */
    double drum_acc[2];       /* sum over the interval's steps of the particles' torque about
                                 each drum's axis (world y) */
    cpl_legs *legs;           /* the belt's leg parts (belt_legs.h), or NULL */
    int64_t max_id;           /* largest particle id seen (new ids are larger) */
    size_t n_seen;            /* particle count after the last step */
    double *s0;               /* prescribed mode: initial path coordinate of each bucket */
    double t0;
    bucket_state *bs;        /* per bucket: state at the start of the interval */
    double corr_work;        /* work of the exchange's energy correction (exchange_correct) */
    double ext0;             /* the drive's external_J at init or the last rebase */
    cpl_timing tm;           /* wall times; the CPU times are estimated in get_timing */
    double smp_wall[3], smp_cpu[3]; /* sampled intervals: DEM, drive, exchange */
    cpl_err err;             /* last failure and handler (err.h) */
};

#include "sim_testing.h"

#endif
