/* Coupled case files (`elevsim: coupled-case-1`, docs/coupled-run.md).
 *
 * A coupled case names a DEM case file (materials, particles, inserters, run and output: read by
 * mdl_dem_case_open, the one DEM reader) and adds what only the coupled run has: the machine
 * (by name or path, with flat-name overrides), the drive set point, the coupling settings, the
 * bucket (the machine file's parametric shape or an STL file) and the casing. */
#include <mdl/elevator.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>
#include <mdl/bucket_catalogue.h>
#include <mdl/bucket_volume.h>
#include <mdl/cfg.h>
#include <mdl/duty.h>
#include <mdl/machine.h>

#define COUPLED_TAG "coupled-case-1"

struct mdl_elevator_case {
    mdl_dem_case *dem;
    drive_params machine;
    mdl_elevator_settings s;
    double *vert;
    int *tri;
    char name[256];
};

void mdl_elevator_case_close(mdl_elevator_case **pc)
{
    if (!pc || !*pc) return;
    mdl_elevator_case *c = *pc;
    mdl_dem_case_close(&c->dem);
    free(c->vert);
    free(c->tri);
    free(c);
    *pc = NULL;
}

dem_ctx *mdl_elevator_case_get_dem(const mdl_elevator_case *c)
{
    return mdl_dem_case_get_ctx(c->dem);
}
const drive_params *mdl_elevator_case_get_machine(const mdl_elevator_case *c) { return &c->machine; }
const mdl_elevator_settings *mdl_elevator_case_get_settings(const mdl_elevator_case *c)
{
    return &c->s;
}

/* dir of path + rel (rel absolute: rel) into buf */
static void resolve(const char *path, const char *rel, char *buf, size_t len)
{
    if (rel[0] == '/') {
        snprintf(buf, len, "%s", rel);
        return;
    }
    const char *sl = strrchr(path, '/');
    if (!sl) snprintf(buf, len, "%s", rel);
    else snprintf(buf, len, "%.*s/%s", (int)(sl - path), path, rel);
}

/* A file the case names failed to read: its message, after the line of the case that names
 * it, so that the user sees which case and key led there. */
static int referenced(mdl_ctx *m, int rc, const mdl_node *key, const char *what)
{
    char msg[1024], where[300];
    snprintf(msg, sizeof msg, "%s", mdl_ctx_errmsg(m));
    return MDL_FAIL(m, rc, "%s: %s: %s", mdl_node_where(key, where, sizeof where), what, msg);
}

/* buckets.shape.catalogue and .size: the catalogue's bucket (mdl/bucket_catalogue.h) as the
 * defaults of the shape's own keys; a shape without them leaves b as it is. */
static int shape_of_catalogue(mdl_ctx *m, mdl_node *sh, mdl_bucket *b)
{
    const char *fam, *size;
    int rc = mdl_node_get_string(m, sh, "catalogue", "", &fam);
    if (rc || !fam[0]) return rc;
    if ((rc = mdl_node_get_string(m, sh, "size", NULL, &size))) return rc;
    if ((rc = mdl_bucket_catalogue_find(m, NULL, fam, size, b)))
        return referenced(m, rc, mdl_node_child(sh, "catalogue"), "buckets.shape.catalogue");
    return MDL_OK;
}

/* the shape's dimensions; required unless a catalogue entry gave them */
static int shape_dimensions(mdl_ctx *m, mdl_node *sh, mdl_bucket *b)
{
    const int cat = mdl_node_child(sh, "catalogue") != NULL;
    double tilt_deg = b->front_tilt_rad * 180 / M_PI;
    int rc;
    if ((rc = mdl_node_get_double(m, sh, "width_m", cat ? b->width_m : MDL_REQUIRED, 0, 10,
                                  &b->width_m)) ||
        (rc = mdl_node_get_double(m, sh, "projection_m", cat ? b->projection_m : MDL_REQUIRED, 0,
                                  10, &b->projection_m)) ||
        (rc = mdl_node_get_double(m, sh, "height_m", cat ? b->height_m : MDL_REQUIRED, 0, 10,
                                  &b->height_m)) ||
        (rc = mdl_node_get_double(m, sh, "front_tilt_deg", tilt_deg, 0, 60, &tilt_deg)) ||
        (rc = mdl_node_get_double(m, sh, "wall_m", b->wall_m, 0, 1, &b->wall_m)))
        return rc;
    b->front_tilt_rad = tilt_deg * M_PI / 180;
    return MDL_OK;
}

