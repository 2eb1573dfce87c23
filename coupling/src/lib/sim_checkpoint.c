/* Checkpoint and resume of the coupled run (cpl/checkpoint.h). The file is the DEM's restart
 * with a group /coupled:
 *   attributes  layout, time_s and the coupling's counters (table `scal` below), max_id,
 *               n_exchanges, n_dem_steps, and the case's fingerprint (`fp`: bucket count,
 *               exchange interval, prescribed speed, buckets in the DEM, drum parts, belt legs)
 *   datasets    drive_state (drive/state.h), load and impulse (6 per bucket), s0 (per bucket,
 *               prescribed runs), dem_diag (the DEM diagnostics' record, dem/diag.h), user
 *               (the caller's bytes; absent when it gave none). */
#include <cpl/checkpoint.h>

#include "atomic_file.h"
#include "sim_impl.h"

#include <hdf5.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>
#include <dem/diag.h>
#include <dem/io.h>
#include <drive/state.h>

enum { LAYOUT = 1 };

#define ck_fail(sim, code, ...) CPL_FAIL(&(sim)->err, (code), __VA_ARGS__)

/* The coupling's own doubles that carry over an exchange boundary. */
typedef struct {
    const char *name;
    double *v;
} scal;

static int scalars(cpl_sim *s, scal *o, double *legs_work)
{
    const scal t[] = {{"time_s", &s->t}, {"t0_s", &s->t0}, {"e0_drive_J", &s->e0_drive},
                      {"e0_particles_J", &s->e0_part}, {"e0_dissipated_J", &s->e0_diss},
                      {"e0_removed_J", &s->e0_removed}, {"bucket_work_J", &s->bucket_work},
                      {"inserted_J", &s->inserted}, {"drum_work_J", &s->drum_work},
                      {"correction_work_J", &s->corr_work}, {"external0_J", &s->ext0},
                      {"leg_work_J", legs_work}};
    memcpy(o, t, sizeof t);
    return (int)(sizeof t / sizeof t[0]);
}

/* The case's fingerprint: what must match for the state to mean the same thing. */
static int fingerprint(const cpl_sim *s, double fp[6], const char **names)
{
    static const char *const nm[6] = {"n_buckets", "exchange_every", "prescribed_speed_m_s",
                                      "buckets_in_dem", "drum_parts", "belt_legs"};
    const double v[6] = {s->nb, s->s.exchange_every, s->s.prescribed_speed_m_s,
                         s->s.buckets_in_dem, (s->s.drum_part[0] >= 0) + (s->s.drum_part[1] >= 0),
                         s->legs != NULL};
    memcpy(fp, v, sizeof v);
    if (names) memcpy(names, nm, sizeof nm);
    return 6;
}

static int attr_w(hid_t g, const char *name, hid_t type, const void *v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(g, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    int e = a < 0 || H5Awrite(a, type, v) < 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return e;
}

static int attr_r(hid_t g, const char *name, hid_t type, void *v)
{
    if (H5Aexists(g, name) <= 0) return 1;
    hid_t a = H5Aopen(g, name, H5P_DEFAULT);
    int e = a < 0 || H5Aread(a, type, v) < 0;
    if (a >= 0) H5Aclose(a);
    return e;
}

static int ds_w(hid_t g, const char *name, hid_t type, hsize_t n, const void *v)
{
    hid_t sp = H5Screate_simple(1, &n, NULL);
    hid_t d = H5Dcreate2(g, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int e = d < 0 || (n > 0 && H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) < 0);
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    return e;
}

/* Read a 1-d dataset into a malloc'd buffer of elem-byte elements; *n its length. */
static int ds_r(hid_t g, const char *name, hid_t type, size_t elem, void **v, size_t *n)
{
    *v = NULL, *n = 0;
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return 1;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    hid_t sp = d < 0 ? -1 : H5Dget_space(d);
    hsize_t len = 0;
    int e = sp < 0 || H5Sget_simple_extent_ndims(sp) != 1 || H5Sget_simple_extent_dims(sp, &len, NULL) < 0;
    if (!e) {
        *v = malloc(len ? len * elem : 1);
        e = !*v || (len > 0 && H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, *v) < 0);
        *n = (size_t)len;
    }
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    if (e) free(*v), *v = NULL;
    return e;
}

