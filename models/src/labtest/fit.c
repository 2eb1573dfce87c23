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
 *     together: both depend on both, so this is a 2 x 2 weighted least-squares problem, after
 *     the wall pairs (the tray and the cylinder are of the first wall's material, with its
 *     fitted pair: the wall tests' parameters enter the pours, not the other way round, so
 *     the joint problem's Jacobian is block-triangular and is solved block by block). The pours
 *     are noisy and chaotic in the parameters, so the residuals are taken from planes fitted
 *     over a star design of pours with a fixed list of seeds, re-centred in a trust region;
 *     Levenberg-Marquardt (gsl_multifit_nlinear) on the planes; uncertainty from the
 *     Jacobian and from a bootstrap over the seeds (see fit_pp below, and docs).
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
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_vector.h>

#include <dem/dem.h>
#include <mdl/cfg.h>
#include <mdl/data.h>

#include "../pair_law.h"
#include "atomic_file.h"
#include "labtest_impl.h"


#define LF_TAG "lab-values-1"
#define LF_MAX_WALLS 8
#define LF_MAX_READ 64
#define LF_MAX_PAR 40
#define LF_MAX_SEEDS 16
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
    unsigned long pp_seeds[LF_MAX_SEEDS]; /* pours per design point: one per seed */
    int pp_nseeds, pp_boot;
    mdl_labfit_pp_model ppm;
    int has_ppm;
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
            (rc = mdl_node_get_string(m, it, "damping", "exact", &damp)) ||
            (rc = mdl_pair_law_read(m, it, "interactions", p)))
            return rc;
        copy_name(rolling, 16, roll);
        copy_name(damping, 16, damp);
        *found = 1;
    }
    return MDL_OK;
}

static int setup_pair(mdl_ctx *m, mdl_node *pairs, const char *a, const char *b,
                      const char *path, dem_pair *p)
{
    char roll[16], damp[16];
    int found = 0;
    *p = dem_pair_default();
    int rc = read_pair(m, pairs, a, b, p, roll, damp, &found);
    if (rc) return rc;
    if (!found)
        return MDL_FAIL(m, MDL_E_INPUT, "%s: interactions: no entry for [%s, %s]", path, a, b);
    /* the library's own strings: the file's are gone with the configuration */
    p->rolling = dem_rolling_model_name(roll), p->damping = dem_damping_mode_name(damp);
    if (!p->rolling || !p->damping)
        return MDL_FAIL(m, MDL_E_INPUT, "%s: interactions [%s, %s]: rolling_model '%s' or damping "
                        "'%s' unknown", path, a, b, roll, damp);
    return MDL_OK;
}

