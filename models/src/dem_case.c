/* DEM case files -> configured dem_ctx (format: docs/case-format.md).
 *
 * The reader walks the YAML tree once, section by section, and hands every value to the
 * solver's setters as soon as it is read, so that a setter's refusal can be re-reported with
 * the file and line of the value that caused it. Each map is closed by check_keys(): first a
 * unit check (a key whose name differs from an expected one only in its unit suffix, such as
 * `radius_mm` for `radius_m`, gets "unit mismatch: expected radius_m"), then
 * mdl_node_check_known for anything else unknown. All input is SI; nothing is converted.
 *
 * Pairs: every pair of materials must be set before dem_ctx_init. A pair with a particle
 * material (one used by `particles` or `insert`) must be given by the materials file or the
 * case; a pair of two wall-only materials can never be in contact (parts do not collide with
 * parts) and is set to the solver's defaults. */
#include <mdl/dem_case.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/clump.h>
#include <dem/dem.h>
#include <dem/insert.h>
#include <dem/part.h>

#include "pair_law.h"
#include <mdl/cfg.h>
#include <mdl/data.h>


#define CASE_TAG "dem-case-1"
#define MATERIALS_TAG "materials-1"
#define MAX_MAT 32

typedef struct {
    char name[64];
    int line;
} named_line;

struct mdl_dem_case {
    char *name, *base_dir;
    dem_ctx *dem;
    mdl_dem_run run;
    char *prefix;
    int64_t *ids;
    /* where the time-step settings were given, for init errors */
    char dt_key[32];
    int dt_line;
    named_line *ins_lines;
    int n_ins;
};

typedef struct {
    mdl_ctx *m;
    mdl_dem_case *c;
    const char *file;
    mdl_cfg *mcfg;         /* materials file, when one is read */
    unsigned char pset[MAX_MAT][MAX_MAT];
    unsigned char particle_mat[MAX_MAT];
    int materials_line;
    double cg;             /* run.coarse_grain: lengths of particles x cg, counts / cg^3 */
    double vmax;           /* run.max_impact_speed_m_s, for the initial speeds */
} parser;

/* ---- messages ---- */

static int fail_at(parser *P, const mdl_node *n, int code, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static int fail_at(parser *P, const mdl_node *n, int code, const char *fmt, ...)
{
    char where[512], msg[768];
    if (n) mdl_node_where(n, where, sizeof where);
    else snprintf(where, sizeof where, "%s", P->file);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return MDL_FAIL(P->m, code, "%s: %s", where, msg);
}

/* Re-report a dem_* refusal with the location of the value that caused it. The status codes of
 * both libraries follow one scheme (docs/style.md §3), so the code passes through unchanged. */
static int dem_check(parser *P, int rc, const mdl_node *n, const char *key)
{
    if (rc == 0) return 0;
    return fail_at(P, n, rc, "%s: %s", key, dem_ctx_errmsg(P->c->dem));
}

/* ---- keys and units ---- */

static int is_unit_token(const char *t, size_t len)
{
    static const char *const units[] = {
        "m", "mm", "cm", "km", "um", "s", "ms", "us", "min", "h", "kg", "g", "t", "N", "kN",
        "Pa", "kPa", "MPa", "GPa", "rad", "deg", "rpm", "Hz", "W", "kW", "J", "m2", "m3", "mm2",
        "mm3", "cm3", "s2", "in", "ft", "lb", NULL};
    for (size_t i = 0; units[i]; i++)
        if (strlen(units[i]) == len && !strncmp(units[i], t, len)) return 1;
    return 0;
}

/* Length of the name part of a key: up to its first unit token ("mass_rate_kg_s" -> 9). */
static size_t base_len(const char *key)
{
    const char *p = strchr(key, '_');
    while (p) {
        const char *t = p + 1, *e = strchr(t, '_');
        size_t len = e ? (size_t)(e - t) : strlen(t);
        if (is_unit_token(t, len)) return (size_t)(p - key);
        p = e;
    }
    return strlen(key);
}

/* Unit mismatches of a map: run before its keys are read, so that `radius_mm` is reported as
 * such and not as "required key radius_m is missing". `accepted` is NULL-terminated and lists
 * every key the reader of this map reads. */
static int unit_check(parser *P, mdl_node *map, const char *section, const char *const *accepted)
{
    if (mdl_node_get_kind(map) != MDL_NODE_MAP) return 0;
    for (size_t i = 0; i < mdl_node_len(map); i++) {
        const char *key;
        mdl_node *v = mdl_node_at(map, i, &key);
        int found = 0;
        for (size_t a = 0; accepted[a] && !found; a++) found = !strcmp(accepted[a], key);
        if (found) continue;
        size_t bl = base_len(key);
        for (size_t a = 0; accepted[a]; a++) {
            size_t al = base_len(accepted[a]);
            if (al == strlen(accepted[a])) continue; /* an accepted key without a unit */
            if (al == bl && !strncmp(accepted[a], key, bl))
                return fail_at(P, v, MDL_E_INPUT, "%s%s%s: unit mismatch: expected %s (SI units, "
                               "docs/case-format.md)", section, *section ? "." : "", key,
                               accepted[a]);
        }
    }
    return 0;
}

/* Close a map: unit mismatches, then any other unknown key (mdl_node_check_known). */
static int check_keys(parser *P, mdl_node *map, const char *section, const char *const *accepted)
{
    int rc = unit_check(P, map, section, accepted);
    return rc ? rc : mdl_node_check_known(P->m, map, section);
}

static int need_map(parser *P, const mdl_node *n, const char *what)
{
    if (mdl_node_get_kind(n) == MDL_NODE_MAP) return 0;
    return fail_at(P, n, MDL_E_INPUT, "%s: expected a map of keys", what);
}

static int need_seq(parser *P, const mdl_node *n, const char *what)
{
    if (mdl_node_get_kind(n) == MDL_NODE_SEQ) return 0;
    return fail_at(P, n, MDL_E_INPUT, "%s: expected a list", what);
}

/* An initial or inserted speed above run.max_impact_speed_m_s: the step is chosen for impacts
 * up to that speed, and spheres much faster pass through each other unnoticed. */
static int speed_check(parser *P, mdl_node *map, const char *what, const double v[3])
{
    const double speed = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(speed > P->vmax * (1 + 1e-9))) return 0; /* a speed given as its components */
    return fail_at(P, mdl_node_child(map, "velocity_m_s"), MDL_E_INPUT,
                   "%s.velocity_m_s: speed %g m/s above run.max_impact_speed_m_s = %g m/s (the "
                   "time step is chosen for impacts up to that speed): raise "
                   "max_impact_speed_m_s to at least %g", what, speed, P->vmax, speed);
}

/* Look up a material by name; the message names the key and lists the loaded ones. */
static int material_id(parser *P, mdl_node *map, const char *key, const char *what, int *id)
{
    const char *name;
    int rc = mdl_node_get_string(P->m, map, key, NULL, &name);
    if (rc) return rc;
    if (dem_material_find(P->c->dem, name, id))
        return dem_check(P, DEM_E_INPUT, mdl_node_child(map, key), what);
    return 0;
}

static char *path_join(const char *dir, const char *rel)
{
    if (rel[0] == '/' || !dir || !*dir) return strdup(rel);
    size_t n = strlen(dir) + strlen(rel) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/%s", dir, rel);
    return p;
}

/* ---- materials ---- */

static const char *const material_keys[] = {"name", "poisson", "shear_modulus_Pa",
                                             "youngs_modulus_Pa", "density_kg_m3",
                                             "density_certain", NULL};

/* A material definition (from the materials file or inline). */
static int add_material(parser *P, mdl_node *def, const char *name, const char *what)
{
    int rc;
    if ((rc = need_map(P, def, what)) || (rc = unit_check(P, def, what, material_keys))) return rc;
    dem_material mat = {.name = name};
    int certain;
    if ((rc = mdl_node_get_double(P->m, def, "poisson", MDL_REQUIRED, -1.0, 0.5, &mat.nu)) ||
        (rc = mdl_node_get_double(P->m, def, "shear_modulus_Pa", 0.0, 0.0, 1e15, &mat.G_Pa)) ||
        (rc = mdl_node_get_double(P->m, def, "youngs_modulus_Pa", 0.0, 0.0, 1e15, &mat.E_Pa)) ||
        (rc = mdl_node_get_double(P->m, def, "density_kg_m3", MDL_REQUIRED, 0.0, 1e6,
                                  &mat.density_kg_m3)) ||
        (rc = mdl_node_get_bool(P->m, def, "density_certain", 1, &certain)))
        return rc;
    mdl_node_know(def, "name");
    if ((rc = check_keys(P, def, what, material_keys))) return rc;
    int id;
    return dem_check(P, dem_material_add(P->c->dem, &mat, &id), def, what);
}