static int write_group(cpl_sim *sim, hid_t f, const void *user, size_t user_n)
{
    hid_t g = H5Gcreate2(f, "coupled", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return 1;
    const int layout = LAYOUT;
    double lw = cpl_legs_work(sim->legs), fp[6];
    const char *fpn[6];
    scal sc[16];
    const int ns = scalars(sim, sc, &lw), nf = fingerprint(sim, fp, fpn);
    const int64_t cnt[3] = {sim->max_id, sim->tm.n_exchanges, sim->tm.n_dem_steps};
    int e = attr_w(g, "layout", H5T_NATIVE_INT, &layout);
    for (int i = 0; i < ns && !e; i++) e = attr_w(g, sc[i].name, H5T_NATIVE_DOUBLE, sc[i].v);
    for (int i = 0; i < nf && !e; i++) e = attr_w(g, fpn[i], H5T_NATIVE_DOUBLE, &fp[i]);
    e = e || attr_w(g, "max_id", H5T_NATIVE_INT64, &cnt[0]) ||
        attr_w(g, "n_exchanges", H5T_NATIVE_INT64, &cnt[1]) ||
        attr_w(g, "n_dem_steps", H5T_NATIVE_INT64, &cnt[2]);
    size_t nd = 0, ndg = 0;
    double *dsv = NULL;
    void *dg = NULL;
    if (!e) e = dem_diag_pack(sim->dem, &dg, &ndg) != DEM_OK;
    e = e || ds_w(g, "dem_diag", H5T_NATIVE_UCHAR, ndg, dg);
    free(dg);
    if (!e && sim->s.prescribed_speed_m_s <= 0) {
        e = drive_state_size(sim->drive, &nd) || !(dsv = malloc(nd * sizeof *dsv)) ||
            drive_state_get(sim->drive, dsv, nd);
    }
    const hsize_t n6 = 6 * (hsize_t)sim->nb;
    e = e || ds_w(g, "drive_state", H5T_NATIVE_DOUBLE, nd, dsv) ||
        ds_w(g, "load", H5T_NATIVE_DOUBLE, n6, sim->load) ||
        ds_w(g, "impulse", H5T_NATIVE_DOUBLE, n6, sim->imp) ||
        ds_w(g, "s0", H5T_NATIVE_DOUBLE, (hsize_t)sim->nb, sim->s0) ||
        (user && ds_w(g, "user", H5T_NATIVE_UCHAR, user_n, user));
    free(dsv);
    H5Gclose(g);
    return e;
}

int cpl_sim_checkpoint_write(cpl_sim *sim, const char *path, const void *user, size_t user_n)
{
    if (!sim->initialised) return ck_fail(sim, CPL_E_INPUT, "checkpoint before cpl_sim_init");
    const size_t L = strlen(path);
    char *part = malloc(L + 6);
    if (!part) return ck_fail(sim, CPL_E_NOMEM, "out of memory");
    snprintf(part, L + 6, "%s.part", path);
    int rc = CPL_OK;
    if (dem_io_restart_write(sim->dem, part)) {
        rc = ck_fail(sim, CPL_E_IO, "checkpoint %s: %s", path, dem_ctx_errmsg(sim->dem));
    } else {
        hid_t f = H5Fopen(part, H5F_ACC_RDWR, H5P_DEFAULT);
        int e = f < 0 || write_group(sim, f, user, user_n);
        if (f >= 0 && H5Fclose(f) < 0) e = 1;
        if (e) rc = ck_fail(sim, CPL_E_IO, "checkpoint %s: cannot write the coupled state", part);
        else if (atomic_file_commit(part, path, NULL, 0))
            rc = ck_fail(sim, CPL_E_IO, "checkpoint: cannot rename %s onto %s", part, path);
    }
    if (rc) remove(part);
    free(part);
    /* the run goes on as a resumed one would: the drive's history restarts here */
    if (!rc && sim->s.prescribed_speed_m_s <= 0 && drive_restart_history(sim->drive))
        rc = ck_fail(sim, CPL_E_INTERNAL, "drive: %s", drive_ctx_errmsg(sim->drive));
    return rc;
}

/* Open path's /coupled group; g < 0 and a message in err when it is not a coupled checkpoint. */
static int open_coupled(const char *path, hid_t *f, hid_t *g, char *err, size_t n)
{
    *g = -1;
    H5E_BEGIN_TRY { *f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT); } H5E_END_TRY;
    if (*f < 0) return snprintf(err, n, "%s: cannot open as HDF5 (missing, truncated or not a checkpoint)", path), CPL_E_IO;
    int layout = 0;
    if (H5Lexists(*f, "coupled", H5P_DEFAULT) <= 0 || (*g = H5Gopen2(*f, "coupled", H5P_DEFAULT)) < 0 ||
        attr_r(*g, "layout", H5T_NATIVE_INT, &layout) || layout != LAYOUT) {
        snprintf(err, n, "%s: not a coupled checkpoint of this build (group /coupled, layout %d; "
                 "this build reads %d; a DEM restart alone is read by --restart)", path, layout, LAYOUT);
        if (*g >= 0) H5Gclose(*g);
        H5Fclose(*f);
        return CPL_E_INPUT;
    }
    return CPL_OK;
}

