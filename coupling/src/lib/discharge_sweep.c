/* The single-bucket discharge sweep: one coupled run per speed of Table 8.1 and gravity preset
 * (cpl/discharge_sweep.h; book ch. 8-10). */
#include <cpl/discharge_sweep.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cpl/case.h>
#include <cpl/sim.h>
#include <dem/dem.h>
#include <dem/particle.h>
#include <drive/ctx.h>

#include "discharge_sweep_impl.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

_Static_assert((int)CPL_REGIME_GRAVITY == (int)MDL_REGIME_GRAVITY &&
                   (int)CPL_REGIME_MIXED == (int)MDL_REGIME_MIXED &&
                   (int)CPL_REGIME_CENTRIFUGAL == (int)MDL_REGIME_CENTRIFUGAL,
               "the book's regimes of Table 8.1 are numbered as the observer's");

int dsw_fail(cpl_dsweep *sw, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sw->msg, sizeof sw->msg, fmt, ap);
    va_end(ap);
    return code;
}

void cpl_dsweep_spec_default(cpl_dsweep_spec *s)
{
    *s = (cpl_dsweep_spec){.case_path = "examples/validation-discharge.yaml",
                           .out_dir = "out/discharge", .bucket = 12, .observe_every_s = 1e-3,
                           .settle_s = 0.5, .n_images = 4, .image_deg = {60, 90, 120, 150}};
}

int cpl_dsweep_create(const cpl_dsweep_spec *spec, cpl_dsweep **out)
{
    *out = NULL;
    cpl_dsweep *sw = calloc(1, sizeof *sw);
    if (!sw) return CPL_E_NOMEM;
    sw->spec = *spec;
    mdl_ctx *m = NULL;
    if (mdl_ctx_create(&m)) return free(sw), CPL_E_NOMEM;
    int rc = CPL_OK;
    if (mdl_table81_load(m, NULL, &sw->table))
        rc = dsw_fail(sw, CPL_E_INPUT, "%s", mdl_ctx_errmsg(m));
    mdl_ctx_free(&m);
    *out = sw;
    return rc;
}

void cpl_dsweep_free(cpl_dsweep **sw)
{
    if (!sw || !*sw) return;
    cpl_discharge_free(&(*sw)->ob);
    free(*sw);
    *sw = NULL;
}

const char *cpl_dsweep_errmsg(const cpl_dsweep *sw) { return sw ? sw->msg : ""; }
const mdl_table81 *cpl_dsweep_table(const cpl_dsweep *sw) { return &sw->table; }
const cpl_discharge *cpl_dsweep_last_observer(const cpl_dsweep *sw) { return sw->ob; }

void cpl_dsweep_last_head(const cpl_dsweep *sw, mdl_casing *casing, double *r_m, double *H_m)
{
    *casing = sw->casing, *r_m = sw->drum_radius_m, *H_m = sw->head_height_m;
}

double cpl_dsweep_gravity(const char *name)
{
    return !strcmp(name, "earth") ? DEM_GRAVITY_EARTH_M_S2 : !strcmp(name, "mars")
           ? DEM_GRAVITY_MARS_M_S2 : !strcmp(name, "moon") ? DEM_GRAVITY_MOON_M_S2 : NAN;
}

double cpl_dsweep_pole_speed(double g, double r_edge, double r_drum)
{
    return r_drum * sqrt(g / r_edge);
}

/* The case, its drive train under the point's gravity (the belt, buckets and take-up feel it
 * too) and the coupled sim with the bucket riding on the drive's belt. */
