/* cpl/discharge_sweep.h: the book's single-bucket discharge test (ch. 8-10) over the speeds of
 * Table 8.1 (mdl/table81.h). One point is one coupled run of a discharge case at a speed of the
 * table under a gravity preset, observed by cpl/discharge.h: start and end angle, mass points,
 * regimes, mass into the chute. Per point it writes into the output directory
 *   throw-<g>-<v>.csv   centre of mass and spread of the thrown spheres at every look;
 *   trace-<g>-<v>.csv   (set trace) the bucket's motion, the drive's state and the bed's
 *                       agitation at every look;
 *   field-<g>-<v>.*     (set field) the speed field (CSV, windows CSV, HDF5 + XDMF);
 * and the sweep's table goes to discharge-sweep.csv and .json (docs/analyses.md). */
#ifndef ELEVSIM_CPL_DISCHARGE_SWEEP_H
#define ELEVSIM_CPL_DISCHARGE_SWEEP_H

#include <cpl/discharge.h>
#include <cpl/status.h>
#include <mdl/elevator.h>
#include <mdl/table81.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { CPL_DSWEEP_MAX_IMAGES = 32 };

/* How each point is run (cpl_dsweep_spec_default fills the defaults of docs/analyses.md). */
typedef struct {
    const char *case_path; /* the discharge case (a parametric bucket) */
    const char *out_dir;   /* where the per-point files go */
    int bucket;            /* the observed bucket */
    int field, trace;      /* 1: write the speed field and head images / the trace */
    int exchange_every;    /* > 0: DEM steps per exchange instead of the case's */
    double observe_every_s; /* the observer's look interval */
    double settle_s;       /* how long a pass waits after 250 deg for thrown particles */
    int n_images;          /* head images at these angles (with field) */
    double image_deg[CPL_DSWEEP_MAX_IMAGES];
    /* called after every look with the point's time and time limit (NULL: not) */
    void (*progress)(void *user, const char *gravity, double v_m_s, double t_s, double tmax_s);
    void *progress_user;
} cpl_dsweep_spec;

void cpl_dsweep_spec_default(cpl_dsweep_spec *s);

/* One point of the sweep. */
typedef struct {
    double f_Hz, v_m_s, g_m_s2; /* converter frequency, belt speed, gravity */
    char gravity[16];           /* the gravity preset's name */
    int book_regime;            /* CPL_REGIME_* the book observed there (Earth; else NONE) */
    cpl_discharge_result r;
    double wall_s, cpu_s, sim_s;
    double drum_radius_m; /* the machine's (0 when read back from a CSV) */
    int ok;               /* 1: the bucket took content over the head */
} cpl_dsweep_point;

typedef struct cpl_dsweep cpl_dsweep;

/* A sweep of spec (copied; the strings are borrowed) with Table 8.1 read from the data
 * directory. CPL_OK, CPL_E_INPUT (the table's file), CPL_E_NOMEM. */
int cpl_dsweep_create(const cpl_dsweep_spec *spec, cpl_dsweep **out);
void cpl_dsweep_free(cpl_dsweep **sw);
const char *cpl_dsweep_errmsg(const cpl_dsweep *sw);
const mdl_table81 *cpl_dsweep_table(const cpl_dsweep *sw);

/* Gravity of a preset name (earth, mars, moon) in m/s^2, NaN for another name. */
double cpl_dsweep_gravity(const char *preset);
/* The belt speed at which the pole distance l_p = g / omega^2 (eq 4.3) reaches the radius
 * r_edge_m of a bucket edge: omega = sqrt(g / r_edge), v = omega r_drum (the boundaries of the
 * pole method as belt speeds). */
double cpl_dsweep_pole_speed(double g_m_s2, double r_edge_m, double r_drum_m);

/* Run the point of Table 8.1 row `row` under gravity preset `gravity` into *pt and write its
 * files. CPL_OK; a positive count of per-point files that could not be written (the message
 * says which; the point is valid); negative on a failed run (pt->ok 0). pt->ok is 0 also when
 * the bucket took no content over the head (CPL_E_INPUT with that message). */
int cpl_dsweep_run(cpl_dsweep *sw, int row, const char *gravity, cpl_dsweep_point *pt);

/* The last point's head images (with field): the observer's images, the casing, the drum
 * radius and head height. Valid until the next run or free; NULL observer before any run. */
const cpl_discharge *cpl_dsweep_last_observer(const cpl_dsweep *sw);
void cpl_dsweep_last_head(const cpl_dsweep *sw, mdl_casing *casing, double *r_m, double *H_m);

/* The sweep's table: CSV (one row per point) and JSON (NaN as null), each atomically. CPL_OK
 * or CPL_E_IO naming the path. */
int cpl_dsweep_write_csv(cpl_dsweep *sw, const char *path, const cpl_dsweep_point *p, int n);
int cpl_dsweep_write_json(cpl_dsweep *sw, const char *path, const cpl_dsweep_point *p, int n);
/* The points of a CSV written by cpl_dsweep_write_csv (the columns the plots need), malloc'ed
 * into *p (caller frees; at most 64). CPL_OK, CPL_E_IO, CPL_E_INPUT (a column missing). */
int cpl_dsweep_read_csv(cpl_dsweep *sw, const char *path, cpl_dsweep_point **p, int *n);

#ifdef __cplusplus
}
#endif
#endif