static const char *const pair_keys[] = {"materials", "restitution", "static_friction",
                                        "rolling_friction", "rolling_model", "rolling_damping",
                                        "damping", "contact_law", NULL};

/* One interaction {materials: [a, b], ...}. In the materials file, pairs of materials the case
 * did not load are skipped (`skip_unloaded`). */
static int add_pair(parser *P, mdl_node *it, const char *what, int skip_unloaded)
{
    int rc;
    if ((rc = need_map(P, it, what)) || (rc = unit_check(P, it, what, pair_keys))) return rc;
    mdl_node *names = mdl_node_child(it, "materials");
    if (!names || mdl_node_get_kind(names) != MDL_NODE_SEQ || mdl_node_len(names) != 2)
        return fail_at(P, names ? names : it, MDL_E_INPUT, "%s.materials: expected a list of "
                       "two material names", what);
    int id[2];
    for (int k = 0; k < 2; k++) {
        const char *nm = mdl_node_text(mdl_node_at(names, (size_t)k, NULL));
        if (!nm) return fail_at(P, names, MDL_E_INPUT, "%s.materials: names must be strings", what);
        if (dem_material_find(P->c->dem, nm, &id[k])) {
            if (skip_unloaded) {
                mdl_node_know(it, "restitution"); /* an unused pair is not read further */
                return 0;
            }
            return dem_check(P, DEM_E_INPUT, names, what);
        }
    }
    dem_pair p = dem_pair_default();
    const char *roll = "cdt", *damp = "exact";
    if ((rc = mdl_node_get_double(P->m, it, "restitution", MDL_REQUIRED, 0.0, 1.0,
                                  &p.restitution)) ||
        (rc = mdl_node_get_double(P->m, it, "static_friction", MDL_REQUIRED, 0.0, 100.0,
                                  &p.mu_s)) ||
        (rc = mdl_node_get_double(P->m, it, "rolling_friction", 0.0, 0.0, 100.0, &p.mu_r)) ||
        (rc = mdl_node_get_string(P->m, it, "rolling_model", "cdt", &roll)) ||
        (rc = mdl_node_get_double(P->m, it, "rolling_damping", 0.3, 0.0, 100.0,
                                  &p.rolling_damping)) ||
        (rc = mdl_node_get_string(P->m, it, "damping", "exact", &damp)) ||
        (rc = mdl_pair_law_read(P->m, it, what, &p)))
        return rc;
    if ((rc = check_keys(P, it, what, pair_keys))) return rc;
    p.rolling = roll;
    p.damping = damp;
    if ((rc = dem_check(P, dem_pair_set(P->c->dem, id[0], id[1], &p), it, what))) return rc;
    P->pset[id[0]][id[1]] = P->pset[id[1]][id[0]] = 1;
    return 0;
}

static const char *const matfile_keys[] = {"elevsim", "materials", "interactions", NULL};

static int open_materials_file(parser *P, mdl_node *root)
{
    const char *rel = NULL;
    int rc = mdl_node_get_string(P->m, root, "materials_file", "", &rel);
    if (rc) return rc;
    char *path = *rel ? path_join(P->c->base_dir, rel) : path_join(mdl_data_dir(), "materials.yaml");
    if (!path) return MDL_FAIL(P->m, MDL_E_NOMEM, "%s: out of memory", P->file);
    rc = mdl_cfg_open(P->m, path, &P->mcfg);
    free(path);
    if (rc) {
        /* name the case key that pointed at the file as well */
        char msg[1024];
        snprintf(msg, sizeof msg, "%s", mdl_ctx_errmsg(P->m));
        mdl_node *k = mdl_node_child(root, "materials_file");
        return fail_at(P, k ? k : root, rc, "materials_file: %s", msg);
    }
    mdl_node *mr = mdl_cfg_root(P->mcfg);
    const char *tag;
    if ((rc = mdl_node_get_string(P->m, mr, "elevsim", NULL, &tag))) return rc;
    if (strcmp(tag, MATERIALS_TAG))
        return fail_at(P, mdl_node_child(mr, "elevsim"), MDL_E_INPUT,
                       "elevsim: '%s': a materials file must say '%s'", tag, MATERIALS_TAG);
    mdl_node *mats = mdl_node_child(mr, "materials");
    if (!mats || (rc = need_map(P, mats, "materials")))
        return rc ? rc : fail_at(P, mr, MDL_E_INPUT, "required key 'materials' is missing");
    mdl_node_know(mr, "interactions");
    return check_keys(P, mr, "", matfile_keys);
}

static int read_materials(parser *P, mdl_node *root)
{
    int rc;
    mdl_node *list = mdl_node_child(root, "materials");
    if (!list) return fail_at(P, root, MDL_E_INPUT, "required key 'materials' is missing");
    if ((rc = need_seq(P, list, "materials"))) return rc;
    P->materials_line = mdl_node_line(list);
    int need_file = 0;
    for (size_t i = 0; i < mdl_node_len(list); i++)
        need_file |= mdl_node_get_kind(mdl_node_at(list, i, NULL)) == MDL_NODE_SCALAR;
    if (need_file || mdl_node_child(root, "materials_file")) {
        if ((rc = open_materials_file(P, root))) return rc;
    }
    for (size_t i = 0; i < mdl_node_len(list); i++) {
        mdl_node *it = mdl_node_at(list, i, NULL);
        char what[48];
        snprintf(what, sizeof what, "materials[%zu]", i);
        if (mdl_node_get_kind(it) == MDL_NODE_SCALAR) {
            const char *nm = mdl_node_text(it);
            mdl_node *mats = mdl_node_child(mdl_cfg_root(P->mcfg), "materials");
            mdl_node *def = mdl_node_child(mats, nm);
            if (!def) {
                char known[512] = "";
                size_t len = 0;
                for (size_t k = 0; k < mdl_node_len(mats) && len < sizeof known - 70; k++) {
                    const char *kn;
                    mdl_node_at(mats, k, &kn);
                    len += (size_t)snprintf(known + len, sizeof known - len, "%s%s",
                                            k ? ", " : "", kn);
                }
                return fail_at(P, it, MDL_E_INPUT, "%s: material '%s' is not in %s (known: %s)",
                               what, nm, mdl_cfg_name(P->mcfg), known);
            }
            if ((rc = add_material(P, def, nm, nm))) return rc;
        } else {
            const char *nm;
            if ((rc = need_map(P, it, what)) ||
                (rc = mdl_node_get_string(P->m, it, "name", NULL, &nm)))
                return rc;
            if ((rc = add_material(P, it, nm, what))) return rc;
        }
    }
    if (P->mcfg) {
        /* the other materials of the file are not loaded, so not read: mark them known */
        mdl_node *mats = mdl_node_child(mdl_cfg_root(P->mcfg), "materials");
        for (size_t k = 0; k < mdl_node_len(mats); k++) {
            const char *kn;
            mdl_node_at(mats, k, &kn);
            mdl_node_know(mats, kn);
        }
        mdl_node *pairs = mdl_node_child(mdl_cfg_root(P->mcfg), "interactions");
        if (pairs) {
            if ((rc = need_seq(P, pairs, "interactions"))) return rc;
            for (size_t i = 0; i < mdl_node_len(pairs); i++) {
                char what[48];
                snprintf(what, sizeof what, "interactions[%zu]", i);
                if ((rc = add_pair(P, mdl_node_at(pairs, i, NULL), what, 1))) return rc;
            }
        }
    }
    mdl_node *pairs = mdl_node_child(root, "interactions");
    if (pairs) {
        if ((rc = need_seq(P, pairs, "interactions"))) return rc;
        for (size_t i = 0; i < mdl_node_len(pairs); i++) {
            char what[48];
            snprintf(what, sizeof what, "interactions[%zu]", i);
            if ((rc = add_pair(P, mdl_node_at(pairs, i, NULL), what, 0))) return rc;
        }
    }
    return 0;
}