static int open_run(cpl_dsweep *sw, const cpl_dsweep_point *pt, dsw_run *u)
{
    const cpl_dsweep_spec *sp = &sw->spec;
    if (mdl_ctx_create(&u->m)) return dsw_fail(sw, CPL_E_NOMEM, "out of memory");
    if (mdl_elevator_case_open(u->m, sp->case_path, &u->ec))
        return dsw_fail(sw, CPL_E_INPUT, "%s", mdl_ctx_errmsg(u->m));
    u->S = mdl_elevator_case_get_settings(u->ec);
    u->P = *mdl_elevator_case_get_machine(u->ec);
    u->P.gravity_m_s2 = pt->g_m_s2;
    u->d = mdl_elevator_case_get_dem(u->ec);
    if (!u->S->parametric_bucket)
        return dsw_fail(sw, CPL_E_INPUT, "%s: needs the parametric bucket", sp->case_path);
    if (dem_ctx_set_gravity_preset(u->d, pt->gravity))
        return dsw_fail(sw, CPL_E_INPUT, "%s", dem_ctx_errmsg(u->d));
    /* the case's drive train (its buckets tilt with the belt's chord over their back plate),
     * the converter at the point's frequency, the belt at its speed */
    if (mdl_elevator_drive_create(u->m, u->S, &u->P, pt->f_Hz, pt->v_m_s, &u->drv))
        return dsw_fail(sw, CPL_E_INPUT, "%s", mdl_ctx_errmsg(u->m));
    cpl_settings cs = cpl_case_settings(u->S);
    cs.prescribed_speed_m_s = 0; /* the bucket rides on the belt of the drive */
    if (sp->exchange_every > 0) cs.exchange_every = sp->exchange_every;
    int rc = cpl_sim_create(u->d, u->drv, &cs, &u->sim);
    if (!u->sim) u->drv = NULL; /* freed by cpl_sim_create, as on every failure of it */
    if (!rc) rc = cpl_sim_init(u->sim);
    if (rc) return dsw_fail(sw, CPL_E_INPUT, "%s", cpl_sim_errmsg(u->sim));
    return CPL_OK;
}

/* The fill rides with the belt from the start (the case inserts it at one speed). */
static int start_fill(dem_ctx *d, double v)
{
    dem_particle_view pv;
    dem_particle_get_view(d, &pv);
    const size_t n = pv.n;
    int64_t *ids = malloc((n + 1) * sizeof *ids);
    if (!ids) return CPL_E_NOMEM;
    for (size_t i = 0; i < n; i++) ids[i] = pv.id[i];
    const double vz[3] = {0, 0, v}, w0[3] = {0, 0, 0};
    for (size_t i = 0; i < n; i++) dem_particle_set_velocity(d, ids[i], vz, w0);
    free(ids);
    return CPL_OK;
}

/* The observer of the point's bucket from -5 to 250 deg, with the speed field and images when
 * asked. */
static int open_observer(cpl_dsweep *sw, const cpl_dsweep_point *pt, dsw_run *u)
{
    const cpl_dsweep_spec *sp = &sw->spec;
    cpl_discharge_geom g;
    cpl_discharge_free(&sw->ob);
    int rc = start_fill(u->d, pt->v_m_s);
    if (rc) return dsw_fail(sw, rc, "out of memory");
    rc = cpl_discharge_geom_default(&u->S->bucket, &u->S->casing_dims, u->P.drum_radius_m,
                                    u->P.head_height_m, pt->g_m_s2, &g) ||
         cpl_discharge_create(&g, &sw->ob) || cpl_discharge_set_buckets(sw->ob, 1, &sp->bucket) ||
         cpl_discharge_set_angles(sw->ob, -5, 250, sp->settle_s);
    if (!rc && sp->field) {
        cpl_discharge_field_spec fs = cpl_discharge_field_default(u->P.drum_radius_m,
                                                                  u->P.head_height_m);
        fs.bucket = sp->bucket;
        rc = cpl_discharge_set_field(sw->ob, &fs) ||
             cpl_discharge_set_image_angles(sw->ob, sp->n_images, sp->image_deg);
    }
    if (rc) return dsw_fail(sw, CPL_E_INPUT, "observer: %s", cpl_discharge_errmsg(sw->ob));
    sw->casing = u->S->casing_dims;
    sw->drum_radius_m = u->P.drum_radius_m, sw->head_height_m = u->P.head_height_m;
    return CPL_OK;
}

/* The time limit: the bucket's path from its start to 250 deg past the wrap entry, + 1 s. */
static double time_limit(const cpl_dsweep *sw, const dsw_run *u, double v)
{
    double p[3];
    drive_get_bucket_pose(u->drv, sw->spec.bucket, p, NULL, NULL, NULL);
    const double s0 = cpl_path_locate(u->P.drum_radius_m, u->P.head_height_m, p);
    const double s1 = u->P.head_height_m + u->P.drum_radius_m * 250 * M_PI / 180;
    return (s1 - s0) / v + sw->spec.settle_s + 1.0;
}

