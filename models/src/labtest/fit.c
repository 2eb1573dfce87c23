/* Material calibration on measured lab values (`elevsim calibrate-material`).
 *
 * What is fitted, and how (docs/material-calibration.md):
 *   - per wall material w, the particle-w pair:
 *       e      from the drop test's bounce height (virtual drop at the measured H),
 *       mu_s   from the sliding angle (virtual tilting plane, plate of glued spheres),
 *       mu_r   from the rolling angle (virtual tilting plane, loose spheres, type A).
 *     Each virtual test depends on its own parameter alone: a normal impact has no tangential
 *     motion (mu_s, mu_r do not enter), a glued plate cannot roll (mu_r, e do not enter: the
 *     tilt is quasi-static), and the rolling threshold of type A is tan a = mu_r whenever
 *     mu_s > mu_r (no slip). The Jacobian is diagonal, so the least-squares problem splits into
 *     one 1-D root per parameter, virtual(p) = measured, solved by Brent's method
 *     (gsl_root_fsolver_brent) on a bracket around the naive reading p0 (e0 = sqrt(h/H),
 *     mu0 = tan(angle)). With one measurement per parameter the fit has no degrees of freedom
 *     left: the residual is zero to the root's tolerance and the parameter's standard
 *     deviation is the measurement's through the local slope, sd_p = sd_meas / |d virt / dp|,
 *     with the slope the secant over the first bracket (5 % wide: wider than the tilt test's
 *     resolution, narrow enough to be local).
 *   - the particle's shear modulus G, if asked, from the drop test's contact time (Hertz:
 *     t_c ~ E*^(-2/5)), together with that wall's e (the contact time depends on e, the bounce
 *     on G through the step): a 2 x 2 Gauss-Newton (fit_drop_G); none of the other tests sees G.
 *   - the particle-particle mu_s and mu_r from the angle of repose and the bulk density
 *     together: both depend on both, so this is a 2 x 2 weighted nonlinear least-squares
 *     problem, solved by Levenberg-Marquardt (gsl_multifit_nlinear_trust, forward-difference
 *     Jacobian with a 15 % step: a pile of ~1000 spheres reads its angle to 1-2 deg, and a
 *     smaller step would difference that noise); the covariance is (J^T W J)^-1
 *     (gsl_multifit_nlinear_covar), i.e. the sd from the measurements' uncertainty only --
 *     the virtual pile's own scatter is not in it (docs).
 * The fit is for DEM runs at the file's dt_fraction: the virtual tests run at that step, so a
 * discretisation error of the contact (the drop test restitutes ~1 % above e at 0.25 T_R) is
 * calibrated out instead of being carried into the machine runs.
 *
 * Measured means and their uncertainty: n readings x_i with a per-reading uncertainty u give
 * the mean and sd = sqrt(u^2 + s^2) / sqrt(n), s the readings' sample standard deviation. */
#include <mdl/labtest.h>

#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_vector.h>

#include <dem/dem.h>
#include <mdl/cfg.h>

#include "labtest_impl.h"

#ifndef ELEVSIM_MODELS_DIR
#define ELEVSIM_MODELS_DIR "models/data"
#endif

#define LF_TAG "lab-values-1"
#define LF_MAX_WALLS 8
#define LF_MAX_READ 64
#define LF_MAX_PAR 40
#define DEG (M_PI / 180.0)

typedef struct {
    int has;
    double mean, sd;     /* of the readings */
    int n;
    int line;
} lf_meas;

typedef struct {
    char name[64];
    char poisson_src[8];
    dem_material mat;
    int density_certain; /* -1 unknown */
    dem_pair pair;       /* particle-wall: initial (file) then fitted */
    char rolling[16], damping[16];
    int pair_in_file;
    double H;            /* drop height */
    lf_meas bounce, contact, slide, roll;
    int is_particle;     /* the wall is the particle material itself */
} lf_wall;

struct mdl_labfit {
    char file[512];
    char pname[64];
    dem_material particle;
    int p_density_certain;
    double radius_m, dt_fraction;
    lf_wall walls[LF_MAX_WALLS];
    int n_walls;
    dem_pair pp;
    char pp_rolling[16], pp_damping[16];
    int pp_in_file;
    lf_meas repose, bulk;
    long pour_n;         /* spheres per pouring test */
    int fit_e, fit_mus, fit_mur, fit_G, fit_given;
    mdl_labfit_param par[LF_MAX_PAR];
    char par_a[LF_MAX_PAR][64], par_b[LF_MAX_PAR][64];
    size_t np;
    int fitted;
    void (*progress)(const char *, void *);
    void *user;
};

/* ---- reading ---- */

static int where_fail(mdl_ctx *m, const mdl_node *n, const char *fallback, int code,
                      const char *fmt, ...) __attribute__((format(printf, 5, 6)));
static int where_fail(mdl_ctx *m, const mdl_node *n, const char *fallback, int code,
                      const char *fmt, ...)
{
    char where[600], msg[600];
    if (n) mdl_node_where(n, where, sizeof where);
    else snprintf(where, sizeof where, "%s", fallback);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return MDL_FAIL(m, code, "%s: %s", where, msg);
}

/* readings: a list `key` of numbers (or one number) in [lo, hi], and a per-reading
 * uncertainty `ukey` (> 0, required) */
static int read_meas(mdl_ctx *m, mdl_node *map, const char *key, const char *ukey, double lo,
                     double hi, double scale, lf_meas *out)
{
    mdl_node *v = mdl_node_child(map, key);
    if (!v) return where_fail(m, map, "", MDL_E_INPUT, "required key '%s' is missing", key);
    double x[LF_MAX_READ];
    size_t n = 0;
    if (mdl_node_get_kind(v) == MDL_NODE_SEQ) {
        n = mdl_node_len(v);
        if (n < 1 || n > LF_MAX_READ)
            return where_fail(m, v, "", MDL_E_INPUT, "%s: give 1..%d readings", key, LF_MAX_READ);
        for (size_t i = 0; i < n; i++) {
            int rc = mdl_node_as_double(m, mdl_node_at(v, i, NULL), key, &x[i]);
            if (rc) return rc;
        }
    } else {
        int rc = mdl_node_as_double(m, v, key, &x[0]);
        if (rc) return rc;
        n = 1;
    }
    double mean = 0, s2 = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(x[i] >= lo && x[i] <= hi))
            return where_fail(m, v, "", MDL_E_INPUT, "%s = %g: must be in [%g, %g]", key, x[i],
                              lo, hi);
        mean += x[i] / (double)n;
    }
    for (size_t i = 0; i < n; i++) s2 += (x[i] - mean) * (x[i] - mean);
    s2 = n > 1 ? s2 / (double)(n - 1) : 0.0;
    double u;
    int rc = mdl_node_get_double(m, map, ukey, MDL_REQUIRED, 0.0, 1e30, &u);
    if (rc) return rc;
    if (!(u > 0))
        return where_fail(m, mdl_node_child(map, ukey), "", MDL_E_INPUT, "%s = %g: must be > 0",
                          ukey, u);
    out->has = 1;
    out->n = (int)n;
    out->mean = mean * scale;
    out->sd = sqrt(u * u + s2) / sqrt((double)n) * scale;
    out->line = mdl_node_line(v);
    return MDL_OK;
}