/* Pairs not given: an error when a particle material is involved, defaults otherwise. */
static int complete_pairs(parser *P, mdl_node *root)
{
    dem_ctx *d = P->c->dem;
    const int n = dem_material_count(d);
    for (int a = 0; a < n; a++)
        for (int b = a; b < n; b++) {
            if (P->pset[a][b]) continue;
            dem_material ma, mb;
            dem_material_get(d, a, &ma);
            dem_material_get(d, b, &mb);
            if (P->particle_mat[a] || P->particle_mat[b])
                return MDL_FAIL(P->m, MDL_E_INPUT, "%s:%d: materials: no interaction between "
                                "'%s' and '%s' (particles use %s): give it under interactions",
                                P->file, P->materials_line ? P->materials_line
                                                           : mdl_node_line(root),
                                ma.name, mb.name, P->particle_mat[a] ? ma.name : mb.name);
            dem_pair p = dem_pair_default();
            if (dem_pair_set(d, a, b, &p)) return dem_check(P, DEM_E_INPUT, root, "materials");
        }
    return 0;
}

/* ---- run ---- */

static const char *const run_keys[] = {
    "duration_s", "dt_s", "dt_fraction", "gravity", "gravity_m_s2", "threads", "seed",
    "max_impact_speed_m_s", "skin_m", "domain", "radius_range_m", "sort_every",
    "progress_every_s", "coarse_grain", "max_overlap_R", "max_energy_gain", "simd", NULL};
static const char *const domain_keys[] = {"lo_m", "hi_m", NULL};

static int read_run(parser *P, mdl_node *root)
{
    mdl_node *run = mdl_node_child(root, "run");
    if (!run) return fail_at(P, root, MDL_E_INPUT, "required key 'run' is missing");
    int rc;
    if ((rc = need_map(P, run, "run")) || (rc = unit_check(P, run, "run", run_keys))) return rc;
    dem_ctx *d = P->c->dem;
    mdl_dem_run *R = &P->c->run;
    double dt, frac, vmax, skin, prog;
    long threads, seed, sort;
    if ((rc = mdl_node_get_double(P->m, run, "duration_s", MDL_REQUIRED, 0.0, 1e9,
                                  &R->duration_s)) ||
        (rc = mdl_node_get_double(P->m, run, "coarse_grain", 1.0, 1.0, 100.0, &P->cg)))
        return rc;
    if (!(R->duration_s > 0))
        return fail_at(P, mdl_node_child(run, "duration_s"), MDL_E_INPUT,
                       "run.duration_s = %g: must be > 0", R->duration_s);
    if ((rc = mdl_node_get_double(P->m, run, "dt_s", 0.0, 0.0, 1.0, &dt)) ||
        (rc = dem_check(P, dem_ctx_set_dt(d, dt), mdl_node_child(run, "dt_s"), "run.dt_s")) ||
        (rc = mdl_node_get_double(P->m, run, "dt_fraction", 0.2, 1e-6, 100.0, &frac)) ||
        (rc = dem_check(P, dem_ctx_set_dt_fraction(d, frac), run, "run.dt_fraction")) ||
        (rc = mdl_node_get_double(P->m, run, "max_impact_speed_m_s", 5.0, 1e-9, 1e6, &vmax)) ||
        (rc = dem_check(P, dem_ctx_set_max_impact_speed(d, vmax), run,
                        "run.max_impact_speed_m_s")) ||
        (rc = mdl_node_get_double(P->m, run, "skin_m", 0.0, 0.0, 1e3, &skin)) ||
        (rc = dem_check(P, dem_ctx_set_skin(d, skin * P->cg), run, "run.skin_m")) ||
        (rc = mdl_node_get_int(P->m, run, "threads", 1, 0, 1, 256, &threads)) ||
        (rc = dem_check(P, dem_ctx_set_threads(d, (int)threads), run, "run.threads")) ||
        (rc = mdl_node_get_int(P->m, run, "seed", 1, 0, 0, 2147483647L, &seed)) ||
        (rc = dem_check(P, dem_ctx_set_seed(d, (unsigned long)seed), run, "run.seed")) ||
        (rc = mdl_node_get_int(P->m, run, "sort_every", 1, 0, 0, 1000000, &sort)) ||
        (rc = dem_check(P, dem_ctx_set_sort_every(d, (int)sort), run, "run.sort_every")) ||
        (rc = mdl_node_get_double(P->m, run, "progress_every_s", 10.0, 0.0, 1e6, &prog)))
        return rc;
    R->progress_every_s = prog;
    const char *simd = "auto";
    if ((rc = mdl_node_get_string(P->m, run, "simd", "auto", &simd)) ||
        (rc = dem_check(P, dem_ctx_set_simd(d, simd), mdl_node_child(run, "simd"), "run.simd")))
        return rc;
    P->vmax = vmax;
    /* A sphere half a radius inside a part is no contact the step resolves (a step too long
     * for the loads, e.g. gravity 1e8 times the earth's): the run stops there. */
    if ((rc = mdl_node_get_double(P->m, run, "max_overlap_R", 0.5, 0.0, 2.0,
                                  &R->max_overlap_R)))
        return rc;
    {
        mdl_node *k = mdl_node_child(run, "max_overlap_R");
        R->max_overlap_line = k ? mdl_node_line(k) : 0;
    }
    /* Energy the integration creates (a pinched sphere rattling between parts): the contacts
     * burn it, so their summed loss outruns the balance's dissipation (mdl_dem_energy_gain) */
    if ((rc = mdl_node_get_double(P->m, run, "max_energy_gain", 3.0, 0.0, 1e6,
                                  &R->max_energy_gain)))
        return rc;
    {
        mdl_node *k = mdl_node_child(run, "max_energy_gain");
        R->max_energy_gain_line = k ? mdl_node_line(k) : 0;
    }
    /* where the step was set, for init's "unstable" message */
    mdl_node *kdt = mdl_node_child(run, "dt_s"), *kfr = mdl_node_child(run, "dt_fraction");
    snprintf(P->c->dt_key, sizeof P->c->dt_key, "%s", kdt && dt > 0 ? "run.dt_s"
                                                      : kfr ? "run.dt_fraction" : "run");
    P->c->dt_line = mdl_node_line(kdt && dt > 0 ? kdt : kfr ? kfr : run);
    mdl_node *gp = mdl_node_child(run, "gravity"), *gv = mdl_node_child(run, "gravity_m_s2");
    if (gp && gv)
        return fail_at(P, gv, MDL_E_INPUT, "run: give gravity (a preset) or gravity_m_s2, not "
                       "both");
    if (gp) {
        const char *name;
        if ((rc = mdl_node_get_string(P->m, run, "gravity", NULL, &name)) ||
            (rc = dem_check(P, dem_ctx_set_gravity_preset(d, name), gp, "run.gravity")))
            return rc;
    }
    if (gv) {
        double g[3];
        if ((rc = mdl_node_get_vec(P->m, run, "gravity_m_s2", 3, 1, g)) ||
            (rc = dem_check(P, dem_ctx_set_gravity(d, g), gv, "run.gravity_m_s2")))
            return rc;
    }
    mdl_node *dom = mdl_node_child(run, "domain");
    if (dom) {
        double lo[3], hi[3];
        if ((rc = need_map(P, dom, "run.domain")) ||
            (rc = unit_check(P, dom, "run.domain", domain_keys)) ||
            (rc = mdl_node_get_vec(P->m, dom, "lo_m", 3, 1, lo)) ||
            (rc = mdl_node_get_vec(P->m, dom, "hi_m", 3, 1, hi)) ||
            (rc = check_keys(P, dom, "run.domain", domain_keys)) ||
            (rc = dem_check(P, dem_ctx_set_domain(d, lo, hi), dom, "run.domain")))
            return rc;
    }
    mdl_node *rr = mdl_node_child(run, "radius_range_m");
    if (rr) {
        double r[2];
        if ((rc = mdl_node_get_vec(P->m, run, "radius_range_m", 2, 1, r))) return rc;
        r[0] *= P->cg; /* the range of the coarse-grained particles */
        r[1] *= P->cg;
        if ((rc = dem_check(P, dem_ctx_set_radius_range(d, r[0], r[1]), rr,
                            "run.radius_range_m")))
            return rc;
    }
    return check_keys(P, run, "run", run_keys);
}

/* ---- parts ---- */

/* Rotation taking local z onto the unit vector a (Rodrigues about z x a). Row-major. */
static void rot_z_to(const double a[3], double R[9])
{
    const double c = a[2];
    double k[3] = {-a[1], a[0], 0.0}; /* z x a */
    double s = sqrt(k[0] * k[0] + k[1] * k[1]);
    memset(R, 0, 9 * sizeof *R);
    if (s < 1e-15) {
        R[0] = 1;
        R[4] = c < 0 ? -1 : 1;
        R[8] = c < 0 ? -1 : 1;
        return;
    }
    k[0] /= s;
    k[1] /= s;
    const double K[9] = {0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0};
    double K2[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            K2[3 * i + j] = 0;
            for (int q = 0; q < 3; q++) K2[3 * i + j] += K[3 * i + q] * K[3 * q + j];
        }
    for (int i = 0; i < 9; i++) R[i] = (i % 4 == 0 ? 1.0 : 0.0) + s * K[i] + (1 - c) * K2[i];
}

