/* run_impl.h: the layout of a coupled run (cpl/run.h), shared by run.c (the stepping and the
 * observations), run_summary.c (the channel tables, reductions, JSON and CSV), run_text.c (the
 * text summary) and run_plot.c (the PNG plots). Private to coupling/src/lib. */
#ifndef ELEVSIM_CPL_RUN_IMPL_H
#define ELEVSIM_CPL_RUN_IMPL_H

#include <stddef.h>

#include <cpl/output.h>
#include <cpl/run.h>
#include <dem/dem.h>
#include <dem/io.h>
#include <drive/ctx.h>

#include "bucket_content.h"
#include "err.h"

/* The summary channels, in the order of cpl_run_summary_channels (run_summary.c). */
enum {
    RS_CASE, RS_SIMULATED, RS_WALL, RS_SIM_PER_HOUR, RS_G_SCALE, RS_EXCHANGE_EVERY, RS_DT,
    RS_PARTICLES, RS_DISCHARGED, RS_DISCHARGED_KG, RS_SPILLED_KG, RS_LOOP_TAKEN, RS_LOOP_KG,
    RS_POWER_MEAN, RS_POWER_PEAK, RS_TORQUE_MEAN, RS_TORQUE_PEAK, RS_TORQUE_MATERIAL,
    RS_TENSION_MIN, RS_TENSION_MAX, RS_TRAVEL_MIN, RS_TRAVEL_MAX, RS_SLIP_MIN,
    RS_DEFLECTION_MAX, RS_DEFLECTION_FEED, RS_FEED_HEIGHT, RS_BELT_SPEED, RS_THROUGHPUT,
    RS_KPHI_MEAN, RS_FILL_RES, RS_BOOT_RES, RS_CONTENT, RS_V1, RS_EQ411, RS_PITCH, RS_SETTLE,
    RS_BED_KG, RS_BED_TOP, RS_DIG_DEPTH, RS_BED_SWEPT, RS_FEED_T_H, RS_CAPACITY_T_H,
    RS_BULK_DENSITY, RS_BUCKET_VOLUME, RS_PASSES,
    RS_E_ELECTRIC, RS_E_INSERTED, RS_E_DRUM, RS_E_LEG, RS_E_STORED_DRIVE, RS_E_STORED_PART,
    RS_E_DISS_DRIVE, RS_E_DISS_DEM, RS_E_CARRIED, RS_E_BUCKET, RS_E_LOAD, RS_E_EXCHANGE,
    RS_E_RESIDUAL, RS_E_RELATIVE, RS_E_CORRECTION, RS_E_DRUM_INPUT,
    RS_L_MOTOR, RS_L_GEAR, RS_L_DAMPING, RS_L_SLIP, RS_L_EFFECTS, RS_L_STOP,
    RS_PART_OVERLAP, RS_PART_LABEL, RS_PART_SPHERE, RS_PART_TIME, RS_PART_POINT,
    RS_PAIR_OVERLAP, RS_PAIR_SPHERES, RS_PAIR_TIME, RS_PAIR_POINT, RS_BEHIND_STEPS,
    RS_CONTACT_LOSS, RS_ENERGY_GAIN,
    RS_U_START, RS_U_END, RS_U_PAIR, RS_U_PART, RS_U_MOST_ON, RS_U_MOST_ON_J,
    RS_LOSSES,
    RS_WALL_DEM, RS_WALL_DRIVE, RS_WALL_EXCHANGE, RS_CPU_DEM, RS_CPU_DRIVE, RS_CPU_EXCHANGE,
    RS_CPU_LOOP, RS_WALL_LOOP,
    RS_N
};

/* A bucket weighed at the reference height. */
typedef struct {
    int bucket;
    double t_s, mass_kg;
} run_pass;

struct cpl_run {
    cpl_run_settings s;
    char prefix[2048];
    cpl_sim *sim;
    dem_ctx *d;
    drive_ctx *drv;
    const mdl_elevator_settings *S;
    int nb;
    double H, r, dt;        /* head height, drum radius, DEM step */
    /* observations */
    unsigned char *flag;    /* by id: 1 reached the head, 2 counted as spilled, bit 4 entered a
                               bucket (its entry speed booked) */
    size_t cap;
    double spilled_kg;
    run_pass *pass;
    size_t npass, cappass;
    double *z_prev;         /* per bucket: attachment z at the previous look */
    double *J_prev;         /* per bucket: impulse (force 3, moment 3) at the previous look */
    double v1_mom, v1_mass; /* particles entering an up-leg bucket: sum m (-v_z), sum m */
    double bed_top, bed_depth, bed_swept, bed_kg, r_sweep;
    cpl_bucket_content bc;  /* the content test, V_k (bucket_content.h; no V_k: an open cup) */
    double pitch;           /* t_k [m] */
    /* series */
    double (*ser)[CPL_RUN_SER_N];
    size_t n, capser;
    double bw_prev, t;
    double elastic0_J;      /* contact elastic energy at the start */
    double t_off;           /* DEM clock - run clock (a restart or settling starts it late) */
    dem_io_snap *snap;
    cpl_geom_out *geo;
    double next_snap;
    double *snap_t;         /* DEM times of the snapshots written (a resumed run's geometry) */
    size_t nsnap, capsnap;
    double wall0, wall;
    int64_t step0;
    size_t losses_told;
    /* the summary, after cpl_run_finish */
    int finished;
    size_t n_second_half_passes;
    double val[RS_N][3];
    char label[2][64];      /* deepest part contact, most elastic energy */
    cpl_err err;               /* last failure and handler (err.h) */
};

double cpl_run_wall_s(void);
/* Record the interval tprev .. run->t (run_observe.c): the series row and the observations.
 * CPL_OK or CPL_E_NOMEM. */
int cpl_run_record(cpl_run *run, double tprev);
/* Reduce the series and fill the summary values (run_summary.c). */
void cpl_run_reduce(cpl_run *run);
/* Write the snapshot due at the run's time, if one is (run.c). CPL_OK or CPL_E_IO. */
int cpl_run_checkpoint_due_snapshot(cpl_run *run);
/* Replace the run's state by a packed one (run_checkpoint.c): CPL_E_INPUT, CPL_E_NOMEM. */
int cpl_run_unpack(cpl_run *run, const void *buf, size_t len);
/* Write the PNG plots (run_plot.c): CPL_OK or CPL_E_IO (the message in run->err). */
int cpl_run_plot(cpl_run *run);

#endif