static void copy_name(char *dst, size_t len, const char *src)
{
    snprintf(dst, len, "%s", src ? src : "");
}

/* A material entry of a materials-1 file. */
static int read_material(mdl_ctx *m, mdl_node *mats, const char *name, const char *file,
                         dem_material *out, int *certain)
{
    mdl_node *e = mats ? mdl_node_child(mats, name) : NULL;
    if (!e || mdl_node_get_kind(e) != MDL_NODE_MAP) {
        char known[400] = "";
        size_t len = 0;
        for (size_t i = 0; mats && i < mdl_node_len(mats) && len < sizeof known - 70; i++) {
            const char *k;
            mdl_node_at(mats, i, &k);
            len += (size_t)snprintf(known + len, sizeof known - len, "%s%s", len ? ", " : "", k);
        }
        return MDL_FAIL(m, MDL_E_INPUT, "%s: material '%s' not in the materials file (known: %s)",
                        file, name, known);
    }
    double G = 0, E = 0;
    int rc;
    memset(out, 0, sizeof *out);
    if ((rc = mdl_node_get_double(m, e, "poisson", MDL_REQUIRED, -0.999, 0.4999, &out->nu)) ||
        (rc = mdl_node_get_double(m, e, "shear_modulus_Pa", 0.0, 0.0, 1e13, &G)) ||
        (rc = mdl_node_get_double(m, e, "youngs_modulus_Pa", 0.0, 0.0, 1e13, &E)) ||
        (rc = mdl_node_get_double(m, e, "density_kg_m3", MDL_REQUIRED, 1e-3, 1e5,
                                  &out->density_kg_m3)))
        return rc;
    int c = -1;
    if (mdl_node_child(e, "density_certain") && (rc = mdl_node_get_bool(m, e, "density_certain", 1, &c)))
        return rc;
    if ((rc = mdl_node_check_known(m, e, name))) return rc;
    if ((G > 0) == (E > 0))
        return where_fail(m, e, file, MDL_E_INPUT,
                          "material '%s': give exactly one of shear_modulus_Pa, youngs_modulus_Pa",
                          name);
    out->G_Pa = G > 0 ? G : E / (2.0 * (1.0 + out->nu));
    *certain = c;
    return MDL_OK;
}

/* The interaction of a and b in a materials-1 file, if any. */
static int read_pair(mdl_ctx *m, mdl_node *pairs, const char *a, const char *b, dem_pair *p,
                     char *rolling, char *damping, int *found)
{
    *found = 0;
    for (size_t i = 0; pairs && i < mdl_node_len(pairs); i++) {
        mdl_node *it = mdl_node_at(pairs, i, NULL);
        mdl_node *mm = mdl_node_child(it, "materials");
        if (!mm || mdl_node_len(mm) != 2) continue;
        const char *x = mdl_node_text(mdl_node_at(mm, 0, NULL));
        const char *y = mdl_node_text(mdl_node_at(mm, 1, NULL));
        if (!x || !y) continue;
        if (!((!strcmp(x, a) && !strcmp(y, b)) || (!strcmp(x, b) && !strcmp(y, a)))) continue;
        const char *roll, *damp;
        int rc;
        if ((rc = mdl_node_get_double(m, it, "restitution", 0.5, 1e-6, 1.0, &p->restitution)) ||
            (rc = mdl_node_get_double(m, it, "static_friction", 0.5, 0.0, 100.0, &p->mu_s)) ||
            (rc = mdl_node_get_double(m, it, "rolling_friction", 0.0, 0.0, 100.0, &p->mu_r)) ||
            (rc = mdl_node_get_string(m, it, "rolling_model", "cdt", &roll)) ||
            (rc = mdl_node_get_double(m, it, "rolling_damping", 0.3, 0.0, 100.0,
                                      &p->rolling_damping)) ||
            (rc = mdl_node_get_string(m, it, "damping", "exact", &damp)))
            return rc;
        copy_name(rolling, 16, roll);
        copy_name(damping, 16, damp);
        *found = 1;
    }
    return MDL_OK;
}

static int read_fit_list(mdl_ctx *m, mdl_labfit *f, mdl_node *root)
{
    mdl_node *fl = mdl_node_child(root, "fit");
    if (!fl) {
        f->fit_e = f->fit_mus = f->fit_mur = 1;
        return MDL_OK;
    }
    f->fit_given = 1;
    if (mdl_node_get_kind(fl) != MDL_NODE_SEQ)
        return where_fail(m, fl, f->file, MDL_E_INPUT, "fit: expected a list of parameter names");
    for (size_t i = 0; i < mdl_node_len(fl); i++) {
        const char *t = mdl_node_text(mdl_node_at(fl, i, NULL));
        if (t && !strcmp(t, "restitution")) f->fit_e = 1;
        else if (t && !strcmp(t, "static_friction")) f->fit_mus = 1;
        else if (t && !strcmp(t, "rolling_friction")) f->fit_mur = 1;
        else if (t && !strcmp(t, "shear_modulus")) f->fit_G = 1;
        else
            return where_fail(m, mdl_node_at(fl, i, NULL), f->file, MDL_E_INPUT,
                              "fit: unknown parameter '%s' (known: restitution, static_friction, "
                              "rolling_friction, shear_modulus)", t ? t : "?");
    }
    return MDL_OK;
}