int mdl_lab_setup_load(mdl_ctx *m, const char *path, const char *particle, const char *wall,
                       double radius_m, mdl_lab_setup *s)
{
    char mpath[1024];
    if (!path) snprintf(mpath, sizeof mpath, "%s/materials.yaml", mdl_data_dir());
    else snprintf(mpath, sizeof mpath, "%s", path);
    mdl_cfg *mc = NULL;
    int rc = mdl_cfg_open(m, mpath, &mc);
    if (rc) return rc;
    mdl_node *root = mdl_cfg_root(mc), *mats = mdl_node_child(root, "materials");
    mdl_node *pairs = mdl_node_child(root, "interactions");
    int certain;
    *s = mdl_lab_setup_default();
    if (!(rc = read_material(m, mats, particle, mpath, &s->particle, &certain)) &&
        !(rc = read_material(m, mats, wall, mpath, &s->wall, &certain)) &&
        !(rc = setup_pair(m, pairs, particle, wall, mpath, &s->pw)))
        rc = setup_pair(m, pairs, particle, particle, mpath, &s->pp);
    s->particle.name = particle, s->wall.name = wall;
    s->radius_m = radius_m;
    mdl_cfg_close(&mc);
    return rc;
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
    if (!*mf) snprintf(mpath, sizeof mpath, "%s/materials.yaml", mdl_data_dir());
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
    f->pp_nseeds = 4;
    for (int k = 0; k < 4; k++) f->pp_seeds[k] = (unsigned long)(k + 1);
    f->pp_boot = 400;
    if (pp) {
        long nboot = f->pp_boot;
        if ((rc = mdl_node_get_int(m, pp, "n_particles", f->pour_n, 0, 50, 200000, &f->pour_n)) ||
            (rc = mdl_node_get_int(m, pp, "bootstrap", nboot, 0, 0, 100000, &nboot)))
            goto out;
        f->pp_boot = (int)nboot;
        mdl_node *sd = mdl_node_child(pp, "seeds");
        if (sd) {
            const size_t ns = mdl_node_get_kind(sd) == MDL_NODE_SEQ ? mdl_node_len(sd) : 0;
            if (ns < 2 || ns > LF_MAX_SEEDS) {
                rc = where_fail(m, sd, f->file, MDL_E_INPUT, "seeds: give a list of 2..%d "
                                "seeds (the pours per design point)", LF_MAX_SEEDS);
                goto out;
            }
            for (size_t k = 0; k < ns; k++) {
                double v;
                if ((rc = mdl_node_as_double(m, mdl_node_at(sd, k, NULL), "seeds", &v))) goto out;
                if (!(v >= 1 && v <= 4e9 && v == floor(v))) {
                    rc = where_fail(m, sd, f->file, MDL_E_INPUT, "seeds = %g: must be whole "
                                    "numbers in [1, 4e9]", v);
                    goto out;
                }
                f->pp_seeds[k] = (unsigned long)v;
            }
            f->pp_nseeds = (int)ns;
        }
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
    P->sd_bootstrap = P->ci95_lo = P->ci95_hi = NAN;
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

/* ---- particle-particle: repose + bulk density, 2 x 2 weighted least squares ----
 *
 * A pile of ~1000 spheres is chaotic in the parameters at a fixed seed (700-sphere LM run:
 * 12.8 deg at (0.3725, 0.0164), 4.4 deg at (0.3749, 0.0165); docs), so neither a finite
 * difference Jacobian nor a single pour per point can be fitted. Instead (a response surface,
 * Box & Wilson 1951, in a trust region):
 *   1. around a centre c, a star design of 5 points (c, c +- h_s e_s, c +- h_r e_r), each poured
 *      with every seed of the fixed list (deterministic): 5 K repose and 5 K bulk runs;
 *   2. per output a plane y = b0 + b_s (mu_s - c_s) + b_r (mu_r - c_r) fitted by ordinary least
 *      squares over the 5 K pours (gsl_multifit_linear): the pours' scatter about it is the
 *      virtual test's own noise, and the coefficients' covariance says how well it is known;
 *   3. the weighted residuals r_j = (y_j(mu) - y_meas_j) / sigma_j, sigma_j^2 = sd_meas_j^2 +
 *      var(b0_j) (the measurement and the model's mean at the centre), minimised by
 *      Levenberg-Marquardt (gsl_multifit_nlinear, trs_lm, analytic Jacobian), within 2 h of c;
 *   4. re-centred on the solution with h halved, up to 3 designs, until the solution lies in
 *      the design's box.
 * Uncertainty: (J^T J)^-1 of the weighted problem (gsl_multifit_nlinear_covar: measurement and
 * model-mean variance), and a bootstrap: B resamples of the K seeds with replacement (each
 * takes all design points of the seeds drawn, keeping their pairing) with the measured values
 * drawn from N(mean, sd_meas), each refitted through steps 2-3; the 2.5 and 97.5 % points of
 * the B solutions are the 95 % interval (percentile bootstrap, Efron & Tibshirani 1993, ch. 13;
 * with K = 4 seeds it underestimates the seeds' variance by (K - 1)/K). RNG: mt19937, fixed
 * seed: the interval is deterministic. */

#define PP_MAXK 16
#define PP_NPT 5

typedef struct {
    mdl_ctx *m;
    mdl_labfit *f;
    int runs, rc;
    char msg[600];
    int K;
    double c[2], h[2];
    double pt[PP_NPT][2];
    double th[PP_NPT][PP_MAXK], rho[PP_NPT][PP_MAXK]; /* per point and seed */
} lf_pp;

/* one pour of each test at (mus, mur) with seed index k */
static int pp_pour(lf_pp *P, double mus, double mur, int k, double *rep, double *rho)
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
    s.seed = f->pp_seeds[k];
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
    progress(f, "  pour mu_s = %.4f mu_r = %.4f seed %lu -> repose %.2f +- %.2f deg (8 sectors), "
             "bulk %.1f kg/m3 (%.1f s)", mus, mur, s.seed, r.angle_rad / DEG,
             r.angle_sd_rad / DEG, b.density_kg_m3, wall_s() - t0);
    return MDL_OK;
}

/* the star design around P->c with half-widths P->h, every point with every seed */
static int pp_design(lf_pp *P)
{
    const double d[PP_NPT][2] = {{0, 0}, {1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (int i = 0; i < PP_NPT; i++) {
        P->pt[i][0] = P->c[0] + d[i][0] * P->h[0];
        P->pt[i][1] = P->c[1] + d[i][1] * P->h[1];
        for (int k = 0; k < P->K; k++)
            if (pp_pour(P, P->pt[i][0], P->pt[i][1], k, &P->th[i][k], &P->rho[i][k]))
                return P->rc;
    }
    return MDL_OK;
}

/* the planes through the pours of the seeds sel[0..K-1] (indices, repeats allowed) */
typedef struct {
    double b[2][3];      /* [output][b0, b_s, b_r] */
    double cov[2][3][3];
    double scatter[2];   /* residual sd of one pour */
} pp_plane;

static int pp_fit_planes(const lf_pp *P, const int *sel, pp_plane *out)
{
    const size_t n = (size_t)PP_NPT * (size_t)P->K;
    gsl_matrix *X = gsl_matrix_alloc(n, 3), *C = gsl_matrix_alloc(3, 3);
    gsl_vector *y = gsl_vector_alloc(n), *b = gsl_vector_alloc(3);
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, 3);
    int rc = !X || !C || !y || !b || !w;
    for (int o = 0; !rc && o < 2; o++) {
        size_t r = 0;
        for (int i = 0; i < PP_NPT; i++)
            for (int k = 0; k < P->K; k++, r++) {
                gsl_matrix_set(X, r, 0, 1.0);
                gsl_matrix_set(X, r, 1, P->pt[i][0] - P->c[0]);
                gsl_matrix_set(X, r, 2, P->pt[i][1] - P->c[1]);
                gsl_vector_set(y, r, o == 0 ? P->th[i][sel[k]] : P->rho[i][sel[k]]);
            }
        double chisq;
        rc = gsl_multifit_linear(X, y, b, C, &chisq, w);
        for (int j = 0; j < 3; j++) {
            out->b[o][j] = gsl_vector_get(b, j);
            for (int q = 0; q < 3; q++) out->cov[o][j][q] = gsl_matrix_get(C, j, q);
        }
        out->scatter[o] = sqrt(chisq / (double)(n - 3));
    }
    gsl_multifit_linear_free(w);
    gsl_matrix_free(X), gsl_matrix_free(C);
    gsl_vector_free(y), gsl_vector_free(b);
    return rc;
}

/* extra residuals: tilting-plane results of the particle pair itself (a wall entry naming the
 * particle material), each on one parameter: (mu_j - value) / sd */
#define PP_MAXX 4
typedef struct {
    int j;              /* 0 mu_s, 1 mu_r */
    double value, sd;
} pp_extra;

typedef struct {
    const pp_plane *pl;
    double c[2], meas[2], sig[2];
    int nx;
    pp_extra x[PP_MAXX];
} pp_problem;

static int pp_res(const gsl_vector *x, void *arg, gsl_vector *r)
{
    const pp_problem *Q = arg;
    const double ds = gsl_vector_get(x, 0) - Q->c[0], dr = gsl_vector_get(x, 1) - Q->c[1];
    for (int o = 0; o < 2; o++) {
        const double *b = Q->pl->b[o];
        gsl_vector_set(r, o, (b[0] + b[1] * ds + b[2] * dr - Q->meas[o]) / Q->sig[o]);
    }
    for (int e = 0; e < Q->nx; e++)
        gsl_vector_set(r, 2 + e, (gsl_vector_get(x, Q->x[e].j) - Q->x[e].value) / Q->x[e].sd);
    return GSL_SUCCESS;
}

static int pp_jac(const gsl_vector *x, void *arg, gsl_matrix *J)
{
    (void)x;
    const pp_problem *Q = arg;
    for (int o = 0; o < 2; o++)
        for (int j = 0; j < 2; j++) gsl_matrix_set(J, o, j, Q->pl->b[o][j + 1] / Q->sig[o]);
    for (int e = 0; e < Q->nx; e++)
        for (int j = 0; j < 2; j++)
            gsl_matrix_set(J, 2 + e, j, j == Q->x[e].j ? 1.0 / Q->x[e].sd : 0.0);
    return GSL_SUCCESS;
}

/* Solve the weighted problem on the planes; the solution is kept within 2 h of the centre
 * (the planes are local) and in the physical range. *cov (may be NULL) gets (J^T J)^-1. */
static int pp_solve(const lf_pp *P, const pp_plane *pl, const double meas[2],
                    const double sdm[2], int nx, const pp_extra *xm, double x_out[2],
                    double cov[4], int *at_bound)
{
    pp_problem Q = {.pl = pl, .c = {P->c[0], P->c[1]}, .meas = {meas[0], meas[1]}, .nx = nx};
    for (int o = 0; o < 2; o++) Q.sig[o] = sqrt(sdm[o] * sdm[o] + pl->cov[o][0][0]);
    for (int e = 0; e < nx; e++) Q.x[e] = xm[e];
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    fp.trs = gsl_multifit_nlinear_trs_lm;
    gsl_multifit_nlinear_workspace *w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, (size_t)(2 + nx), 2);
    if (!w) return GSL_ENOMEM;
    gsl_multifit_nlinear_fdf fdf = {.f = pp_res, .df = pp_jac, .fvv = NULL,
                                    .n = (size_t)(2 + nx), .p = 2, .params = &Q};
    double x0[2] = {P->c[0], P->c[1]};
    gsl_vector_view xv = gsl_vector_view_array(x0, 2);
    int info = 0, st = gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
    if (!st) st = gsl_multifit_nlinear_driver(50, 1e-10, 1e-10, 1e-12, NULL, NULL, &info, w);
    const gsl_vector *x = gsl_multifit_nlinear_position(w);
    const double lo[2] = {0.02, 0.0}, hi[2] = {1.5, 0.5};
    int bound = 0;
    for (int j = 0; j < 2; j++) {
        double v = gsl_vector_get(x, j);
        const double a = fmax(lo[j], P->c[j] - 2 * P->h[j]), b = fmin(hi[j], P->c[j] + 2 * P->h[j]);
        if (!(v >= a)) v = a, bound = 1;
        if (!(v <= b)) v = b, bound = 1;
        x_out[j] = v;
    }
    if (at_bound) *at_bound = bound;
    if (cov) {
        gsl_matrix *C = gsl_matrix_alloc(2, 2);
        int cs = C ? gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 1e-12, C) : GSL_ENOMEM;
        for (int i = 0; i < 4; i++) cov[i] = cs ? GSL_NAN : gsl_matrix_get(C, i / 2, i % 2);
        gsl_matrix_free(C);
    }
    gsl_multifit_nlinear_free(w);
    return st == GSL_EMAXITER ? GSL_SUCCESS : st;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int fit_pp(mdl_ctx *m, mdl_labfit *f)
{
    lf_pp P = {.m = m, .f = f, .K = f->pp_nseeds};
    const double meas[2] = {f->repose.mean, f->bulk.mean}, sdm[2] = {f->repose.sd, f->bulk.sd};
    P.c[0] = f->pp.mu_s > 0.05 ? f->pp.mu_s : 0.4;
    P.c[1] = f->pp.mu_r > 0.001 ? f->pp.mu_r : 0.01;
    P.h[0] = 0.3 * P.c[0];
    P.h[1] = fmax(0.6 * P.c[1], 0.005);
    /* the particle pair's own tilting-plane results (a wall entry of the particle material),
     * fitted before as 1-D roots: tan(alpha) = mu within the tilt test's 0.1 %, so each is a
     * residual on its parameter with the root's sd. They separate mu_s from mu_r, which the
     * repose angle and the bulk density hardly do (both rise with either: docs). */
    pp_extra xm[PP_MAXX];
    int nx = 0;
    for (size_t i = 0; i < f->np && nx < PP_MAXX; i++) {
        const mdl_labfit_param *q = &f->par[i];
        if (!q->material_b || strcmp(q->material_a, f->pname) || strcmp(q->material_b, f->pname))
            continue;
        const int j = !strcmp(q->name, "static_friction") ? 0 :
                      !strcmp(q->name, "rolling_friction") ? 1 : -1;
        if (j < 0 || !(q->sd > 0)) continue;
        xm[nx++] = (pp_extra){.j = j, .value = q->value, .sd = q->sd};
        progress(f, "  with the tilting plane on %s: %s = %.5f +- %.5f", f->pname, q->name,
                 q->value, q->sd);
        P.c[j] = q->value; /* the first design is centred on the direct measurement */
    }
    P.h[0] = 0.3 * P.c[0];
    P.h[1] = fmax(0.6 * P.c[1], 0.005);
    int all[PP_MAXK];
    for (int k = 0; k < P.K; k++) all[k] = k;
    pp_plane pl;
    double x[2] = {P.c[0], P.c[1]}, cov[4] = {GSL_NAN, GSL_NAN, GSL_NAN, GSL_NAN};
    int rounds = 0, bound = 0, st = 0;
    for (rounds = 1; rounds <= 3; rounds++) {
        /* the mu_r star keeps a usable width (0.005: a plane over less is the pours' noise);
         * near mu_r = 0 the design moves up so that its lower point stays at mu_r >= 0 */
        P.h[1] = fmax(P.h[1], 0.005);
        P.c[1] = fmax(P.c[1], P.h[1]);
        P.h[0] = fmax(P.h[0], 0.02);
        P.c[0] = fmax(P.c[0], 0.02 + P.h[0]);
        progress(f, " design %d: centre (mu_s, mu_r) = (%.4f, %.4f), half-widths (%.4f, %.4f), "
                 "%d seeds", rounds, P.c[0], P.c[1], P.h[0], P.h[1], P.K);
        if (pp_design(&P)) return MDL_FAIL(m, P.rc, "%s", P.msg);
        if (pp_fit_planes(&P, all, &pl))
            return MDL_FAIL(m, MDL_E_NOCONV, "particle-particle: plane fit failed");
        st = pp_solve(&P, &pl, meas, sdm, nx, xm, x, cov, &bound);
        if (st) return MDL_FAIL(m, MDL_E_NOCONV, "particle-particle least squares: %s",
                                gsl_strerror(st));
        progress(f, "  planes: repose %.2f deg %+.2f deg/mu_s %+.2f deg/mu_r (scatter %.2f deg), "
                 "bulk %.1f %+.1f/mu_s %+.1f/mu_r kg/m3 (scatter %.1f) -> (%.4f, %.4f)%s",
                 pl.b[0][0] / DEG, pl.b[0][1] / DEG, pl.b[0][2] / DEG, pl.scatter[0] / DEG,
                 pl.b[1][0], pl.b[1][1], pl.b[1][2], pl.scatter[1], x[0], x[1],
                 bound ? " (at the trust region's edge)" : "");
        const int inside = fabs(x[0] - P.c[0]) <= P.h[0] && fabs(x[1] - P.c[1]) <= P.h[1];
        if (inside && rounds > 1) break;
        if (rounds == 3) break;
        if (!bound) P.h[0] *= 0.5, P.h[1] *= 0.5;
        P.c[0] = x[0], P.c[1] = x[1];
    }
    /* the model at the solution */
    const double ds = x[0] - P.c[0], dr = x[1] - P.c[1];
    double virt[2], sig[2];
    for (int o = 0; o < 2; o++) {
        virt[o] = pl.b[o][0] + pl.b[o][1] * ds + pl.b[o][2] * dr;
        sig[o] = sqrt(sdm[o] * sdm[o] + pl.cov[o][0][0]);
    }
    /* bootstrap over the seeds (and the measurements) */
    const int B = f->pp_boot;
    double *bs = B > 0 ? malloc(2 * (size_t)B * sizeof *bs) : NULL;
    int nb = 0, nbound = 0;
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    if (rng) gsl_rng_set(rng, 20261212UL);
    for (int b = 0; bs && rng && b < B; b++) {
        int sel[PP_MAXK];
        for (int k = 0; k < P.K; k++) sel[k] = (int)gsl_rng_uniform_int(rng, (unsigned long)P.K);
        double mb[2] = {meas[0] + gsl_ran_gaussian(rng, sdm[0]),
                        meas[1] + gsl_ran_gaussian(rng, sdm[1])};
        pp_extra xb_m[PP_MAXX];
        for (int e = 0; e < nx; e++)
            xb_m[e] = xm[e], xb_m[e].value += gsl_ran_gaussian(rng, xm[e].sd);
        pp_plane pb;
        double xb[2];
        int bd = 0;
        if (pp_fit_planes(&P, sel, &pb) || pp_solve(&P, &pb, mb, sdm, nx, xb_m, xb, NULL, &bd))
            continue;
        bs[2 * nb] = xb[0], bs[2 * nb + 1] = xb[1];
        nbound += bd;
        nb++;
    }
    gsl_rng_free(rng);
    double ci[2][2] = {{GSL_NAN, GSL_NAN}, {GSL_NAN, GSL_NAN}}, sdb[2] = {GSL_NAN, GSL_NAN};
    if (nb >= 20) {
        double *col = malloc((size_t)nb * sizeof *col);
        for (int j = 0; col && j < 2; j++) {
            double s1 = 0, s2 = 0;
            for (int b = 0; b < nb; b++) col[b] = bs[2 * b + j], s1 += col[b], s2 += col[b] * col[b];
            qsort(col, (size_t)nb, sizeof *col, cmp_double);
            ci[j][0] = col[(int)floor(0.025 * (nb - 1))];
            ci[j][1] = col[(int)ceil(0.975 * (nb - 1))];
            sdb[j] = sqrt(fmax(0, (s2 - s1 * s1 / nb) / (nb - 1)));
        }
        free(col);
    }
    free(bs);
    f->pp.mu_s = x[0];
    f->pp.mu_r = x[1];
    f->ppm = (mdl_labfit_pp_model){
        .centre = {P.c[0], P.c[1]}, .step = {P.h[0], P.h[1]},
        .repose_rad = pl.b[0][0], .d_repose_d_mus = pl.b[0][1], .d_repose_d_mur = pl.b[0][2],
        .d_repose_sd = {sqrt(pl.cov[0][1][1]), sqrt(pl.cov[0][2][2])},
        .bulk_kg_m3 = pl.b[1][0], .d_bulk_d_mus = pl.b[1][1], .d_bulk_d_mur = pl.b[1][2],
        .d_bulk_sd = {sqrt(pl.cov[1][1][1]), sqrt(pl.cov[1][2][2])},
        .repose_scatter_rad = pl.scatter[0], .bulk_scatter_kg_m3 = pl.scatter[1],
        .n_designs = rounds > 3 ? 3 : rounds, .n_seeds = P.K, .n_pours = P.runs / 2,
        .n_boot = nb, .n_boot_at_bound = nbound, .at_bound = bound};
    f->has_ppm = 1;
    const char *names[2] = {"static_friction", "rolling_friction"};
    const char *mnames[2] = {"repose_angle_deg", "bulk_density_kg_m3"};
    for (int i = 0; i < 2; i++) {
        mdl_labfit_param *Q = new_par(f, f->pname, f->pname, names[i], mnames[i]);
        if (!Q) break;
        Q->value = x[i];
        Q->sd = sqrt(cov[3 * i]);
        Q->meas = i == 0 ? meas[0] / DEG : meas[1];
        Q->meas_sd = i == 0 ? sdm[0] / DEG : sdm[1];
        Q->virt = i == 0 ? virt[0] / DEG : virt[1];
        Q->residual = (virt[i] - meas[i]) / sig[i];
        Q->runs = P.runs;
        Q->sd_bootstrap = sdb[i];
        Q->ci95_lo = ci[i][0], Q->ci95_hi = ci[i][1];
    }
    progress(f, "  mu_s = %.4f (sd %.4f, bootstrap 95 %% [%.4f, %.4f]), mu_r = %.4f (sd %.4f, "
             "[%.4f, %.4f]); %d pours, %d bootstrap fits (%d at a bound)", x[0], sqrt(cov[0]),
             ci[0][0], ci[0][1], x[1], sqrt(cov[3]), ci[1][0], ci[1][1], P.runs / 2, nb, nbound);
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

int mdl_labfit_get_pp_model(const mdl_labfit *f, mdl_labfit_pp_model *out)
{
    if (!f->has_ppm) return MDL_E_INPUT;
    *out = f->ppm;
    return MDL_OK;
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
    mdl_pair_law_write(o, "    ", p);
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
    if (atomic_file_commit(tmp, path, NULL, 0)) {
        int e = errno;
        remove(tmp);
        return MDL_FAIL(m, MDL_E_IO, "%s: cannot rename into place: %s", path, strerror(e));
    }
    return MDL_OK;
}