/* The parametric bucket of the machine file (buckets.shape; mdl/elevator.h): its size is the
 * machine's; the tilt defaults to 15 deg and the wall to 2 mm (a pressed or moulded bucket's,
 * docs/machine-format.md). */
int mdl_bucket_of_machine(mdl_ctx *m, const char *machine_path, mdl_bucket *b)
{
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(m, machine_path, &cfg);
    if (rc) return rc;
    mdl_node *bk = mdl_node_child(mdl_cfg_root(cfg), "buckets");
    mdl_node *sh = bk ? mdl_node_child(bk, "shape") : NULL;
    *b = (mdl_bucket){.front_tilt_rad = 15.0 * M_PI / 180.0, .wall_m = 0.002};
    if (!sh) { /* the size is the machine's: a missing shape is refused, not defaulted */
        char wb[512];
        rc = MDL_FAIL(m, MDL_E_INPUT, "%s: buckets.shape missing: give the parametric bucket "
                      "(width_m, projection_m, height_m; front_tilt_deg, wall_m), a catalogue bucket "
                      "(catalogue: din15234-deep, size: 160) or the case's "
                      "bucket.stl_file", mdl_node_where(bk ? bk : mdl_cfg_root(cfg), wb,
                                                        sizeof wb));
        mdl_cfg_close(&cfg);
        return rc;
    }
    /* a misspelt key first: `catalog:` is that, not a shape without its width */
    static const char *const keys[] = {"catalogue", "size", "width_m", "projection_m", "height_m",
                                       "front_tilt_deg", "wall_m"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) mdl_node_know(sh, keys[k]);
    if ((rc = mdl_node_check_known(m, sh, "buckets.shape")) ||
        (rc = shape_of_catalogue(m, sh, b)) || (rc = shape_dimensions(m, sh, b))) {
        mdl_cfg_close(&cfg);
        return rc;
    }
    /* the rear wall sits on the belt's outer face: half the belt thickness off the pitch line */
    double th, wd;
    if ((rc = mdl_belt_dims(m, mdl_cfg_root(cfg), b->width_m, &wd, &th))) {
        mdl_cfg_close(&cfg);
        return rc;
    }
    b->rear_offset_m = 0.5 * th;
    mdl_cfg_close(&cfg);
    return mdl_bucket_check(m, b);
}

static int material(mdl_ctx *m, dem_ctx *d, mdl_node *map, const char *key, const char *def,
                    int *id)
{
    const char *name;
    int rc = mdl_node_get_string(m, map, key, def, &name);
    if (rc) return rc;
    if (dem_material_find(d, name, id)) {
        char w[256];
        return MDL_FAIL(m, MDL_E_INPUT, "%s: %s: material '%s' is not in the DEM case (%s)",
                        mdl_node_where(mdl_node_child(map, key) ? mdl_node_child(map, key) : map,
                                       w, sizeof w),
                        key, name, dem_ctx_errmsg(d));
    }
    return MDL_OK;
}