static int read_lab(mdl_ctx *m, mdl_labfit *f, mdl_cfg *cfg, const char *base_dir)
{
    mdl_node *root = mdl_cfg_root(cfg);
    int rc;
    if (!root || mdl_node_get_kind(root) != MDL_NODE_MAP)
        return MDL_FAIL(m, MDL_E_INPUT, "%s: expected a map with `elevsim: %s`", f->file, LF_TAG);
    const char *tag;
    if ((rc = mdl_node_get_string(m, root, "elevsim", NULL, &tag))) return rc;
    if (strcmp(tag, LF_TAG))
        return where_fail(m, mdl_node_child(root, "elevsim"), f->file, MDL_E_INPUT,
                          "elevsim: format '%s': expected '%s'", tag, LF_TAG);
    /* the materials file */
    const char *mf;
    if ((rc = mdl_node_get_string(m, root, "materials_file", "", &mf))) return rc;
    char mpath[1024];
    if (!*mf) snprintf(mpath, sizeof mpath, "%s/materials.yaml", ELEVSIM_MODELS_DIR);
    else if (mf[0] == '/') snprintf(mpath, sizeof mpath, "%s", mf);
    else snprintf(mpath, sizeof mpath, "%s/%s", base_dir ? base_dir : ".", mf);
    mdl_cfg *mc = NULL;
    if ((rc = mdl_cfg_open(m, mpath, &mc))) {
        char msg[700];
        snprintf(msg, sizeof msg, "%s", mdl_ctx_errmsg(m));
        mdl_node *k = mdl_node_child(root, "materials_file");
        return where_fail(m, k ? k : root, f->file, rc, "materials_file: %s", msg);
    }
    mdl_node *mroot = mdl_cfg_root(mc), *mats = mdl_node_child(mroot, "materials");
    mdl_node *pairs = mdl_node_child(mroot, "interactions");
    const char *pname;
    if ((rc = mdl_node_get_string(m, root, "particle", NULL, &pname))) goto out;
    copy_name(f->pname, sizeof f->pname, pname);
    if ((rc = read_material(m, mats, f->pname, mpath, &f->particle, &f->p_density_certain)))
        goto out;
    f->particle.name = f->pname;
    if ((rc = mdl_node_get_double(m, root, "radius_m", MDL_REQUIRED, 1e-5, 1.0, &f->radius_m)) ||
        (rc = mdl_node_get_double(m, root, "dt_fraction", 0.25, 0.01, 1.0, &f->dt_fraction)) ||
        (rc = read_fit_list(m, f, root)))
        goto out;
    f->pp = dem_pair_default();
    if ((rc = read_pair(m, pairs, f->pname, f->pname, &f->pp, f->pp_rolling, f->pp_damping,
                        &f->pp_in_file)))
        goto out;
    if (!f->pp_in_file) {
        copy_name(f->pp_rolling, 16, "cdt");
        copy_name(f->pp_damping, 16, "exact");
    }
    mdl_node *walls = mdl_node_child(root, "walls");
    if (walls) {
        if (mdl_node_get_kind(walls) != MDL_NODE_SEQ || mdl_node_len(walls) > LF_MAX_WALLS) {
            rc = where_fail(m, walls, f->file, MDL_E_INPUT, "walls: expected a list of 1..%d",
                            LF_MAX_WALLS);
            goto out;
        }
        for (size_t i = 0; i < mdl_node_len(walls); i++) {
            mdl_node *w = mdl_node_at(walls, i, NULL);
            lf_wall *W = &f->walls[f->n_walls];
            memset(W, 0, sizeof *W);
            const char *wn;
            if (mdl_node_get_kind(w) != MDL_NODE_MAP) {
                rc = where_fail(m, w, f->file, MDL_E_INPUT, "walls[%zu]: expected a map", i);
                goto out;
            }
            if ((rc = mdl_node_get_string(m, w, "material", NULL, &wn))) goto out;
            copy_name(W->name, sizeof W->name, wn);
            for (int j = 0; j < f->n_walls; j++)
                if (!strcmp(f->walls[j].name, W->name)) {
                    rc = where_fail(m, w, f->file, MDL_E_INPUT, "walls[%zu]: '%s' listed twice",
                                    i, wn);
                    goto out;
                }
            if ((rc = read_material(m, mats, W->name, mpath, &W->mat, &W->density_certain)))
                goto out;
            W->mat.name = W->name;
            W->is_particle = !strcmp(W->name, f->pname);
            W->pair = dem_pair_default();
            if ((rc = read_pair(m, pairs, f->pname, W->name, &W->pair, W->rolling, W->damping,
                                &W->pair_in_file)))
                goto out;
            if (!W->pair_in_file) {
                copy_name(W->rolling, 16, "cdt");
                copy_name(W->damping, 16, "exact");
            }
            mdl_node *dr = mdl_node_child(w, "drop");
            if (dr) {
                if ((rc = mdl_node_get_double(m, dr, "drop_height_m", MDL_REQUIRED, 1e-3, 10.0,
                                              &W->H)) ||
                    (rc = read_meas(m, dr, "bounce_heights_m", "uncertainty_m", 0.0, W->H, 1.0,
                                    &W->bounce)))
                    goto out;
                if (mdl_node_child(dr, "contact_times_s") &&
                    (rc = read_meas(m, dr, "contact_times_s", "contact_time_uncertainty_s", 1e-9,
                                    1.0, 1.0, &W->contact)))
                    goto out;
                if ((rc = mdl_node_check_known(m, dr, "drop"))) goto out;
            }
            mdl_node *sl = mdl_node_child(w, "sliding");
            if (sl && ((rc = read_meas(m, sl, "angles_deg", "uncertainty_deg", 0.01, 80.0, DEG,
                                       &W->slide)) ||
                       (rc = mdl_node_check_known(m, sl, "sliding"))))
                goto out;
            mdl_node *ro = mdl_node_child(w, "rolling");
            if (ro && ((rc = read_meas(m, ro, "angles_deg", "uncertainty_deg", 0.001, 45.0, DEG,
                                       &W->roll)) ||
                       (rc = mdl_node_check_known(m, ro, "rolling"))))
                goto out;
            if ((rc = mdl_node_check_known(m, w, "walls"))) goto out;
            f->n_walls++;
        }
    }
    mdl_node *pp = mdl_node_child(root, "particle_particle");
    f->pour_n = mdl_lab_pour_default().n_particles;
    if (pp) {
        if ((rc = mdl_node_get_int(m, pp, "n_particles", f->pour_n, 0, 50, 200000, &f->pour_n)))
            goto out;
        mdl_node *r = mdl_node_child(pp, "repose");
        if (r && ((rc = read_meas(m, r, "angles_deg", "uncertainty_deg", 1.0, 80.0, DEG,
                                  &f->repose)) ||
                  (rc = mdl_node_check_known(m, r, "repose"))))
            goto out;
        mdl_node *b = mdl_node_child(pp, "bulk_density");
        if (b && ((rc = read_meas(m, b, "values_kg_m3", "uncertainty_kg_m3", 1.0, 1e5, 1.0,
                                  &f->bulk)) ||
                  (rc = mdl_node_check_known(m, b, "bulk_density"))))
            goto out;
        if ((rc = mdl_node_check_known(m, pp, "particle_particle"))) goto out;
        if (f->repose.has != f->bulk.has) {
            rc = where_fail(m, pp, f->file, MDL_E_INPUT,
                            "particle_particle: give both repose and bulk_density (together they "
                            "fix mu_s and mu_r of the particles; one alone cannot)");
            goto out;
        }
    }
    if ((rc = mdl_node_check_known(m, root, ""))) goto out;
    if (f->n_walls == 0 && !f->repose.has) {
        rc = MDL_FAIL(m, MDL_E_INPUT, "%s: no measurements (give walls and/or particle_particle)",
                      f->file);
        goto out;
    }
    if (f->fit_G) {
        int any = 0;
        for (int i = 0; i < f->n_walls; i++) any |= f->walls[i].contact.has;
        if (!any) {
            rc = where_fail(m, mdl_node_child(root, "fit"), f->file, MDL_E_INPUT,
                            "fit: shear_modulus needs a drop test's contact_times_s: none of "
                            "the other lab values depends on G measurably");
            goto out;
        }
    }
out:
    mdl_cfg_close(&mc);
    return rc;
}