/* Advance and observe until the observer is done or the time limit passes, writing the
 * trace's rows when asked. */
static int advance(cpl_dsweep *sw, const cpl_dsweep_point *pt, dsw_run *u, int *bad_files)
{
    const cpl_dsweep_spec *sp = &sw->spec;
    const double tmax = time_limit(sw, u, pt->v_m_s);
    dsw_file tr = {0};
    if (sp->trace && dsw_trace_open(sw, &tr, pt)) (*bad_files)++;
    int rc = CPL_OK;
    for (;;) {
        if (tr.f) dsw_trace_row(tr.f, u->d, u->drv, u->sim, sp->bucket, u->S->bucket.height_m);
        const double t = cpl_sim_get_time(u->sim) + sp->observe_every_s;
        if (cpl_sim_advance_to(u->sim, t)) {
            rc = dsw_fail(sw, CPL_E_NOCONV, "t = %g s: %s", t, cpl_sim_errmsg(u->sim));
            break;
        }
        if (cpl_discharge_observe(sw->ob, u->sim)) {
            rc = dsw_fail(sw, CPL_E_INPUT, "%s", cpl_discharge_errmsg(sw->ob));
            break;
        }
        if (cpl_discharge_done(sw->ob) || cpl_sim_get_time(u->sim) > tmax) break;
        if (sp->progress)
            sp->progress(sp->progress_user, pt->gravity, pt->v_m_s, cpl_sim_get_time(u->sim),
                         tmax);
    }
    if (tr.f && dsw_file_close(&tr)) {
        if (!rc) dsw_fail(sw, CPL_OK, "%s: write failed", tr.path);
        (*bad_files)++;
    }
    return rc;
}

static void close_run(dsw_run *u)
{
    if (u->sim) cpl_sim_free(&u->sim); /* and the drive it owns */
    else drive_ctx_free(&u->drv);
    mdl_elevator_case_close(&u->ec);
    mdl_ctx_free(&u->m);
}

/* The point's files after a run that took content over the head. */
static int write_point_files(cpl_dsweep *sw, const cpl_dsweep_point *pt)
{
    int bad = 0;
    if (dsw_write_throw(sw, pt)) bad++;
    if (sw->spec.field) bad += dsw_write_field(sw, pt);
    return bad;
}

int cpl_dsweep_run(cpl_dsweep *sw, int row, const char *gravity, cpl_dsweep_point *pt)
{
    const mdl_table81_row *tr = &sw->table.row[row];
    memset(pt, 0, sizeof *pt);
    pt->f_Hz = tr->frequency_Hz, pt->v_m_s = tr->belt_speed_m_s;
    snprintf(pt->gravity, sizeof pt->gravity, "%s", gravity);
    pt->g_m_s2 = cpl_dsweep_gravity(gravity);
    pt->book_regime = pt->g_m_s2 == DEM_GRAVITY_EARTH_M_S2 ? tr->regime : CPL_REGIME_NONE;
    sw->msg[0] = 0;
    const clock_t c0 = clock();
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    dsw_run u = {0};
    int bad_files = 0, rc = open_run(sw, pt, &u);
    if (!rc) rc = open_observer(sw, pt, &u);
    if (!rc) rc = advance(sw, pt, &u, &bad_files);
    pt->ok = !rc && cpl_discharge_count(sw->ob) > 0 &&
             !cpl_discharge_get_result(sw->ob, 0, &pt->r) && pt->r.mass_kg > 0;
    if (!rc && !pt->ok)
        rc = dsw_fail(sw, CPL_E_INPUT, "%.2f m/s: bucket %d took no content over the head",
                      pt->v_m_s, sw->spec.bucket);
    if (pt->ok) bad_files += write_point_files(sw, pt);
    pt->sim_s = u.sim ? cpl_sim_get_time(u.sim) : 0;
    pt->drum_radius_m = u.P.drum_radius_m;
    close_run(&u);
    clock_gettime(CLOCK_MONOTONIC, &w1);
    pt->wall_s = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    pt->cpu_s = (double)(clock() - c0) / CLOCKS_PER_SEC;
    return rc ? rc : bad_files;
}