int cpl_checkpoint_time(const char *path, double *t_s, char *err, size_t err_n)
{
    hid_t f, g;
    int rc = open_coupled(path, &f, &g, err, err_n);
    if (rc) return rc;
    if (attr_r(g, "time_s", H5T_NATIVE_DOUBLE, t_s)) {
        snprintf(err, err_n, "%s: /coupled has no time_s", path);
        rc = CPL_E_INPUT;
    }
    H5Gclose(g);
    H5Fclose(f);
    return rc;
}

static int check_fingerprint(cpl_sim *sim, hid_t g, const char *path)
{
    double fp[6], got;
    const char *fpn[6];
    const int nf = fingerprint(sim, fp, fpn);
    for (int i = 0; i < nf; i++) {
        if (attr_r(g, fpn[i], H5T_NATIVE_DOUBLE, &got))
            return ck_fail(sim, CPL_E_INPUT, "%s: /coupled has no %s", path, fpn[i]);
        if (got != fp[i])
            return ck_fail(sim, CPL_E_INPUT, "%s: %s = %g in the checkpoint, %g in this case "
                           "(resume with the case and options the run was started with)",
                           path, fpn[i], got, fp[i]);
    }
    return CPL_OK;
}

/* The per-bucket arrays and the drive's state. */
static int read_arrays(cpl_sim *sim, hid_t g, const char *path)
{
    const char *nm[3] = {"load", "impulse", "s0"};
    double *dst[3] = {sim->load, sim->imp, sim->s0};
    const size_t want[3] = {6 * (size_t)sim->nb, 6 * (size_t)sim->nb, (size_t)sim->nb};
    for (int i = 0; i < 3; i++) {
        void *v;
        size_t n;
        if (ds_r(g, nm[i], H5T_NATIVE_DOUBLE, sizeof(double), &v, &n) || n != want[i]) {
            free(v);
            return ck_fail(sim, CPL_E_INPUT, "%s: /coupled/%s: %zu values, expected %zu", path, nm[i], n, want[i]);
        }
        if (n) memcpy(dst[i], v, n * sizeof(double));
        free(v);
    }
    if (sim->s.prescribed_speed_m_s > 0) return CPL_OK;
    void *v;
    size_t n;
    if (ds_r(g, "drive_state", H5T_NATIVE_DOUBLE, sizeof(double), &v, &n))
        return ck_fail(sim, CPL_E_INPUT, "%s: /coupled/drive_state missing", path);
    int rc = drive_state_set(sim->drive, v, n);
    free(v);
    if (rc) return ck_fail(sim, CPL_E_INPUT, "%s: %s", path, drive_ctx_errmsg(sim->drive));
    return CPL_OK;
}