/* wear: the section `wear: {enabled, k_w, hardness_Pa, parts: [buckets, casing]}` (dem/wear.h) */
static int read_wear(mdl_ctx *m, mdl_node *root, mdl_elevator_settings *s)
{
    mdl_node *w = mdl_node_child(root, "wear"), *pl;
    char where[256];
    int on = 1, rc;
    if (!w) return MDL_OK;
    if ((rc = mdl_node_get_bool(m, w, "enabled", 1, &on)) ||
        (rc = mdl_node_get_double(m, w, "k_w", on ? MDL_REQUIRED : 0, 0, 1, &s->wear_k_w)) ||
        (rc = mdl_node_get_double(m, w, "hardness_Pa", on ? MDL_REQUIRED : 1e9, 1e3, 1e13,
                                  &s->wear_hardness_Pa)))
        return rc;
    pl = mdl_node_child(w, "parts");
    s->wear_buckets = on && !pl;
    if (on && pl && mdl_node_get_kind(pl) != MDL_NODE_SEQ)
        return MDL_FAIL(m, MDL_E_INPUT, "%s: wear.parts: a list such as [buckets, casing]",
                        mdl_node_where(pl, where, sizeof where));
    for (size_t i = 0; on && pl && i < mdl_node_len(pl); i++) {
        mdl_node *e = mdl_node_at(pl, i, NULL);
        const char *t = mdl_node_get_kind(e) == MDL_NODE_SCALAR ? mdl_node_text(e) : NULL;
        if (t && !strcmp(t, "buckets")) s->wear_buckets = 1;
        else if (t && !strcmp(t, "casing")) s->wear_casing = 1;
        else
            return MDL_FAIL(m, MDL_E_INPUT, "%s: wear.parts: '%s': known parts are buckets, "
                            "casing (a list)", mdl_node_where(e, where, sizeof where),
                            t ? t : "(not a name)");
    }
    return mdl_node_check_known(m, w, "wear");
}

/* Particle density of the fed material: the first inserter's material in the DEM case (the
 * first material when it has no inserter). */
static int particle_density(mdl_ctx *m, dem_ctx *d, const char *dem_path, double *rho)
{
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(m, dem_path, &cfg), id = 0;
    if (rc) return rc;
    mdl_node *ins = mdl_node_child(mdl_cfg_root(cfg), "insert");
    mdl_node *first = ins && mdl_node_get_kind(ins) == MDL_NODE_SEQ && mdl_node_len(ins)
                          ? mdl_node_at(ins, 0, NULL) : NULL;
    mdl_node *mn = first && mdl_node_get_kind(first) == MDL_NODE_MAP
                       ? mdl_node_child(first, "material") : NULL;
    const char *name = mn ? mdl_node_text(mn) : NULL;
    if (name && dem_material_find(d, name, &id)) id = 0;
    mdl_cfg_close(&cfg);
    dem_material mat;
    if (dem_material_get(d, id, &mat))
        return MDL_FAIL(m, MDL_E_INPUT, "%s: no material for the bulk density (%s)", dem_path,
                        dem_ctx_errmsg(d));
    *rho = mat.density_kg_m3;
    return MDL_OK;
}

/* The DEM case's feed: the sum of its inserters' mass_rate_kg_s (0 when none has one). */
static int feed_rate(mdl_ctx *m, const char *dem_path, double *kg_s)
{
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(m, dem_path, &cfg);
    if (rc) return rc;
    mdl_node *ins = mdl_node_child(mdl_cfg_root(cfg), "insert");
    *kg_s = 0;
    for (size_t i = 0; ins && mdl_node_get_kind(ins) == MDL_NODE_SEQ && i < mdl_node_len(ins);
         i++) {
        mdl_node *e = mdl_node_at(ins, i, NULL), *q;
        double x = 0;
        if (mdl_node_get_kind(e) == MDL_NODE_MAP && (q = mdl_node_child(e, "mass_rate_kg_s")) &&
            !mdl_node_as_double(m, q, "mass_rate_kg_s", &x))
            *kg_s += x;
    }
    mdl_cfg_close(&cfg);
    return MDL_OK;
}

/* duty.mass_rate_t_h = q sets the feed: the DEM case's mass-rate inserters scaled together
 * (their ratios kept) so that they feed q. The rates of clump inserters are the DEM case's
 * own: with one of those the sum must already be q (within 1 %). feed_kg_s is what the case
 * file states (sphere and clump inserters). */