static int read_parts(parser *P, mdl_node *root)
{
    mdl_node *list = mdl_node_child(root, "parts");
    if (!list) return 0;
    int rc;
    if ((rc = need_seq(P, list, "parts"))) return rc;
    dem_ctx *d = P->c->dem;
    for (size_t i = 0; i < mdl_node_len(list); i++) {
        mdl_node *it = mdl_node_at(list, i, NULL);
        char what[48];
        snprintf(what, sizeof what, "parts[%zu]", i);
        const char *type;
        int mat, part = -1;
        if ((rc = need_map(P, it, what)) ||
            (rc = mdl_node_get_string(P->m, it, "type", NULL, &type)) ||
            (rc = material_id(P, it, "material", what, &mat)))
            return rc;
        double pos[3] = {0, 0, 0}, R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
        int posed = 0;
        if (!strcmp(type, "plane")) {
            static const char *const k[] = {"type", "material", "point_m", "normal",
                                            "velocity_m_s", "angular_velocity_rad_s", NULL};
            double pt[3], nn[3];
            if ((rc = unit_check(P, it, what, k)) ||
                (rc = mdl_node_get_vec(P->m, it, "point_m", 3, 1, pt)) ||
                (rc = mdl_node_get_vec(P->m, it, "normal", 3, 1, nn)) ||
                (rc = check_keys(P, it, what, k)) ||
                (rc = dem_check(P, dem_part_create_plane(d, pt, nn, mat, &part), it, what)))
                return rc;
        } else if (!strcmp(type, "box")) {
            static const char *const k[] = {"type", "material", "lo_m", "hi_m", "velocity_m_s",
                                            "angular_velocity_rad_s", NULL};
            double lo[3], hi[3], he[3];
            if ((rc = unit_check(P, it, what, k)) ||
                (rc = mdl_node_get_vec(P->m, it, "lo_m", 3, 1, lo)) ||
                (rc = mdl_node_get_vec(P->m, it, "hi_m", 3, 1, hi)) ||
                (rc = check_keys(P, it, what, k)))
                return rc;
            for (int a = 0; a < 3; a++) {
                he[a] = 0.5 * (hi[a] - lo[a]);
                pos[a] = 0.5 * (hi[a] + lo[a]);
            }
            posed = 1;
            if ((rc = dem_check(P, dem_part_create_box(d, he, mat, &part), it, what))) return rc;
        } else if (!strcmp(type, "cylinder")) {
            static const char *const k[] = {"type", "material", "center_m", "axis", "radius_m",
                                            "length_m", "velocity_m_s",
                                            "angular_velocity_rad_s", NULL};
            double ax[3] = {0, 0, 1}, rad, len;
            if ((rc = unit_check(P, it, what, k)) ||
                (rc = mdl_node_get_vec(P->m, it, "center_m", 3, 1, pos)) ||
                (rc = mdl_node_get_vec(P->m, it, "axis", 3, 0, ax)) ||
                (rc = mdl_node_get_double(P->m, it, "radius_m", MDL_REQUIRED, 0, 1e6, &rad)) ||
                (rc = mdl_node_get_double(P->m, it, "length_m", MDL_REQUIRED, 0, 1e6, &len)) ||
                (rc = check_keys(P, it, what, k)))
                return rc;
            double an = sqrt(ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]);
            if (!(an > 0))
                return fail_at(P, mdl_node_child(it, "axis"), MDL_E_INPUT,
                               "%s.axis: must be non-zero", what);
            for (int a = 0; a < 3; a++) ax[a] /= an;
            rot_z_to(ax, R);
            posed = 1;
            if ((rc = dem_check(P, dem_part_create_cylinder(d, rad, len, mat, &part), it, what)))
                return rc;
        } else if (!strcmp(type, "stl")) {
            static const char *const k[] = {"type", "material", "file", "scale", "position_m",
                                            "velocity_m_s", "angular_velocity_rad_s", NULL};
            const char *file;
            double scale;
            if ((rc = unit_check(P, it, what, k)) ||
                (rc = mdl_node_get_string(P->m, it, "file", NULL, &file)) ||
                (rc = mdl_node_get_double(P->m, it, "scale", 1.0, 1e-12, 1e12, &scale)) ||
                (rc = mdl_node_get_vec(P->m, it, "position_m", 3, 0, pos)) ||
                (rc = check_keys(P, it, what, k)))
                return rc;
            char *path = path_join(P->c->base_dir, file);
            if (!path) return MDL_FAIL(P->m, MDL_E_NOMEM, "out of memory");
            rc = dem_part_load_stl(d, path, scale, mat, &part);
            free(path);
            if ((rc = dem_check(P, rc, mdl_node_child(it, "file"), what))) return rc;
            posed = 1;
        } else {
            return fail_at(P, mdl_node_child(it, "type"), MDL_E_INPUT, "%s.type: '%s' unknown "
                           "(known: plane, box, cylinder, stl)", what, type);
        }
        if (posed && (rc = dem_check(P, dem_part_set_pose(d, part, pos, R), it, what))) return rc;
        double v[3] = {0, 0, 0}, w[3] = {0, 0, 0};
        mdl_node *kv = mdl_node_child(it, "velocity_m_s");
        mdl_node *kw = mdl_node_child(it, "angular_velocity_rad_s");
        if (kv || kw) {
            if ((rc = mdl_node_get_vec(P->m, it, "velocity_m_s", 3, 0, v)) ||
                (rc = mdl_node_get_vec(P->m, it, "angular_velocity_rad_s", 3, 0, w)) ||
                (rc = dem_check(P, dem_part_set_velocity(d, part, v, w), it, what)))
                return rc;
        }
    }
    return 0;
}

/* ---- clump types ---- */

static const char *const clump_keys[] = {"material", "preset", "edge_m", "radius_m", "members",
                                         "grid", NULL};
static const char *const member_keys[] = {"offset_m", "radius_m", NULL};