static int open_cfg(mdl_ctx *m, mdl_cfg *cfg, const char *name, const char *base_dir,
                    mdl_labfit **out)
{
    mdl_labfit *f = calloc(1, sizeof *f);
    if (!f) {
        mdl_cfg_close(&cfg);
        return MDL_FAIL(m, MDL_E_NOMEM, "%s: out of memory", name);
    }
    copy_name(f->file, sizeof f->file, name);
    int rc = read_lab(m, f, cfg, base_dir);
    mdl_cfg_close(&cfg);
    if (rc) {
        free(f);
        return rc;
    }
    *out = f;
    return MDL_OK;
}

int mdl_labfit_open(mdl_ctx *m, const char *path, mdl_labfit **out)
{
    *out = NULL;
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(m, path, &cfg);
    if (rc) return rc;
    char dir[1024];
    copy_name(dir, sizeof dir, path);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    else copy_name(dir, sizeof dir, ".");
    return open_cfg(m, cfg, path, dir, out);
}

int mdl_labfit_open_string(mdl_ctx *m, const char *name, const char *text, const char *base_dir,
                           mdl_labfit **out)
{
    *out = NULL;
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open_string(m, name, text, &cfg);
    if (rc) return rc;
    return open_cfg(m, cfg, name, base_dir ? base_dir : ".", out);
}

void mdl_labfit_close(mdl_labfit **f)
{
    if (!f || !*f) return;
    free(*f);
    *f = NULL;
}

int mdl_labfit_set_progress(mdl_labfit *f, void (*fn)(const char *, void *), void *user)
{
    f->progress = fn;
    f->user = user;
    return MDL_OK;
}

/* ---- the virtual tests as functions of one parameter ---- */

enum { P_E, P_MUS, P_MUR, P_G };

typedef struct {
    mdl_ctx *m;
    mdl_labfit *f;
    lf_wall *w;
    int which;
    int runs;
    int rc;              /* first failure inside the solver's callback */
    char msg[600];
    double memo_p[32], memo_v[32]; /* runs so far: GSL's solvers re-evaluate the bracket ends */
    int n_memo;
} lf_fn;

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static mdl_lab_setup setup_for(const mdl_labfit *f, const lf_wall *w)
{
    mdl_lab_setup s = mdl_lab_setup_default();
    s.particle = f->particle;
    s.wall = w ? w->mat : f->particle;
    s.radius_m = f->radius_m;
    s.dt_fraction = f->dt_fraction;
    s.pp = f->pp;
    s.pp.rolling = f->pp_rolling;
    s.pp.damping = f->pp_damping;
    if (w) {
        s.pw = w->pair;
        s.pw.rolling = w->rolling;
        s.pw.damping = w->damping;
    } else {
        s.pw = s.pp;
    }
    return s;
}

