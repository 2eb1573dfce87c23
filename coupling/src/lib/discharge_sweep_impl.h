/* discharge_sweep_impl.h: the discharge sweep's object and the helpers its run and its files
 * share (discharge_sweep.c, discharge_sweep_io.c). */
#ifndef ELEVSIM_CPL_DISCHARGE_SWEEP_IMPL_H
#define ELEVSIM_CPL_DISCHARGE_SWEEP_IMPL_H

#include <stdio.h>

#include <cpl/discharge_sweep.h>
#include <cpl/sim.h>
#include <dem/ctx.h>
#include <drive/ctx.h>

struct cpl_dsweep {
    cpl_dsweep_spec spec;
    mdl_table81 table;
    cpl_discharge *ob;              /* the last point's observer (its images) */
    mdl_casing casing;              /* the last point's casing, drum radius and head height */
    double drum_radius_m, head_height_m;
    char msg[1024];
};

/* What one point's run holds open. */
typedef struct {
    mdl_ctx *m;
    mdl_elevator_case *ec;
    const mdl_elevator_settings *S;
    drive_params P;
    dem_ctx *d;
    drive_ctx *drv;
    cpl_sim *sim;
} dsw_run;

/* A file written to path.tmp and renamed to path when complete. */
typedef struct {
    FILE *f;
    char path[4096], tmp[4200];
} dsw_file;

int dsw_fail(cpl_dsweep *sw, int code, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* Open f for `path`; CPL_OK or CPL_E_IO (message in sw). */
int dsw_file_open(cpl_dsweep *sw, dsw_file *f, const char *path);
/* Close and rename: 0, or -1 (the temporary removed). */
int dsw_file_close(dsw_file *f);

/* trace-<g>-<v>.csv with its header; CPL_OK or CPL_E_IO. */
int dsw_trace_open(cpl_dsweep *sw, dsw_file *f, const cpl_dsweep_point *pt);
/* One trace row: the bucket's motion as the drive reports it, the drive's state and the bed's
 * agitation in the bucket's frame (rim_m: the bucket's height). */
void dsw_trace_row(FILE *f, const dem_ctx *d, drive_ctx *drv, const cpl_sim *sim, int k,
                   double rim_m);
/* throw-<g>-<v>.csv from the last observer: 0 or -1 (message in sw). */
int dsw_write_throw(cpl_dsweep *sw, const cpl_dsweep_point *pt);
/* The speed field's CSV and HDF5 from the last observer: the number of files not written. */
int dsw_write_field(cpl_dsweep *sw, const cpl_dsweep_point *pt);

#endif