/* `clumps:` maps a type name to {material, preset (with edge_m, radius_m) | members, grid}. */
static int read_clumps(parser *P, mdl_node *root)
{
    mdl_node *map = mdl_node_child(root, "clumps");
    if (!map) return 0;
    int rc;
    if ((rc = need_map(P, map, "clumps"))) return rc;
    for (size_t i = 0; i < mdl_node_len(map); i++) {
        const char *name;
        mdl_node *def = mdl_node_at(map, i, &name);
        char what[96];
        snprintf(what, sizeof what, "clumps.%s", name);
        int mat;
        if ((rc = need_map(P, def, what)) || (rc = unit_check(P, def, what, clump_keys)) ||
            (rc = material_id(P, def, "material", what, &mat)))
            return rc;
        mdl_node *pre = mdl_node_child(def, "preset"), *mem = mdl_node_child(def, "members");
        if (!pre == !mem)
            return fail_at(P, def, MDL_E_INPUT, "%s: give either preset or members", what);
        double o[DEM_CLUMP_MAX_MEMBERS][3], r[DEM_CLUMP_MAX_MEMBERS];
        size_t n = 0;
        if (pre) {
            const char *pn;
            double edge, rad;
            if ((rc = mdl_node_get_string(P->m, def, "preset", NULL, &pn)) ||
                (rc = mdl_node_get_double(P->m, def, "edge_m", 0.0, 0.0, 1e3, &edge)) ||
                (rc = mdl_node_get_double(P->m, def, "radius_m", 0.0, 0.0, 1e3, &rad)))
                return rc;
            const int cube = !strcmp(pn, "cube8");
            if (cube && !(edge > 0))
                return fail_at(P, def, MDL_E_INPUT, "%s.edge_m: required for preset cube8 "
                               "(edge of the cube, > 0)", what);
            if (!cube && (mdl_node_child(def, "edge_m") || mdl_node_child(def, "radius_m")))
                return fail_at(P, mdl_node_child(def, "edge_m") ? mdl_node_child(def, "edge_m")
                                                                : mdl_node_child(def, "radius_m"),
                               MDL_E_INPUT, "%s: preset '%s' has fixed dimensions (edge_m and "
                               "radius_m are for cube8)", what, pn);
            if (dem_clump_preset(pn, edge, rad, o, r, DEM_CLUMP_MAX_MEMBERS, &n)) {
                const char *const *k = dem_clump_presets();
                int known = 0;
                for (size_t q = 0; k[q]; q++) known |= !strcmp(k[q], pn);
                if (!known)
                    return fail_at(P, pre, MDL_E_INPUT, "%s.preset: '%s' unknown (known: cube8, "
                                   "grit_5x5x8, grit_10x10x14)", what, pn);
                return fail_at(P, mdl_node_child(def, "radius_m"), MDL_E_INPUT,
                               "%s.radius_m = %g: must be <= edge_m/2 = %g", what, rad,
                               0.5 * edge);
            }
        } else {
            if ((rc = need_seq(P, mem, "members"))) return rc;
            n = mdl_node_len(mem);
            if (n < 1 || n > DEM_CLUMP_MAX_MEMBERS)
                return fail_at(P, mem, MDL_E_INPUT, "%s.members: %zu members, need 1..%d", what,
                               n, DEM_CLUMP_MAX_MEMBERS);
            for (size_t k = 0; k < n; k++) {
                mdl_node *it = mdl_node_at(mem, k, NULL);
                char w2[128];
                snprintf(w2, sizeof w2, "%s.members[%zu]", what, k);
                if ((rc = need_map(P, it, w2)) || (rc = unit_check(P, it, w2, member_keys)) ||
                    (rc = mdl_node_get_vec(P->m, it, "offset_m", 3, 1, o[k])) ||
                    (rc = mdl_node_get_double(P->m, it, "radius_m", MDL_REQUIRED, 1e-9, 1e3,
                                              &r[k])) ||
                    (rc = check_keys(P, it, w2, member_keys)))
                    return rc;
            }
        }
        for (size_t k = 0; k < n; k++) { /* coarse graining: the grain x cg */
            for (int q = 0; q < 3; q++) o[k][q] *= P->cg;
            r[k] *= P->cg;
        }
        long grid;
        if ((rc = mdl_node_get_int(P->m, def, "grid", 0, 0, 0, 20000, &grid)) ||
            (rc = check_keys(P, def, what, clump_keys)))
            return rc;
        dem_clump_template t = {.name = name, .n = n, .offset_m = (const double(*)[3])o,
                                .radius_m = r, .material = mat, .grid = (int)grid};
        if ((rc = dem_check(P, dem_clump_type_add(P->c->dem, &t, NULL), def, what))) return rc;
        if (mat < MAX_MAT) P->particle_mat[mat] = 1;
    }
    return 0;
}

static const char *const body_keys[] = {"clump", "position_m", "orientation", "velocity_m_s",
                                        "spin_rad_s", NULL};

/* An explicit clump body in `particles`: {clump, position_m (centre of mass), orientation
 * [w, x, y, z], velocity_m_s, spin_rad_s}. */
static int read_body(parser *P, mdl_node *it, const char *what)
{
    int rc;
    const char *cn;
    dem_clump c = {.q = {1, 0, 0, 0}};
    if ((rc = unit_check(P, it, what, body_keys)) ||
        (rc = mdl_node_get_string(P->m, it, "clump", NULL, &cn)))
        return rc;
    if (dem_clump_type_find(P->c->dem, cn, &c.type))
        return dem_check(P, DEM_E_INPUT, mdl_node_child(it, "clump"), what);
    if ((rc = mdl_node_get_vec(P->m, it, "position_m", 3, 1, c.x_m)) ||
        (rc = mdl_node_get_vec(P->m, it, "orientation", 4, 0, c.q)) ||
        (rc = mdl_node_get_vec(P->m, it, "velocity_m_s", 3, 0, c.v_m_s)) ||
        (rc = speed_check(P, it, what, c.v_m_s)) ||
        (rc = mdl_node_get_vec(P->m, it, "spin_rad_s", 3, 0, c.w_rad_s)) ||
        (rc = check_keys(P, it, what, body_keys)))
        return rc;
    mdl_node *qn = mdl_node_child(it, "orientation");
    return dem_check(P, dem_clump_add(P->c->dem, &c, 1, NULL), qn ? qn : it, what);
}

/* ---- explicit particles ---- */

static const char *const particle_keys[] = {"position_m", "velocity_m_s", "spin_rad_s",
                                            "radius_m", "material", NULL};

static int read_particles(parser *P, mdl_node *root)
{
    mdl_node *list = mdl_node_child(root, "particles");
    if (!list) return 0;
    int rc;
    if ((rc = need_seq(P, list, "particles"))) return rc;
    for (size_t i = 0; i < mdl_node_len(list); i++) {
        mdl_node *it = mdl_node_at(list, i, NULL);
        char what[48];
        snprintf(what, sizeof what, "particles[%zu]", i);
        dem_particle p;
        memset(&p, 0, sizeof p);
        if ((rc = need_map(P, it, what))) return rc;
        if (mdl_node_child(it, "clump")) {
            if ((rc = read_body(P, it, what))) return rc;
            continue;
        }
        if ((rc = unit_check(P, it, what, particle_keys)) ||
            (rc = mdl_node_get_vec(P->m, it, "position_m", 3, 1, p.x_m)) ||
            (rc = mdl_node_get_vec(P->m, it, "velocity_m_s", 3, 0, p.v_m_s)) ||
            (rc = speed_check(P, it, what, p.v_m_s)) ||
            (rc = mdl_node_get_vec(P->m, it, "spin_rad_s", 3, 0, p.w_rad_s)) ||
            (rc = mdl_node_get_double(P->m, it, "radius_m", MDL_REQUIRED, 1e-9, 1e3,
                                      &p.radius_m)) ||
            (rc = material_id(P, it, "material", what, &p.material)) ||
            (rc = check_keys(P, it, what, particle_keys)) ||
            ((p.radius_m *= P->cg), 0) || /* coarse graining: the sphere x cg in place */
            (rc = dem_check(P, dem_particle_add(P->c->dem, &p, 1, NULL), it, what)))
            return rc;
        if (p.material < MAX_MAT) P->particle_mat[p.material] = 1;
    }
    return 0;
}

/* ---- inserters ---- */

static const char *const radius_keys[] = {"distribution", "radius_m", "min_m", "max_m",
                                          "mean_m", "sd_m", "radii_m", "mass_fraction", NULL};

/* A list of numbers of any length 1..max. */
static int read_list(parser *P, mdl_node *map, const char *key, double *out, size_t max,
                     size_t *n)
{
    mdl_node *l = mdl_node_child(map, key);
    if (!l) return fail_at(P, map, MDL_E_INPUT, "required key '%s' is missing", key);
    if (mdl_node_get_kind(l) != MDL_NODE_SEQ || mdl_node_len(l) < 1 || mdl_node_len(l) > max)
        return fail_at(P, l, MDL_E_INPUT, "%s: expected a list of 1..%zu numbers", key, max);
    *n = mdl_node_len(l);
    for (size_t i = 0; i < *n; i++) {
        int rc = mdl_node_as_double(P->m, mdl_node_at(l, i, NULL), key, &out[i]);
        if (rc) return rc;
    }
    return 0;
}