static int duty_sets_feed(mdl_ctx *m, dem_ctx *d, const char *where, const char *dem_path,
                          double q_t_h, double feed_kg_s)
{
    double sph = 0, x;
    const int n = dem_insert_count(d);
    for (int i = 0; i < n; i++)
        if (!dem_insert_get_mass_rate(d, i, &x)) sph += x;
    const double want = q_t_h / 3.6, clumps = feed_kg_s - sph;
    if (!(sph > 0) && !(feed_kg_s > 0))
        return MDL_FAIL(m, MDL_E_INPUT, "%s: duty.mass_rate_t_h = %g: the DEM case %s has no "
                        "inserter with a mass_rate_kg_s to carry it (give the feed inserter one; "
                        "the duty then sets it to %.4g kg/s)", where, q_t_h, dem_path, want);
    if (clumps > 1e-12 * feed_kg_s) {
        if (fabs(want - feed_kg_s) > 0.01 * want)
            return MDL_FAIL(m, MDL_E_INPUT, "%s: duty.mass_rate_t_h = %g: the DEM case %s feeds "
                            "%.4g t/h, %.4g kg/s of it from clump inserters, whose rates the duty "
                            "does not set (%.4g kg/s in all would fit)", where, q_t_h, dem_path,
                            3.6 * feed_kg_s, clumps, want);
        return MDL_OK;
    }
    for (int i = 0; i < n; i++)
        if (!dem_insert_get_mass_rate(d, i, &x) && x > 0 &&
            dem_insert_set_mass_rate(d, i, x * want / sph))
            return MDL_FAIL(m, MDL_E_INPUT, "%s: duty.mass_rate_t_h: %s", where, dem_ctx_errmsg(d));
    return MDL_OK;
}