static int read_group(cpl_sim *sim, hid_t g, const char *path, void **user, size_t *user_n)
{
    int rc = check_fingerprint(sim, g, path);
    if (rc) return rc;
    double lw = 0;
    scal sc[16];
    const int ns = scalars(sim, sc, &lw);
    for (int i = 0; i < ns; i++)
        if (attr_r(g, sc[i].name, H5T_NATIVE_DOUBLE, sc[i].v))
            return ck_fail(sim, CPL_E_INPUT, "%s: /coupled has no %s", path, sc[i].name);
    cpl_legs_set_work(sim->legs, lw);
    int64_t cnt[3];
    if (attr_r(g, "max_id", H5T_NATIVE_INT64, &cnt[0]) ||
        attr_r(g, "n_exchanges", H5T_NATIVE_INT64, &cnt[1]) ||
        attr_r(g, "n_dem_steps", H5T_NATIVE_INT64, &cnt[2]))
        return ck_fail(sim, CPL_E_INPUT, "%s: /coupled lacks its counters", path);
    sim->max_id = cnt[0], sim->tm.n_exchanges = (long)cnt[1], sim->tm.n_dem_steps = (long)cnt[2];
    rc = read_arrays(sim, g, path);
    if (rc || !user) return rc;
    if (ds_r(g, "user", H5T_NATIVE_UCHAR, 1, user, user_n)) *user = NULL, *user_n = 0;
    return CPL_OK;
}

int cpl_sim_checkpoint_read(cpl_sim *sim, const char *path, void **user, size_t *user_n)
{
    if (user) *user = NULL, *user_n = 0;
    if (!sim->initialised) return ck_fail(sim, CPL_E_INPUT, "checkpoint read before cpl_sim_init");
    hid_t f, g;
    char err[sizeof sim->err.msg];
    int rc = open_coupled(path, &f, &g, err, sizeof err);
    if (rc) return ck_fail(sim, rc, "%s", err);
    rc = read_group(sim, g, path, user, user_n);
    void *dg = NULL;
    size_t ndg = 0;
    if (!rc && ds_r(g, "dem_diag", H5T_NATIVE_UCHAR, 1, &dg, &ndg))
        rc = ck_fail(sim, CPL_E_INPUT, "%s: /coupled/dem_diag missing", path);
    H5Gclose(g);
    H5Fclose(f);
    if (!rc && dem_io_restart_read(sim->dem, path))
        rc = ck_fail(sim, CPL_E_INPUT, "%s", dem_ctx_errmsg(sim->dem));
    /* the diagnostics' record after the particles (its table is sized by their ids) */
    if (!rc && dem_diag_unpack(sim->dem, dg, ndg))
        rc = ck_fail(sim, CPL_E_INPUT, "%s: %s", path, dem_ctx_errmsg(sim->dem));
    free(dg);
    if (!rc && drive_get_time(sim->drive) != sim->t && sim->s.prescribed_speed_m_s <= 0)
        rc = ck_fail(sim, CPL_E_INPUT, "%s: drive time %.17g s, coupled time %.17g s", path,
                     drive_get_time(sim->drive), sim->t);
    sim->n_seen = dem_particle_count(sim->dem);
    if (rc && user) free(*user), *user = NULL, *user_n = 0;
    return rc;
}