static int read_radius(parser *P, mdl_node *rad, const char *what, dem_size_dist *s,
                       double *radii, double *frac)
{
    int rc;
    char w[64];
    snprintf(w, sizeof w, "%s.radius", what);
    if ((rc = need_map(P, rad, w)) || (rc = unit_check(P, rad, w, radius_keys)) ||
        (rc = mdl_node_get_string(P->m, rad, "distribution", "constant", &s->type)))
        return rc;
    if (!strcmp(s->type, "constant")) {
        rc = mdl_node_get_double(P->m, rad, "radius_m", MDL_REQUIRED, 0, 1e3, &s->radius_m);
    } else if (!strcmp(s->type, "uniform")) {
        if (!(rc = mdl_node_get_double(P->m, rad, "min_m", MDL_REQUIRED, 0, 1e3, &s->min_m)))
            rc = mdl_node_get_double(P->m, rad, "max_m", MDL_REQUIRED, 0, 1e3, &s->max_m);
    } else if (!strcmp(s->type, "normal")) {
        if (!(rc = mdl_node_get_double(P->m, rad, "mean_m", MDL_REQUIRED, 0, 1e3, &s->mean_m)) &&
            !(rc = mdl_node_get_double(P->m, rad, "sd_m", MDL_REQUIRED, 0, 1e3, &s->sd_m)) &&
            !(rc = mdl_node_get_double(P->m, rad, "min_m", 0.0, 0, 1e3, &s->min_m)))
            rc = mdl_node_get_double(P->m, rad, "max_m", 0.0, 0, 1e3, &s->max_m);
    } else if (!strcmp(s->type, "table")) {
        size_t n1 = 0, n2 = 0;
        if (!(rc = read_list(P, rad, "radii_m", radii, 64, &n1)) &&
            !(rc = read_list(P, rad, "mass_fraction", frac, 64, &n2)) && n1 != n2)
            rc = fail_at(P, mdl_node_child(rad, "mass_fraction"), MDL_E_INPUT,
                         "%s.mass_fraction: %zu values for %zu radii_m", w, n2, n1);
        s->n = n1;
        s->radii_m = radii;
        s->mass_fraction = frac;
    } else {
        return fail_at(P, mdl_node_child(rad, "distribution"), MDL_E_INPUT,
                       "%s.distribution: '%s' unknown (known: constant, uniform, normal, table)",
                       w, s->type);
    }
    if (rc) return rc;
    /* coarse graining: every radius of the distribution x cg (number fractions unchanged) */
    s->radius_m *= P->cg;
    s->min_m *= P->cg;
    s->max_m *= P->cg;
    s->mean_m *= P->cg;
    s->sd_m *= P->cg;
    for (size_t k = 0; k < s->n; k++) radii[k] *= P->cg;
    double a, b;
    if ((rc = dem_check(P, dem_size_dist_get_range(P->c->dem, s, &a, &b, NULL), rad, w)))
        return rc;
    return check_keys(P, rad, w, radius_keys);
}

/* A particle count under coarse graining: the same mass in particles cg^3 times heavier. */
static long cg_count(const parser *P, long count)
{
    if (P->cg == 1.0 || count <= 0) return count;
    long n = lround((double)count / (P->cg * P->cg * P->cg));
    return n > 0 ? n : 1;
}

static const char *const clump_ins_keys[] = {"name", "type", "clump", "mass_fraction", "count",
                                             "velocity_m_s", "spin_rad_s", "max_attempts",
                                             "lo_m", "hi_m", "base_m", "axis", "radius_m",
                                             "length_m", "count_per_s", "mass_rate_kg_s",
                                             "duration_s", "start_s", NULL};

/* An inserter entry with `clump: <type>`: random bodies in a box or cylinder, all at once, at
 * a count rate or at a mass rate (the sphere inserters' schedule keys), orientations uniform
 * from the run's seed (dem_clump_insert_add). */
static int read_clump_insert(parser *P, mdl_node *it, const char *what, const char **name_out)
{
    int rc;
    dem_clump_insert_spec sp;
    memset(&sp, 0, sizeof sp);
    const char *cn, *name;
    static const char *const sphere_only[] = {"material", "radius", "velocity_spread_m_s",
                                              "corner_m", NULL};
    for (size_t k = 0; sphere_only[k]; k++)
        if (mdl_node_child(it, sphere_only[k]))
            return fail_at(P, mdl_node_child(it, sphere_only[k]), MDL_E_INPUT,
                           "%s.%s: not for a clump inserter (the clump type gives material and "
                           "sizes: keys %s)", what, sphere_only[k],
                           "name, type, clump, mass_fraction, count, count_per_s, "
                           "mass_rate_kg_s, duration_s, start_s, velocity_m_s, spin_rad_s, "
                           "max_attempts and the region's");
    if ((rc = unit_check(P, it, what, clump_ins_keys)) ||
        (rc = mdl_node_get_string(P->m, it, "name", what, &name)) ||
        (rc = mdl_node_get_string(P->m, it, "type", NULL, &sp.region.type)))
        return rc;
    mdl_node *cl = mdl_node_child(it, "clump");
    int types[DEM_CLUMP_MAX_TYPES_PER_INSERT];
    double frac[DEM_CLUMP_MAX_TYPES_PER_INSERT];
    if (mdl_node_get_kind(cl) == MDL_NODE_SEQ) {
        /* a size (type) distribution: clump: [a, b], mass_fraction: [fa, fb] */
        const size_t nt = mdl_node_len(cl);
        size_t nf = 0;
        if (nt < 1 || nt > DEM_CLUMP_MAX_TYPES_PER_INSERT)
            return fail_at(P, cl, MDL_E_INPUT, "%s.clump: %zu types, need 1..%d", what, nt,
                           DEM_CLUMP_MAX_TYPES_PER_INSERT);
        for (size_t k = 0; k < nt; k++) {
            const char *tn = mdl_node_text(mdl_node_at(cl, k, NULL));
            if (!tn) return fail_at(P, cl, MDL_E_INPUT, "%s.clump: names must be strings", what);
            if (dem_clump_type_find(P->c->dem, tn, &types[k])) return dem_check(P, DEM_E_INPUT, cl, what);
        }
        if ((rc = read_list(P, it, "mass_fraction", frac, DEM_CLUMP_MAX_TYPES_PER_INSERT, &nf)))
            return rc;
        if (nf != nt)
            return fail_at(P, mdl_node_child(it, "mass_fraction"), MDL_E_INPUT,
                           "%s.mass_fraction: %zu values for %zu clump types", what, nf, nt);
        sp.n_types = nt;
        sp.types = types;
        sp.mass_fraction = frac;
    } else {
        if ((rc = mdl_node_get_string(P->m, it, "clump", NULL, &cn))) return rc;
        if (dem_clump_type_find(P->c->dem, cn, &sp.type)) return dem_check(P, DEM_E_INPUT, cl, what);
        if (mdl_node_child(it, "mass_fraction"))
            return fail_at(P, mdl_node_child(it, "mass_fraction"), MDL_E_INPUT,
                           "%s.mass_fraction: only with a list of clump types", what);
    }
    dem_region *g = &sp.region;
    if (!strcmp(g->type, "box")) {
        if ((rc = mdl_node_get_vec(P->m, it, "lo_m", 3, 1, g->lo_m)) ||
            (rc = mdl_node_get_vec(P->m, it, "hi_m", 3, 1, g->hi_m)))
            return rc;
    } else if (!strcmp(g->type, "cylinder")) {
        g->axis[2] = 1.0;
        if ((rc = mdl_node_get_vec(P->m, it, "base_m", 3, 1, g->base_m)) ||
            (rc = mdl_node_get_vec(P->m, it, "axis", 3, 0, g->axis)) ||
            (rc = mdl_node_get_double(P->m, it, "radius_m", MDL_REQUIRED, 0, 1e6, &g->radius_m)) ||
            (rc = mdl_node_get_double(P->m, it, "length_m", MDL_REQUIRED, 0, 1e6, &g->length_m)))
            return rc;
    } else {
        return fail_at(P, mdl_node_child(it, "type"), MDL_E_INPUT, "%s.type: '%s' unknown for a "
                       "clump inserter (known: box, cylinder)", what, g->type);
    }
    long count, attempts;
    double dur;
    if ((rc = mdl_node_get_double(P->m, it, "mass_rate_kg_s", 0.0, 0.0, 1e9,
                                  &sp.mass_rate_kg_s)) ||
        (rc = mdl_node_get_int(P->m, it, "count", 0, sp.mass_rate_kg_s > 0 ? 0 : 1,
                               sp.mass_rate_kg_s > 0 ? 0 : 1, 1000000000L, &count)) ||
        (rc = mdl_node_get_double(P->m, it, "count_per_s", 0.0, 0.0, 1e12, &sp.count_per_s)) ||
        (rc = mdl_node_get_double(P->m, it, "duration_s", INFINITY, 0.0, INFINITY, &dur)) ||
        (rc = mdl_node_get_double(P->m, it, "start_s", 0.0, 0.0, 1e9, &sp.start_s)) ||
        (rc = mdl_node_get_vec(P->m, it, "velocity_m_s", 3, 0, sp.v_m_s)) ||
        (rc = speed_check(P, it, what, sp.v_m_s)) ||
        (rc = mdl_node_get_vec(P->m, it, "spin_rad_s", 3, 0, sp.w_rad_s)) ||
        (rc = mdl_node_get_int(P->m, it, "max_attempts", 1000, 0, 1, 100000000L, &attempts)) ||
        (rc = check_keys(P, it, what, clump_ins_keys)))
        return rc;
    sp.name = name;
    sp.count = cg_count(P, count);
    sp.count_per_s /= P->cg * P->cg * P->cg; /* coarse graining: the same mass rate */
    sp.duration_s = isinf(dur) ? 0.0 : dur;  /* dem: 0 = to the end of the run */
    sp.max_attempts = (int)attempts;
    *name_out = name;
    return dem_check(P, dem_clump_insert_add(P->c->dem, &sp, NULL), it, what);
}