static int read_case(mdl_ctx *m, mdl_elevator_case *c, const char *path, mdl_node *root)
{
    char where[256], buf[4096], mpath[4096], dem_path[4096];
    const char *tag, *dem_rel, *mname;
    int rc;
    if ((rc = mdl_node_get_string(m, root, "elevsim", NULL, &tag))) return rc;
    if (strcmp(tag, COUPLED_TAG))
        return MDL_FAIL(m, MDL_E_INPUT, "%s: elevsim: '%s': this reader knows '%s'",
                        mdl_node_where(mdl_node_child(root, "elevsim"), where, sizeof where), tag,
                        COUPLED_TAG);
    /* the DEM part of the case */
    if ((rc = mdl_node_get_string(m, root, "dem_case", NULL, &dem_rel))) return rc;
    resolve(path, dem_rel, dem_path, sizeof dem_path);
    if ((rc = mdl_dem_case_open(m, dem_path, &c->dem)))
        return referenced(m, rc, mdl_node_child(root, "dem_case"), "dem_case");
    dem_ctx *d = mdl_dem_case_get_ctx(c->dem);
    c->s.run = mdl_dem_case_get_run(c->dem);
    c->s.duration_s = c->s.run->duration_s;
    /* machine */
    if ((rc = mdl_node_get_string(m, root, "machine", "validation-elevator", &mname))) return rc;
    snprintf(c->s.machine, sizeof c->s.machine, "%s", mname);
    if (strchr(mname, '/') || strstr(mname, ".yaml")) {
        resolve(path, mname, buf, sizeof buf);
        mname = buf;
        if (!realpath(buf, c->s.machine)) snprintf(c->s.machine, sizeof c->s.machine, "%s", buf);
    }
    if ((rc = mdl_machine_path(m, mname, mpath, sizeof mpath)) ||
        (rc = mdl_machine_load(m, mpath, &c->machine)) ||
        (rc = mdl_machine_load_effects(m, mpath, &c->s.machine_effects))) /* wear: effects */
        return referenced(m, rc, mdl_node_child(root, "machine") ? mdl_node_child(root, "machine")
                                                                 : root, "machine");
    if ((rc = read_wear(m, root, &c->s))) return rc; /* wear: wear keys */
    mdl_node *ov = mdl_node_child(root, "machine_overrides");
    for (size_t i = 0; ov && i < mdl_node_len(ov); i++) {
        const char *key;
        mdl_node *v = mdl_node_at(ov, i, &key);
        double x;
        if ((rc = mdl_node_as_double(m, v, key, &x)) ||
            (rc = mdl_machine_override(m, &c->machine, key, x,
                                       mdl_node_where(v, where, sizeof where))))
            return rc;
        if (c->s.n_machine_overrides < MDL_ELEVATOR_MAX_OVERRIDES) {
            const int k = c->s.n_machine_overrides++;
            snprintf(c->s.machine_override_key[k], sizeof c->s.machine_override_key[k], "%s", key);
            c->s.machine_override_value[k] = x;
        }
    }
    /* drive set point */
    mdl_node *dr = mdl_node_child(root, "drive");
    if (!dr) return MDL_FAIL(m, MDL_E_INPUT, "%s: section 'drive' (frequency_Hz) is required",
                             path);
    if ((rc = mdl_node_get_double(m, dr, "frequency_Hz", MDL_REQUIRED, 0, 200,
                                  &c->s.frequency_Hz)) ||
        (rc = mdl_node_get_double(m, dr, "initial_speed_m_s", 0, 0, 20,
                                  &c->s.initial_speed_m_s)) ||
        (rc = mdl_node_check_known(m, dr, "drive")))
        return rc;
    /* coupling */
    mdl_node *cp = mdl_node_child(root, "coupling");
    long every = 1;
    c->s.exchange_every = 1;
    if (cp && ((rc = mdl_node_get_int(m, cp, "exchange_every", 1, 0, 1, 1000000, &every)) ||
               (rc = mdl_node_get_double(m, cp, "prescribed_speed_m_s", 0, 0, 20,
                                         &c->s.prescribed_speed_m_s)) ||
               (rc = mdl_node_check_known(m, cp, "coupling"))))
        return rc;
    c->s.exchange_every = (int)every;
    /* bucket */
    mdl_node *bk = mdl_node_child(root, "bucket");
    const char *stl = NULL;
    double scale = 1;
    if (bk && ((rc = mdl_node_get_string(m, bk, "stl_file", "", &stl)) ||
               (rc = mdl_node_get_double(m, bk, "stl_scale", 1, 1e-12, 1e12, &scale))))
        return rc;
    if ((rc = material(m, d, bk ? bk : root, bk ? "material" : "bucket_material",
                       "abs-printed", &c->s.bucket_material)))
        return rc;
    if (bk && (rc = mdl_node_check_known(m, bk, "bucket"))) return rc;
    if (stl && stl[0]) {
        resolve(path, stl, buf, sizeof buf);
        size_t nv, nt;
        if ((rc = mdl_bucket_read_stl(m, buf, scale, &c->vert, &nv, &c->tri, &nt)))
            return referenced(m, rc, mdl_node_child(bk, "stl_file"), "bucket.stl_file");
        c->s.bucket_nv = nv, c->s.bucket_nt = nt;
        /* V_k from the mesh when it is a closed cup (mdl/bucket_volume.h); an open surface
         * has none, and the filling factor is then not reckoned (V_k 0) */
        mdl_bucket_volume *bv = NULL;
        const double up[3] = {0, 0, 1};
        double brim = 0;
        if (mdl_bucket_volume_create(m, c->vert, nv, c->tri, nt, up, &bv) ||
            mdl_bucket_volume_get_brim(bv, &brim, &c->s.bucket_cavity_m3))
            c->s.bucket_cavity_m3 = 0;
        mdl_bucket_volume_free(&bv);
    } else {
        if ((rc = mdl_bucket_of_machine(m, mpath, &c->s.bucket))) return rc;
        c->vert = malloc(3 * MDL_BUCKET_NV * sizeof *c->vert);
        c->tri = malloc(3 * MDL_BUCKET_NT * sizeof *c->tri);
        if (!c->vert || !c->tri) return MDL_FAIL(m, MDL_E_NOMEM, "bucket mesh");
        if ((rc = mdl_bucket_mesh(m, &c->s.bucket, c->vert, c->tri)) ||
            (rc = mdl_bucket_volumes(m, &c->s.bucket, NULL, &c->s.bucket_cavity_m3)))
            return rc;
        c->s.bucket_nv = MDL_BUCKET_NV, c->s.bucket_nt = MDL_BUCKET_NT;
        c->s.parametric_bucket = 1;
    }
    c->s.bucket_vert = c->vert, c->s.bucket_tri = c->tri;
    /* the bucket's cavity box and reach: the parametric shape's, or the STL mesh's bounds */
    if (c->s.parametric_bucket) {
        c->s.cavity_rear_m = c->s.bucket.rear_offset_m;
        c->s.cavity_reach_m = c->s.bucket.rear_offset_m + c->s.bucket.projection_m;
        c->s.cavity_half_width_m = 0.5 * c->s.bucket.width_m;
        c->s.cavity_height_m = c->s.bucket.height_m;
    } else {
        double lo = INFINITY, hi = 0, hw = 0, hz = 0;
        for (size_t i = 0; i < c->s.bucket_nv; i++) {
            lo = fmin(lo, c->vert[3 * i]), hi = fmax(hi, c->vert[3 * i]);
            hw = fmax(hw, fabs(c->vert[3 * i + 1])), hz = fmax(hz, c->vert[3 * i + 2]);
        }
        c->s.cavity_rear_m = fmax(lo, 0), c->s.cavity_reach_m = hi;
        c->s.cavity_half_width_m = hw, c->s.cavity_height_m = hz;
    }
    /* casing: derived from the machine, given by its file's `casing:` and the case's */
    const double r = c->machine.drum_radius_m, H = c->machine.head_height_m;
    const double reach = c->s.cavity_reach_m, hb = c->s.cavity_height_m;
    mdl_cfg *mc = NULL;
    if ((rc = mdl_cfg_open(m, mpath, &mc))) return rc;
    mdl_node *mroot = mdl_cfg_root(mc);
    mdl_casing_where cw = {mdl_node_child(root, "casing"), mdl_node_child(mroot, "casing"),
                           mpath};
    double belt_w, belt_th; /* the belt: the casing's width here, the drums' belt face below */
    mdl_casing_spec spec = mdl_casing_spec_none();
    if ((rc = mdl_belt_dims(m, mroot, 2 * c->s.cavity_half_width_m, &belt_w, &belt_th)) ||
        (rc = mdl_casing_spec_read(m, cw.machine_section, &spec))) {
        mdl_cfg_close(&mc);
        return rc;
    }
    mdl_node *cs = cw.case_section;
    int on = 1;
    if (cs && (rc = mdl_node_get_bool(m, cs, "enabled", 1, &on))) {
        mdl_cfg_close(&mc);
        return rc;
    }
    if (cs && mdl_node_child(cs, "boot_clearance_m") && mdl_node_child(cs, "boot_floor_z_m")) {
        mdl_cfg_close(&mc);
        return MDL_FAIL(m, MDL_E_INPUT, "%s: casing.boot_floor_z_m: not with boot_clearance_m "
                        "(the trough radius sets the floor)",
                        mdl_node_where(mdl_node_child(cs, "boot_floor_z_m"), where,
                                       sizeof where));
    }
    if ((rc = mdl_casing_spec_read(m, cs, &spec))) {
        mdl_cfg_close(&mc);
        return rc;
    }
    const mdl_casing_basis basis = {r, H, reach, reach - c->s.cavity_rear_m, hb,
                                    fmax(belt_w, 2 * c->s.cavity_half_width_m)};
    mdl_casing cas = mdl_casing_derive(&basis, &spec);
    c->s.casing = on;
    c->s.discharge_x_m = cas.outer_x_m;
    c->s.belt_legs_depth_m = 2 * (r - cas.divider_x_m);
    c->s.boot_half_m = cas.boot_floor_half_m;
    c->s.casing_dims = cas;
    c->s.feed_outlet_z_m = cas.feed_outlet_m[1];
    if (on) {
        mdl_node *cm = cs ? cs : root;
        if ((rc = material(m, d, cm, cs ? "walls_material" : "casing_walls_material", "steel",
                           &c->s.casing_material)) ||
            (rc = material(m, d, cm, cs ? "covers_material" : "casing_covers_material",
                           "plexiglas", &c->s.cover_material)) ||
            (rc = mdl_casing_check(m, &cas, r, H, reach, hb, &cw)) ||
            (rc = mdl_casing_build(m, &cas, d, c->s.casing_material, c->s.cover_material,
                                   &c->s.casing_first_part))) {
            mdl_cfg_close(&mc);
            return rc;
        }
        c->s.discharge_x_m = cas.outer_x_m;
        for (int i = 0; c->s.wear_casing && i < MDL_CASING_N; i++) /* wear: casing parts */
            if (dem_part_set_wear(d, c->s.casing_first_part + i, c->s.wear_k_w,
                                  c->s.wear_hardness_Pa)) {
                mdl_cfg_close(&mc);
                return MDL_FAIL(m, MDL_E_INPUT, "%s: wear: %s", path, dem_ctx_errmsg(d));
            }
    }
    int legs_default = 1;
    rc = cw.machine_section ? mdl_node_get_bool(m, cw.machine_section, "belt_legs_in_dem", 1,
                                                &legs_default)
                            : MDL_OK;
    if (!rc && cw.machine_section) rc = mdl_node_check_known(m, cw.machine_section, "casing");
    mdl_cfg_close(&mc);
    if (rc) return rc;
    if (cs && (rc = mdl_node_check_known(m, cs, "casing"))) return rc;
    /* drums with the belt on them (the belt face: the bucket's material, sheet [assumed]) */
    c->s.drum_first_part = -1;
    mdl_node *dn = mdl_node_child(root, "drums_in_dem");
    int drums = 1;
    if (dn && (rc = mdl_node_get_bool(m, root, "drums_in_dem", 1, &drums))) return rc;
    if (drums) {
        c->s.drum_outer_radius_m = r + 0.5 * belt_th;
        c->s.belt_width_m = belt_w, c->s.belt_face_m = 0.5 * belt_th;
        /* the belt on the legs (cpl_settings.belt_legs): without it a sphere can cross the
         * belt's plane between the drums and be crushed at the boot drum; with it the
         * string-shaped span and the rigid plate's chord can pinch a sphere where the span
         * bends under a bucket (docs/coupled-run.md, "The belt on the legs"). On unless the
         * machine file's casing section or the case says otherwise */
        c->s.belt_legs = legs_default;
        if (mdl_node_child(root, "belt_legs_in_dem") &&
            (rc = mdl_node_get_bool(m, root, "belt_legs_in_dem", legs_default,
                                    &c->s.belt_legs)))
            return rc;
        /* how far the leg parts' face lies behind the belt face (the buckets' plates and the
         * belt under them keep the belt face) */
        c->s.belt_legs_recess_m = 0;
        if (mdl_node_child(root, "belt_legs_recess_m") &&
            (rc = mdl_node_get_double(m, root, "belt_legs_recess_m", 0, 0, 0.02,
                                      &c->s.belt_legs_recess_m)))
            return rc;
        if (mdl_node_child(root, "belt_legs_depth_m") &&
            (rc = mdl_node_get_double(m, root, "belt_legs_depth_m", 0, 1e-3, 1,
                                      &c->s.belt_legs_depth_m)))
            return rc;
        if ((rc = mdl_drums_build(m, d, r, H, 0.5 * belt_th, belt_w, c->s.bucket_material,
                                  &c->s.drum_first_part)))
            return rc;
    }
    /* summary settings: the feed inlet is the casing's feed outlet, the bulk density that of
     * the fed material at a random loose packing, unless given */
    mdl_node *sm = mdl_node_child(root, "summary");
    double rho_p = 0, packing = 0.60;
    if ((rc = particle_density(m, d, dem_path, &rho_p))) return rc;
    c->s.feed_height_m = c->s.feed_outlet_z_m;
    c->s.G_scale = 1;
    c->s.gravity_m_s2 = c->machine.gravity_m_s2;
    if (sm && ((rc = mdl_node_get_double(m, sm, "feed_height_m", c->s.feed_outlet_z_m, 0, 1000,
                                         &c->s.feed_height_m)) ||
               (rc = mdl_node_get_double(m, sm, "G_scale", 1, 1e-9, 1, &c->s.G_scale)) ||
               (rc = mdl_node_get_double(m, sm, "packing_fraction", packing, 0.05, 0.95,
                                         &packing))))
        return rc;
    c->s.bulk_density_kg_m3 = packing * rho_p;
    const char *bulk = "";
    if (sm && (rc = mdl_node_get_string(m, sm, "material", "", &bulk))) return rc;
    if (bulk[0]) { /* a material of the bulk library (models/data/bulk-materials.yaml) */
        mdl_bulk_material bm;
        if ((rc = mdl_bulk_material_find(m, NULL, bulk, &bm))) {
            char msg[1024];
            snprintf(msg, sizeof msg, "%s", mdl_ctx_errmsg(m));
            return MDL_FAIL(m, rc, "%s: summary.material: %s",
                            mdl_node_where(mdl_node_child(sm, "material"), where, sizeof where),
                            msg);
        }
        c->s.bulk_density_kg_m3 = bm.bulk_density_kg_m3;
    }
    /* the filling factor is read where the filled buckets are clear of the feed stream: a
     * drum diameter and a fifth above the feed (0.3 m on a 0.125 m drum) */
    c->s.fill_reference_z_m = c->s.feed_height_m + 2.4 * r;
    if (sm && ((rc = mdl_node_get_double(m, sm, "bulk_density_kg_m3", c->s.bulk_density_kg_m3,
                                         1, 2e4, &c->s.bulk_density_kg_m3)) ||
               (rc = mdl_node_get_double(m, sm, "fill_reference_z_m", c->s.fill_reference_z_m,
                                         0, 1000, &c->s.fill_reference_z_m)) ||
               (rc = mdl_node_check_known(m, sm, "summary"))))
        return rc;
    /* the duty: what the DEM case feeds against what full buckets carry at the run's speed;
     * a stated capacity (duty.mass_rate_t_h) is checked against the buckets and sets the
     * feed */
    {
        double feed = 0;
        if ((rc = feed_rate(m, dem_path, &feed))) return rc;
        const drive_params *P = &c->machine;
        const double v = c->s.initial_speed_m_s > 0
                             ? c->s.initial_speed_m_s
                             : mdl_duty_belt_speed(P, c->s.frequency_Hz,
                                                   mdl_duty_rated_slip(m, mpath));
        const double pitch = P->n_buckets > 0 ? P->belt_length_m / P->n_buckets : 0;
        c->s.feed_t_h = 3.6 * feed;
        c->s.duty_speed_m_s = v;
        c->s.capacity_t_h = pitch > 0 ? mdl_duty_capacity_t_h(1, c->s.bucket_cavity_m3, pitch,
                                                               c->s.bulk_density_kg_m3, v)
                                      : 0;
        mdl_node *du = mdl_node_child(root, "duty");
        if (du) {
            double q = 0, k = 0;
            if ((rc = mdl_node_get_double(m, du, "mass_rate_t_h", MDL_REQUIRED, 0, 1e5, &q)) ||
                (rc = mdl_node_check_known(m, du, "duty")))
                return rc;
            mdl_node *qn = mdl_node_child(du, "mass_rate_t_h");
            if (c->s.parametric_bucket &&
                (rc = mdl_duty_filling_factor(m, mdl_node_where(qn, where, sizeof where), q,
                                              c->s.bucket_cavity_m3, pitch,
                                              c->s.bulk_density_kg_m3, v, &k)))
                return rc;
            if ((rc = duty_sets_feed(m, d, mdl_node_where(qn, where, sizeof where), dem_path, q,
                                     feed)))
                return rc;
            c->s.feed_t_h = q;
        }
    }
    mdl_node_know(root, "description");
    return mdl_node_check_known(m, root, "");
}

int mdl_elevator_case_open(mdl_ctx *m, const char *path, mdl_elevator_case **out)
{
    *out = NULL;
    mdl_elevator_case *c = calloc(1, sizeof *c);
    if (!c) return MDL_FAIL(m, MDL_E_NOMEM, "coupled case %s", path);
    const char *sl = strrchr(path, '/');
    snprintf(c->name, sizeof c->name, "%s", sl ? sl + 1 : path);
    char *dot = strstr(c->name, ".yaml");
    if (dot) *dot = 0;
    c->s.name = c->name;
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(m, path, &cfg);
    if (!rc) rc = read_case(m, c, path, mdl_cfg_root(cfg));
    mdl_cfg_close(&cfg);
    if (rc) {
        mdl_elevator_case_close(&c);
        return rc;
    }
    *out = c;
    return MDL_OK;
}