static void progress(const mdl_labfit *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void progress(const mdl_labfit *f, const char *fmt, ...)
{
    if (!f->progress) return;
    char line[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    f->progress(line, f->user);
}

/* The virtual measurement at parameter p, in the measurement's units (bounce height [m],
 * angles [rad], contact time [s]). */
static double virt_eval(double p, void *arg)
{
    lf_fn *F = arg;
    if (F->rc) return GSL_NAN;
    for (int i = 0; i < F->n_memo; i++)
        if (F->memo_p[i] == p) return F->memo_v[i];
    mdl_labfit *f = F->f;
    lf_wall *w = F->w;
    mdl_lab_setup s = setup_for(f, w);
    double t0 = wall_s(), v = GSL_NAN;
    int rc = 0;
    const char *pn = "";
    if (F->which == P_E || F->which == P_G) {
        if (F->which == P_E) {
            s.pw.restitution = p;
            pn = "e";
        } else {
            s.particle.G_Pa = exp(p);
            s.particle.E_Pa = 0;
            pn = "log G";
            if (w->is_particle) s.wall = s.particle;
        }
        mdl_lab_drop_result r;
        rc = mdl_labtest_drop_eval(F->m, &s, w->H, &r);
        if (!rc) v = F->which == P_E ? r.bounce_height_m : r.contact_time_s;
    } else {
        mdl_lab_tilt_opts o = mdl_lab_tilt_default();
        mdl_lab_tilt_result r;
        /* the threshold lies near p (tan a = mu): a bracket around it saves bisection runs */
        o.tan_lo = 0.7 * p;
        o.tan_hi = 1.4 * p;
        if (F->which == P_MUS) {
            s.pw.mu_s = p;
            pn = "mu_s";
            rc = mdl_labtest_slide_eval(F->m, &s, &o, &r);
        } else {
            s.pw.mu_r = p;
            pn = "mu_r";
            o.n_spheres = 1;
            rc = mdl_labtest_roll_eval(F->m, &s, &o, &r);
        }
        if (!rc) v = r.angle_rad;
    }
    F->runs++;
    if (rc) {
        F->rc = rc;
        snprintf(F->msg, sizeof F->msg, "%s", mdl_ctx_errmsg(F->m));
        return GSL_NAN;
    }
    if (F->n_memo < 32) {
        F->memo_p[F->n_memo] = p;
        F->memo_v[F->n_memo++] = v;
    }
    progress(f, "  %s %s %s = %.6g -> %.6g (%.1f s)", F->which == P_E ? "drop" :
             F->which == P_G ? "drop" : F->which == P_MUS ? "slide" : "roll", w->name, pn,
             F->which == P_G ? exp(p) : p, F->which == P_MUS || F->which == P_MUR ? v / DEG : v,
             wall_s() - t0);
    return v;
}

static mdl_labfit_param *new_par(mdl_labfit *f, const char *a, const char *b, const char *name,
                                 const char *measured)
{
    size_t i = f->np, np0 = f->np;
    for (size_t k = 0; k < f->np; k++) /* a parameter fitted again (G and e in turn) */
        if (!strcmp(f->par_a[k], a) && !strcmp(f->par_b[k], b ? b : "") &&
            !strcmp(f->par[k].name, name))
            i = k;
    if (i == f->np) {
        if (f->np >= LF_MAX_PAR) return NULL;
        f->np++;
    }
    copy_name(f->par_a[i], 64, a);
    copy_name(f->par_b[i], 64, b ? b : "");
    mdl_labfit_param *P = &f->par[i];
    int runs = i < np0 ? P->runs : 0;
    memset(P, 0, sizeof *P);
    P->runs = runs;
    P->material_a = f->par_a[i];
    P->material_b = b ? f->par_b[i] : NULL;
    P->name = name;
    P->measured = measured;
    return P;
}

/* virt(p) - target, for GSL's root solvers */
typedef struct {
    lf_fn *F;
    double target;
} lf_thunk;

static double thunk_eval(double p, void *arg)
{
    const lf_thunk *th = arg;
    return virt_eval(p, th->F) - th->target;
}

/* Solve virt(p) = target for p in [pmin, pmax], starting from a bracket of relative half-width
 * 5 % about p0 and widening it (x2) until the sign changes. */
static int root_1d(lf_fn *F, double p0, double pmin, double pmax, double target, double rel_tol,
                   double *p_out, double *slope)
{
    double lo = p0 * 0.95, hi = p0 * 1.05;
    if (lo < pmin) lo = pmin;
    if (hi > pmax) hi = pmax;
    double flo = virt_eval(lo, F) - target, fhi = virt_eval(hi, F) - target;
    if (F->rc) return F->rc;
    *slope = (fhi - flo) / (hi - lo);
    for (int k = 0; k < 8 && flo * fhi > 0; k++) {
        double wdt = hi - lo;
        /* move the end on the side where the root must lie (virt increases with p) */
        if ((flo > 0) == (*slope > 0)) {
            hi = lo;
            fhi = flo;
            lo = fmax(pmin, lo - 2 * wdt);
            flo = virt_eval(lo, F) - target;
        } else {
            lo = hi;
            flo = fhi;
            hi = fmin(pmax, hi + 2 * wdt);
            fhi = virt_eval(hi, F) - target;
        }
        if (F->rc) return F->rc;
        if ((lo == pmin || hi == pmax) && flo * fhi > 0 && k > 2) break;
    }
    if (flo * fhi > 0)
        return MDL_FAIL(F->m, MDL_E_NOCONV,
                        "%s: cannot bracket the measured value %g: virtual %g at %g, %g at %g",
                        F->w ? F->w->name : "", target, flo + target, lo, fhi + target, hi);
    if (flo == 0) {
        *p_out = lo;
        return MDL_OK;
    }
    if (fhi == 0) {
        *p_out = hi;
        return MDL_OK;
    }
    lf_thunk th = {F, target};
    gsl_function fn = {.function = thunk_eval, .params = &th};
    gsl_root_fsolver *S = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!S) return MDL_FAIL(F->m, MDL_E_NOMEM, "root solver: out of memory");
    int st = gsl_root_fsolver_set(S, &fn, lo, hi);
    for (int it = 0; !st && it < 40; it++) {
        st = gsl_root_fsolver_iterate(S);
        if (F->rc) break;
        double a = gsl_root_fsolver_x_lower(S), b = gsl_root_fsolver_x_upper(S);
        if (gsl_root_test_interval(a, b, 0.0, rel_tol) == GSL_SUCCESS) break;
    }
    *p_out = gsl_root_fsolver_root(S);
    gsl_root_fsolver_free(S);
    if (F->rc) return MDL_FAIL(F->m, F->rc, "%s", F->msg);
    if (st) return MDL_FAIL(F->m, MDL_E_NOCONV, "root solver: %s", gsl_strerror(st));
    return MDL_OK;
}

/* Fit one parameter of wall w; fills a mdl_labfit_param. */
static int fit_one(mdl_ctx *m, mdl_labfit *f, lf_wall *w, int which)
{
    lf_fn F = {.m = m, .f = f, .w = w, .which = which};
    double p0, pmin, pmax, target, tsd, tol;
    const char *pname, *mname;
    switch (which) {
    case P_E:
        target = w->bounce.mean;
        tsd = w->bounce.sd;
        p0 = sqrt(target / w->H); /* eq 6.3 */
        pmin = 0.02;
        pmax = 1.0;
        tol = 1e-4;
        pname = "restitution";
        mname = "bounce_height_m";
        break;
    case P_MUS:
        target = w->slide.mean;
        tsd = w->slide.sd;
        p0 = tan(target);
        pmin = 1e-3;
        pmax = 3.0;
        tol = 2e-3; /* the tilt test resolves tan a to 1e-3 */
        pname = "static_friction";
        mname = "sliding_angle_deg";
        break;
    case P_MUR:
        target = w->roll.mean;
        tsd = w->roll.sd;
        p0 = tan(target);
        pmin = 1e-5;
        pmax = 0.5;
        tol = 2e-3;
        pname = "rolling_friction";
        mname = "rolling_angle_deg";
        break;
    default: /* P_G, in log G */
        target = w->contact.mean;
        tsd = w->contact.sd;
        p0 = log(f->particle.G_Pa);
        pmin = log(1e5);
        pmax = log(1e12);
        tol = 1e-4;
        pname = "shear_modulus_Pa";
        mname = "contact_time_s";
        break;
    }
    double p = p0, slope = 1.0;
    int rc = root_1d(&F, p0, pmin, pmax, target, tol, &p, &slope);
    if (rc) return rc;
    if (which == P_E) w->pair.restitution = p;
    else if (which == P_MUS) w->pair.mu_s = p;
    else if (which == P_MUR) w->pair.mu_r = p;
    else {
        f->particle.G_Pa = exp(p);
        f->particle.E_Pa = 0;
        if (w->is_particle) w->mat = f->particle, w->mat.name = w->name;
    }
    double v = virt_eval(p, &F);
    if (F.rc) return MDL_FAIL(m, F.rc, "%s", F.msg);
    mdl_labfit_param *P = new_par(f, f->pname, which == P_G ? NULL : w->name, pname, mname);
    if (!P) return MDL_FAIL(m, MDL_E_INPUT, "%s: more than %d parameters", f->file, LF_MAX_PAR);
    const int ang = which == P_MUS || which == P_MUR;
    P->value = which == P_G ? exp(p) : p;
    /* sd of the parameter from the measurement's through the slope (for G: d(log G) -> G) */
    P->sd = fabs(tsd / slope) * (which == P_G ? exp(p) : 1.0);
    P->meas = ang ? target / DEG : target;
    P->meas_sd = ang ? tsd / DEG : tsd;
    P->virt = ang ? v / DEG : v;
    P->residual = (v - target) / tsd;
    P->runs += F.runs;
    return MDL_OK;
}

/* ---- particle-particle: repose + bulk density, 2 x 2 LSQ ---- */

typedef struct {
    mdl_ctx *m;
    mdl_labfit *f;
    int runs, rc;
    char msg[600];
    double repose_v, bulk_v;
} lf_pp;

static int pp_virtual(lf_pp *P, double mus, double mur, double *rep, double *rho)
{
    mdl_labfit *f = P->f;
    mdl_lab_setup s = setup_for(f, NULL);
    /* the tray and the cylinder: the first wall material listed, else the particle's own */
    if (f->n_walls > 0) {
        s.wall = f->walls[0].mat;
        s.pw = f->walls[0].pair;
        s.pw.rolling = f->walls[0].rolling;
        s.pw.damping = f->walls[0].damping;
    }
    s.pp.mu_s = mus;
    s.pp.mu_r = mur;
    if (f->n_walls == 0) s.pw = s.pp;
    mdl_lab_pour_opts o = mdl_lab_pour_default();
    o.n_particles = f->pour_n;
    mdl_lab_repose_result r;
    mdl_lab_bulk_result b;
    double t0 = wall_s();
    int rc = mdl_labtest_repose_eval(P->m, &s, &o, &r);
    if (!rc) rc = mdl_labtest_bulk_eval(P->m, &s, &o, &b);
    P->runs += 2;
    if (rc) {
        P->rc = rc;
        snprintf(P->msg, sizeof P->msg, "%s", mdl_ctx_errmsg(P->m));
        return rc;
    }
    *rep = r.angle_rad;
    *rho = b.density_kg_m3;
    progress(f, "  pour mu_s = %.4f mu_r = %.4f -> repose %.2f deg, bulk %.1f kg/m3 (%.1f s)", mus,
             mur, r.angle_rad / DEG, b.density_kg_m3, wall_s() - t0);
    return MDL_OK;
}

static int pp_f(const gsl_vector *x, void *arg, gsl_vector *res)
{
    lf_pp *P = arg;
    double mus = gsl_vector_get(x, 0), mur = gsl_vector_get(x, 1);
    /* keep the search in the physical range: a step outside is answered with a large residual */
    if (!(mus > 0.01 && mus < 2.0 && mur >= 0.0 && mur < 0.5)) {
        gsl_vector_set(res, 0, 1e3);
        gsl_vector_set(res, 1, 1e3);
        return GSL_SUCCESS;
    }
    double rep, rho;
    if (pp_virtual(P, mus, mur, &rep, &rho)) return GSL_EFAILED;
    gsl_vector_set(res, 0, (rep - P->f->repose.mean) / P->f->repose.sd);
    gsl_vector_set(res, 1, (rho - P->f->bulk.mean) / P->f->bulk.sd);
    P->repose_v = rep;
    P->bulk_v = rho;
    return GSL_SUCCESS;
}

static int fit_pp(mdl_ctx *m, mdl_labfit *f)
{
    lf_pp P = {.m = m, .f = f};
    const gsl_multifit_nlinear_type *T = gsl_multifit_nlinear_trust;
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    fp.trs = gsl_multifit_nlinear_trs_lm;
    fp.h_df = 0.15; /* forward-difference step, relative (see the file comment) */
    gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(T, &fp, 2, 2);
    if (!w) return MDL_FAIL(m, MDL_E_NOMEM, "least squares: out of memory");
    gsl_multifit_nlinear_fdf fdf = {.f = pp_f, .df = NULL, .fvv = NULL, .n = 2, .p = 2,
                                    .params = &P};
    double x0[2] = {f->pp.mu_s > 0.05 ? f->pp.mu_s : 0.4, f->pp.mu_r > 0.001 ? f->pp.mu_r : 0.01};
    gsl_vector_view xv = gsl_vector_view_array(x0, 2);
    int st = gsl_multifit_nlinear_init(&xv.vector, &fdf, w), info = 0;
    if (!st) st = gsl_multifit_nlinear_driver(12, 2e-3, 1e-6, 1e-6, NULL, NULL, &info, w);
    if (P.rc) {
        gsl_multifit_nlinear_free(w);
        return MDL_FAIL(m, P.rc, "%s", P.msg);
    }
    gsl_matrix *cov = gsl_matrix_alloc(2, 2);
    gsl_matrix *J = gsl_multifit_nlinear_jac(w);
    int cst = cov ? gsl_multifit_nlinear_covar(J, 1e-10, cov) : GSL_ENOMEM;
    const gsl_vector *x = gsl_multifit_nlinear_position(w);
    const gsl_vector *r = gsl_multifit_nlinear_residual(w);
    f->pp.mu_s = gsl_vector_get(x, 0);
    f->pp.mu_r = gsl_vector_get(x, 1);
    const char *names[2] = {"static_friction", "rolling_friction"};
    const char *meas[2] = {"repose_angle_deg", "bulk_density_kg_m3"};
    for (int i = 0; i < 2; i++) {
        mdl_labfit_param *Q = new_par(f, f->pname, f->pname, names[i], meas[i]);
        if (!Q) break;
        Q->value = gsl_vector_get(x, i);
        Q->sd = cst == GSL_SUCCESS ? sqrt(gsl_matrix_get(cov, i, i)) : GSL_NAN;
        Q->meas = i == 0 ? f->repose.mean / DEG : f->bulk.mean;
        Q->meas_sd = i == 0 ? f->repose.sd / DEG : f->bulk.sd;
        Q->residual = gsl_vector_get(r, i);
        Q->virt = Q->meas + Q->residual * Q->meas_sd;
        Q->runs = P.runs;
    }
    gsl_matrix_free(cov);
    gsl_multifit_nlinear_free(w);
    if (st && st != GSL_EMAXITER)
        return MDL_FAIL(m, MDL_E_NOCONV, "particle-particle least squares: %s", gsl_strerror(st));
    return MDL_OK;
}

/* G and e of one wall's drop test together: the contact time depends on both (damping lengthens
 * the contact) and so does the bounce (G sets the step, dt = fraction * T_R, and the step's
 * resolution of the contact moves the restitution by up to ~1 %, not smoothly). A 2 x 2
 * Gauss-Newton on the weighted residuals ((t_v - t)/sd_t, (h_v - h)/sd_h) in (log G, e) with
 * forward differences of 3 % in G and 0.005 in e (above the step-phase roughness), halving
 * a step that does not lower the residual; covariance (J^T J)^-1 of the weighted problem. */
static int fit_drop_G(mdl_ctx *m, mdl_labfit *f, lf_wall *w)
{
    lf_fn Ft = {.m = m, .f = f, .w = w, .which = P_G}, Fe = {.m = m, .f = f, .w = w, .which = P_E};
    const double st = w->contact.sd, sh = w->bounce.sd;
    double x[2] = {log(f->particle.G_Pa), w->pair.restitution};
    if (!w->bounce.has || !f->fit_e) return fit_one(m, f, w, P_G);
    /* residuals at (lg, e): set the state both evaluations read */
    double r[2], J[4] = {0, 0, 0, 0};
#define DROP_RES(lg, e, out)                                                                  \
    do {                                                                                      \
        w->pair.restitution = (e);                                                            \
        (out)[0] = (virt_eval((lg), &Ft) - w->contact.mean) / st;                             \
        f->particle.G_Pa = exp(lg);                                                           \
        if (w->is_particle) w->mat = f->particle, w->mat.name = w->name;                      \
        (out)[1] = (virt_eval((e), &Fe) - w->bounce.mean) / sh;                               \
        Ft.n_memo = Fe.n_memo = 0; /* the memo holds one of the two parameters fixed */       \
    } while (0)
    DROP_RES(x[0], x[1], r);
    double cost = r[0] * r[0] + r[1] * r[1];
    int it;
    for (it = 0; it < 12 && !Ft.rc && !Fe.rc; it++) {
        const double d[2] = {0.03, 0.005};
        for (int j = 0; j < 2; j++) {
            double xp[2] = {x[0], x[1]}, rp[2];
            xp[j] += d[j];
            DROP_RES(xp[0], xp[1], rp);
            J[0 * 2 + j] = (rp[0] - r[0]) / d[j];
            J[1 * 2 + j] = (rp[1] - r[1]) / d[j];
        }
        double det = J[0] * J[3] - J[1] * J[2];
        if (!(fabs(det) > 0)) break;
        double dx[2] = {-(J[3] * r[0] - J[1] * r[1]) / det, -(-J[2] * r[0] + J[0] * r[1]) / det};
        double lam = 1.0, xn[2], rn[2], cn = cost;
        for (int k = 0; k < 6; k++, lam *= 0.5) {
            xn[0] = x[0] + lam * dx[0];
            xn[1] = fmin(1.0, fmax(0.02, x[1] + lam * dx[1]));
            DROP_RES(xn[0], xn[1], rn);
            cn = rn[0] * rn[0] + rn[1] * rn[1];
            if (cn < cost) break;
        }
        if (!(cn < cost)) break;
        x[0] = xn[0], x[1] = xn[1], r[0] = rn[0], r[1] = rn[1];
        double dc = cost - cn;
        cost = cn;
        if (cost < 1e-6 || dc < 1e-6) break;
    }
    /* leave the state at the solution */
    DROP_RES(x[0], x[1], r);
#undef DROP_RES
    if (Ft.rc || Fe.rc) return MDL_FAIL(m, Ft.rc ? Ft.rc : Fe.rc, "%s", Ft.rc ? Ft.msg : Fe.msg);
    /* covariance of (log G, e): (J^T J)^-1 */
    double a = J[0] * J[0] + J[2] * J[2], b = J[0] * J[1] + J[2] * J[3], c = J[1] * J[1] + J[3] * J[3];
    double dt_ = a * c - b * b;
    double var_lg = dt_ > 0 ? c / dt_ : GSL_NAN, var_e = dt_ > 0 ? a / dt_ : GSL_NAN;
    mdl_labfit_param *P = new_par(f, f->pname, NULL, "shear_modulus_Pa", "contact_time_s");
    mdl_labfit_param *Q = new_par(f, f->pname, w->name, "restitution", "bounce_height_m");
    if (!P || !Q) return MDL_FAIL(m, MDL_E_INPUT, "%s: more than %d parameters", f->file, LF_MAX_PAR);
    P->value = exp(x[0]);
    P->sd = sqrt(var_lg) * P->value;
    P->meas = w->contact.mean;
    P->meas_sd = st;
    P->residual = r[0];
    P->virt = P->meas + r[0] * st;
    P->runs = Ft.runs;
    Q->value = x[1];
    Q->sd = sqrt(var_e);
    Q->meas = w->bounce.mean;
    Q->meas_sd = sh;
    Q->residual = r[1];
    Q->virt = Q->meas + r[1] * sh;
    Q->runs = Fe.runs;
    progress(f, "  G = %.6g Pa, e = %.6g after %d Gauss-Newton steps", P->value, Q->value, it);
    return MDL_OK;
}

int mdl_labfit_eval(mdl_ctx *m, mdl_labfit *f)
{
    f->np = 0;
    int rc = MDL_OK;
    /* G first: it changes the contact stiffness every other test sees; with that wall's e
     * (fit_drop_G). */
    lf_wall *wg = NULL;
    if (f->fit_G)
        for (int i = 0; i < f->n_walls && !wg; i++)
            if (f->walls[i].contact.has) wg = &f->walls[i];
    if (wg) {
        progress(f, "shear modulus of %s and restitution on %s from the drop test:", f->pname,
                 wg->name);
        rc = fit_drop_G(m, f, wg);
    }
    for (int i = 0; i < f->n_walls && !rc; i++) {
        lf_wall *w = &f->walls[i];
        if (f->fit_e && w->bounce.has && w != wg) {
            progress(f, "restitution %s-%s from the drop test:", f->pname, w->name);
            rc = fit_one(m, f, w, P_E);
        }
        if (!rc && f->fit_mus && w->slide.has) {
            progress(f, "static friction %s-%s from the sliding angle:", f->pname, w->name);
            rc = fit_one(m, f, w, P_MUS);
        }
        if (!rc && f->fit_mur && w->roll.has) {
            progress(f, "rolling friction %s-%s from the rolling angle:", f->pname, w->name);
            rc = fit_one(m, f, w, P_MUR);
        }
        if (w->is_particle) {
            /* a drop/tilt onto a plate of the particles' own material sets the pp pair */
            double mus = f->pp.mu_s, mur = f->pp.mu_r;
            f->pp = w->pair;
            if (f->repose.has) f->pp.mu_s = mus, f->pp.mu_r = mur;
            copy_name(f->pp_rolling, 16, w->rolling);
            copy_name(f->pp_damping, 16, w->damping);
        }
    }
    if (!rc && f->repose.has && (f->fit_mus || f->fit_mur)) {
        progress(f, "particle-particle friction from the angle of repose and the bulk density:");
        rc = fit_pp(m, f);
        for (int i = 0; i < f->n_walls; i++)
            if (f->walls[i].is_particle) {
                f->walls[i].pair.mu_s = f->pp.mu_s;
                f->walls[i].pair.mu_r = f->pp.mu_r;
            }
    }
    f->fitted = !rc;
    return rc;
}

size_t mdl_labfit_get_count(const mdl_labfit *f)
{
    return f->np;
}

int mdl_labfit_get_param(const mdl_labfit *f, size_t i, mdl_labfit_param *out)
{
    if (i >= f->np) return MDL_E_INPUT;
    *out = f->par[i];
    return MDL_OK;
}

/* ---- output ---- */

static void write_material(FILE *o, const dem_material *mt, int certain)
{
    fprintf(o, "  %s:\n    poisson: %.6g\n    shear_modulus_Pa: %.6g\n    density_kg_m3: %.6g\n",
            mt->name, mt->nu, mt->G_Pa, mt->density_kg_m3);
    if (certain >= 0) fprintf(o, "    density_certain: %s\n", certain ? "true" : "false");
}

static const mdl_labfit_param *find_par(const mdl_labfit *f, const char *b, const char *name)
{
    for (size_t i = 0; i < f->np; i++)
        if (f->par[i].material_b && !strcmp(f->par[i].material_b, b) &&
            !strcmp(f->par[i].name, name))
            return &f->par[i];
    return NULL;
}

static void write_pair(FILE *o, const mdl_labfit *f, const char *b, const dem_pair *p,
                       const char *rolling, const char *damping, int in_file)
{
    fprintf(o, "  - materials: [%s, %s]\n", f->pname, b);
    const char *keys[3] = {"restitution", "static_friction", "rolling_friction"};
    const double vals[3] = {p->restitution, p->mu_s, p->mu_r};
    for (int k = 0; k < 3; k++) {
        const mdl_labfit_param *P = find_par(f, b, keys[k]);
        fprintf(o, "    %s: %.6g", keys[k], vals[k]);
        if (P)
            fprintf(o, "    # fitted: sd %.3g, from %s = %.6g +- %.3g (virtual %.6g)\n", P->sd,
                    P->measured, P->meas, P->meas_sd, P->virt);
        else
            fprintf(o, "    # %s\n", in_file ? "from the input materials file" : "default");
    }
    fprintf(o, "    rolling_model: %s\n    damping: %s\n", rolling, damping);
}

int mdl_labfit_write_materials(mdl_ctx *m, const mdl_labfit *f, const char *path)
{
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *o = fopen(tmp, "w");
    if (!o) return MDL_FAIL(m, MDL_E_IO, "%s: cannot write: %s", tmp, strerror(errno));
    fprintf(o, "# Materials fitted by elevsim calibrate-material from %s\n", f->file);
    fprintf(o, "# (virtual lab tests at dt_fraction %.3g, sphere radius %g m;\n"
               "#  docs/material-calibration.md). Load with `materials_file:` in a DEM case.\n",
            f->dt_fraction, f->radius_m);
    fprintf(o, "elevsim: materials-1\n\nmaterials:\n");
    write_material(o, &f->particle, f->p_density_certain);
    for (int i = 0; i < f->n_walls; i++)
        if (!f->walls[i].is_particle) write_material(o, &f->walls[i].mat, f->walls[i].density_certain);
    fprintf(o, "\ninteractions:\n");
    int pp_written = 0;
    for (int i = 0; i < f->n_walls; i++) {
        const lf_wall *w = &f->walls[i];
        write_pair(o, f, w->name, w->is_particle ? &f->pp : &w->pair, w->rolling, w->damping,
                   w->pair_in_file);
        pp_written |= w->is_particle;
    }
    if (!pp_written)
        write_pair(o, f, f->pname, &f->pp, f->pp_rolling, f->pp_damping, f->pp_in_file);
    int bad = ferror(o);
    if (fclose(o) || bad) {
        remove(tmp);
        return MDL_FAIL(m, MDL_E_IO, "%s: write failed", tmp);
    }
    if (rename(tmp, path)) {
        int e = errno;
        remove(tmp);
        return MDL_FAIL(m, MDL_E_IO, "%s: cannot rename into place: %s", path, strerror(e));
    }
    return MDL_OK;
}