static int read_inserts(parser *P, mdl_node *root)
{
    mdl_node *list = mdl_node_child(root, "insert");
    if (!list) return 0;
    int rc;
    if ((rc = need_seq(P, list, "insert"))) return rc;
    const size_t n = mdl_node_len(list);
    P->c->ins_lines = calloc(n ? n : 1, sizeof *P->c->ins_lines);
    if (!P->c->ins_lines) return MDL_FAIL(P->m, MDL_E_NOMEM, "out of memory");
    for (size_t i = 0; i < n; i++) {
        mdl_node *it = mdl_node_at(list, i, NULL);
        char what[48];
        snprintf(what, sizeof what, "insert[%zu]", i);
        if ((rc = need_map(P, it, what))) return rc;
        if (mdl_node_child(it, "clump")) {
            const char *cname = what;
            if ((rc = read_clump_insert(P, it, what, &cname))) return rc;
            snprintf(P->c->ins_lines[i].name, sizeof P->c->ins_lines[i].name, "%s", cname);
            P->c->ins_lines[i].line = mdl_node_line(it);
            P->c->n_ins = (int)i + 1;
            continue;
        }
        dem_insert_spec sp = dem_insert_spec_default();
        const char *name;
        double radii[64], frac[64];
        long count, attempts;
        if ((rc = mdl_node_get_string(P->m, it, "name", what, &name)) ||
            (rc = mdl_node_get_string(P->m, it, "type", NULL, &sp.region.type)) ||
            (rc = material_id(P, it, "material", what, &sp.material)))
            return rc;
        sp.name = name;
        const char *common[] = {"name", "type", "material", "count", "count_per_s",
                                "mass_rate_kg_s", "duration_s", "start_s", "radius",
                                "velocity_m_s", "velocity_spread_m_s", "spin_rad_s",
                                "max_attempts", NULL, NULL, NULL, NULL, NULL};
        size_t nc = 13;
        dem_region *g = &sp.region;
        if (!strcmp(g->type, "box")) {
            common[nc++] = "lo_m";
            common[nc++] = "hi_m";
        } else if (!strcmp(g->type, "cylinder")) {
            common[nc++] = "base_m";
            common[nc++] = "axis";
            common[nc++] = "radius_m";
            common[nc++] = "length_m";
        } else if (!strcmp(g->type, "rectangle")) {
            common[nc++] = "corner_m";
            common[nc++] = "edge1_m";
            common[nc++] = "edge2_m";
        }
        if ((rc = unit_check(P, it, what, common))) return rc;
        if (!strcmp(g->type, "box")) {
            if ((rc = mdl_node_get_vec(P->m, it, "lo_m", 3, 1, g->lo_m)) ||
                (rc = mdl_node_get_vec(P->m, it, "hi_m", 3, 1, g->hi_m)))
                return rc;
        } else if (!strcmp(g->type, "cylinder")) {
            g->axis[2] = 1.0;
            if ((rc = mdl_node_get_vec(P->m, it, "base_m", 3, 1, g->base_m)) ||
                (rc = mdl_node_get_vec(P->m, it, "axis", 3, 0, g->axis)) ||
                (rc = mdl_node_get_double(P->m, it, "radius_m", MDL_REQUIRED, 0, 1e6,
                                          &g->radius_m)) ||
                (rc = mdl_node_get_double(P->m, it, "length_m", MDL_REQUIRED, 0, 1e6,
                                          &g->length_m)))
                return rc;
        } else if (!strcmp(g->type, "rectangle")) {
            if ((rc = mdl_node_get_vec(P->m, it, "corner_m", 3, 1, g->corner_m)) ||
                (rc = mdl_node_get_vec(P->m, it, "edge1_m", 3, 1, g->edge1_m)) ||
                (rc = mdl_node_get_vec(P->m, it, "edge2_m", 3, 1, g->edge2_m)))
                return rc;
        } else {
            return fail_at(P, mdl_node_child(it, "type"), MDL_E_INPUT, "%s.type: '%s' unknown "
                           "(known: box, cylinder, rectangle)", what, g->type);
        }
        mdl_node *rad = mdl_node_child(it, "radius");
        if (!rad) return fail_at(P, it, MDL_E_INPUT, "%s: required key 'radius' is missing "
                                 "(e.g. radius: {distribution: constant, radius_m: 0.003})",
                                 what);
        if ((rc = read_radius(P, rad, what, &sp.size, radii, frac))) return rc;
        if ((rc = mdl_node_get_int(P->m, it, "count", 0, 0, 0, 1000000000L, &count)) ||
            (rc = mdl_node_get_double(P->m, it, "count_per_s", 0.0, 0.0, 1e12, &sp.count_per_s)) ||
            (rc = mdl_node_get_double(P->m, it, "mass_rate_kg_s", 0.0, 0.0, 1e9,
                                      &sp.mass_rate_kg_s)) ||
            (rc = mdl_node_get_double(P->m, it, "duration_s", INFINITY, 0.0, INFINITY,
                                      &sp.duration_s)) ||
            (rc = mdl_node_get_double(P->m, it, "start_s", 0.0, 0.0, 1e9, &sp.start_s)) ||
            (rc = mdl_node_get_vec(P->m, it, "velocity_m_s", 3, 0, sp.v_m_s)) ||
            (rc = speed_check(P, it, what, sp.v_m_s)) ||
            (rc = mdl_node_get_double(P->m, it, "velocity_spread_m_s", 0.0, 0.0, 1e6,
                                      &sp.v_spread_m_s)) ||
            (rc = mdl_node_get_vec(P->m, it, "spin_rad_s", 3, 0, sp.w_rad_s)) ||
            (rc = mdl_node_get_int(P->m, it, "max_attempts", 1000, 0, 1, 100000000L, &attempts)))
            return rc;
        sp.count = cg_count(P, count);
        sp.count_per_s /= P->cg * P->cg * P->cg;
        sp.max_attempts = (int)attempts;
        if ((rc = check_keys(P, it, what, common))) return rc;
        if ((rc = dem_check(P, dem_insert_add(P->c->dem, &sp, NULL), it, what))) return rc;
        snprintf(P->c->ins_lines[i].name, sizeof P->c->ins_lines[i].name, "%s", name);
        P->c->ins_lines[i].line = mdl_node_line(it);
        P->c->n_ins = (int)i + 1;
        if (sp.material < MAX_MAT) P->particle_mat[sp.material] = 1;
    }
    return 0;
}

/* ---- output ---- */

static const char *const output_keys[] = {"prefix", "snapshot_every_s", "restart_every_s",
                                          "part_loads_every_s", "log_every_s", "log_particles",
                                          "log_format", NULL};

static int read_output(parser *P, mdl_node *root)
{
    mdl_node *o = mdl_node_child(root, "output");
    if (!o) return 0;
    int rc;
    mdl_dem_run *R = &P->c->run;
    const char *prefix, *fmt;
    if ((rc = need_map(P, o, "output")) || (rc = unit_check(P, o, "output", output_keys)) ||
        (rc = mdl_node_get_string(P->m, o, "prefix", NULL, &prefix)) ||
        (rc = mdl_node_get_double(P->m, o, "snapshot_every_s", 0.0, 0.0, 1e9,
                                  &R->snapshot_every_s)) ||
        (rc = mdl_node_get_double(P->m, o, "restart_every_s", 0.0, 0.0, 1e9,
                                  &R->restart_every_s)) ||
        (rc = mdl_node_get_double(P->m, o, "part_loads_every_s", 0.0, 0.0, 1e9,
                                  &R->part_loads_every_s)) ||
        (rc = mdl_node_get_double(P->m, o, "log_every_s", 0.0, 0.0, 1e9, &R->log_every_s)) ||
        (rc = mdl_node_get_string(P->m, o, "log_format", "hdf5", &fmt)))
        return rc;
    if (strcmp(fmt, "hdf5") && strcmp(fmt, "csv"))
        return fail_at(P, mdl_node_child(o, "log_format"), MDL_E_INPUT,
                       "output.log_format: '%s' unknown (known: hdf5, csv)", fmt);
    R->log_csv = !strcmp(fmt, "csv");
    mdl_node *k;
    R->snapshot_line = (k = mdl_node_child(o, "snapshot_every_s")) ? mdl_node_line(k) : 0;
    R->restart_line = (k = mdl_node_child(o, "restart_every_s")) ? mdl_node_line(k) : 0;
    R->part_loads_line = (k = mdl_node_child(o, "part_loads_every_s")) ? mdl_node_line(k) : 0;
    R->log_line = (k = mdl_node_child(o, "log_every_s")) ? mdl_node_line(k) : 0;
    if (!*prefix) return fail_at(P, o, MDL_E_INPUT, "output.prefix: must not be empty");
    if (!(P->c->prefix = path_join(P->c->base_dir, prefix)))
        return MDL_FAIL(P->m, MDL_E_NOMEM, "out of memory");
    R->output_prefix = P->c->prefix;
    mdl_node *ids = mdl_node_child(o, "log_particles");
    if (ids) {
        if ((rc = need_seq(P, ids, "output.log_particles"))) return rc;
        size_t n = mdl_node_len(ids);
        P->c->ids = calloc(n ? n : 1, sizeof *P->c->ids);
        if (!P->c->ids) return MDL_FAIL(P->m, MDL_E_NOMEM, "out of memory");
        for (size_t i = 0; i < n; i++) {
            double v;
            mdl_node *e = mdl_node_at(ids, i, NULL);
            if ((rc = mdl_node_as_double(P->m, e, "output.log_particles", &v))) return rc;
            if (!(v >= 1) || v != floor(v))
                return fail_at(P, e, MDL_E_INPUT, "output.log_particles[%zu] = %g: particle ids "
                               "are integers >= 1", i, v);
            P->c->ids[i] = (int64_t)v;
        }
        R->n_log_particles = n;
        R->log_particles = P->c->ids;
        if (n && !(R->log_every_s > 0))
            return fail_at(P, ids, MDL_E_INPUT, "output.log_particles: needs log_every_s > 0");
    }
    return check_keys(P, o, "output", output_keys);
}

/* ---- the case ---- */

static const char *const top_keys[] = {"elevsim", "materials_file", "materials", "interactions",
                                       "run", "parts", "clumps", "particles", "insert", "output",
                                       NULL};

static int build(parser *P, mdl_cfg *cfg)
{
    mdl_node *root = mdl_cfg_root(cfg);
    const char *tag;
    int rc;
    if ((rc = unit_check(P, root, "", top_keys)) ||
        (rc = mdl_node_get_string(P->m, root, "elevsim", NULL, &tag)))
        return rc;
    if (strcmp(tag, CASE_TAG))
        return fail_at(P, mdl_node_child(root, "elevsim"), MDL_E_INPUT,
                       "elevsim: '%s': this reader knows '%s'", tag, CASE_TAG);
    if ((rc = dem_ctx_create(&P->c->dem)))
        return MDL_FAIL(P->m, rc, "%s: cannot create the DEM solver (%s)", P->file,
                        dem_strerror(rc));
    if ((rc = read_materials(P, root)) || (rc = read_run(P, root)) ||
        (rc = read_parts(P, root)) || (rc = read_clumps(P, root)) ||
        (rc = read_particles(P, root)) ||
        (rc = read_inserts(P, root)) || (rc = read_output(P, root)) ||
        (rc = complete_pairs(P, root)))
        return rc;
    if (!mdl_node_child(root, "particles") && !mdl_node_child(root, "insert"))
        return fail_at(P, root, MDL_E_INPUT, "the case has neither particles nor insert");
    return check_keys(P, root, "", top_keys);
}

static int open_common(mdl_ctx *m, const char *name, mdl_cfg *cfg, const char *base_dir,
                       mdl_dem_case **out)
{
    mdl_dem_case *c = calloc(1, sizeof *c);
    if (!c) {
        mdl_cfg_close(&cfg);
        return MDL_FAIL(m, MDL_E_NOMEM, "%s: out of memory", name);
    }
    c->name = strdup(name);
    c->base_dir = strdup(base_dir ? base_dir : ".");
    c->run.case_file = c->name;
    parser P;
    memset(&P, 0, sizeof P);
    P.m = m;
    P.c = c;
    P.file = name;
    int rc = (!c->name || !c->base_dir) ? MDL_FAIL(m, MDL_E_NOMEM, "%s: out of memory", name)
                                        : build(&P, cfg);
    mdl_cfg_close(&P.mcfg);
    mdl_cfg_close(&cfg);
    if (rc) {
        mdl_dem_case_close(&c);
        return rc;
    }
    *out = c;
    return MDL_OK;
}

int mdl_dem_case_open(mdl_ctx *m, const char *path, mdl_dem_case **out)
{
    *out = NULL;
    mdl_cfg *cfg;
    int rc = mdl_cfg_open(m, path, &cfg);
    if (rc) return rc;
    char *dir = strdup(path);
    if (!dir) {
        mdl_cfg_close(&cfg);
        return MDL_FAIL(m, MDL_E_NOMEM, "%s: out of memory", path);
    }
    char *slash = strrchr(dir, '/');
    if (slash) *slash = '\0';
    rc = open_common(m, path, cfg, slash ? (*dir ? dir : "/") : ".", out);
    free(dir);
    return rc;
}

int mdl_dem_case_open_string(mdl_ctx *m, const char *name, const char *text,
                             const char *base_dir, mdl_dem_case **out)
{
    *out = NULL;
    mdl_cfg *cfg;
    int rc = mdl_cfg_open_string(m, name, text, &cfg);
    if (rc) return rc;
    return open_common(m, name, cfg, base_dir, out);
}

void mdl_dem_case_close(mdl_dem_case **pc)
{
    if (!pc || !*pc) return;
    mdl_dem_case *c = *pc;
    dem_ctx_free(&c->dem);
    free(c->name);
    free(c->base_dir);
    free(c->prefix);
    free(c->ids);
    free(c->ins_lines);
    free(c);
    *pc = NULL;
}

dem_ctx *mdl_dem_case_get_ctx(const mdl_dem_case *c) { return c->dem; }
const mdl_dem_run *mdl_dem_case_get_run(const mdl_dem_case *c) { return &c->run; }
const char *mdl_dem_case_get_name(const mdl_dem_case *c) { return c->name; }

int mdl_dem_run_check_intervals(mdl_ctx *m, const mdl_dem_run *R, double dt)
{
    const struct {
        const char *key;
        double every;
        int line;
    } iv[] = {{"snapshot_every_s", R->snapshot_every_s, R->snapshot_line},
              {"restart_every_s", R->restart_every_s, R->restart_line},
              {"part_loads_every_s", R->part_loads_every_s, R->part_loads_line},
              {"log_every_s", R->log_every_s, R->log_line}};
    for (size_t i = 0; i < sizeof iv / sizeof *iv; i++)
        if (iv[i].every > 0 && iv[i].every < dt)
            return MDL_FAIL(m, MDL_E_INPUT, "%s:%d: output.%s = %g s: shorter than the time step "
                            "dt = %g s (an output is written at most once a step: give 0 for "
                            "none or at least dt)", R->case_file ? R->case_file : "case",
                            iv[i].line, iv[i].key, iv[i].every, dt);
    return MDL_OK;
}

int mdl_dem_case_init(mdl_ctx *m, mdl_dem_case *c)
{
    int rc = dem_ctx_init(c->dem);
    if (!rc) {
        /* an inserter that could place none of its particles (its region inside a part, or
         * full) would leave a run without the material the case asks for */
        for (int i = 0; i < dem_insert_count(c->dem) && i < c->n_ins; i++) {
            dem_insert_stats st;
            if (dem_insert_get_stats(c->dem, i, &st) == DEM_OK && st.done && st.placed == 0 &&
                st.failed > 0)
                return MDL_FAIL(m, MDL_E_INPUT, "%s:%d: insert[%d] '%s': placed none of its %ld "
                                "particles: no free room in its region (inside a part, or "
                                "already full)", c->name, c->ins_lines[i].line, i,
                                c->ins_lines[i].name, st.failed);
        }
        return mdl_dem_run_check_intervals(m, &c->run, dem_ctx_get_dt(c->dem));
    }
    const char *msg = dem_ctx_errmsg(c->dem);
    if (rc == DEM_E_UNSTABLE)
        return MDL_FAIL(m, rc, "%s:%d: %s: %s", c->name, c->dt_line, c->dt_key, msg);
    /* an inserter's refusal starts with its name: point at its entry */
    for (int i = 0; i < c->n_ins; i++) {
        size_t len = strlen(c->ins_lines[i].name);
        if (!strncmp(msg, c->ins_lines[i].name, len) && msg[len] == ':')
            return MDL_FAIL(m, rc, "%s:%d: insert[%d]: %s", c->name, c->ins_lines[i].line, i,
                            msg);
    }
    return MDL_FAIL(m, rc, "%s: %s", c->name, msg);
}
