/* DEM case files: every kind of bad input gets the right code and a message naming the file,
 * the line and the key -- unknown keys (top level and nested), NaN, malformed YAML, a unit
 * mismatch, an unknown material, an unstable time step (at init), a solver setter's refusal
 * (re-reported with the YAML location), overlapping explicit particles, an overfull inserter,
 * a missing interaction, a wrong format tag. And a good case loads with the shipped materials
 * (Gelnar & Zegzulka 2019, Tables 6.1/6.2) and steps. Public API only. */
#include <mdl/dem_case.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dem/dem.h>
#include <dem/insert.h>
#include <dem/part.h>

#include "check.h"

/* A good case; variants below replace one line. Line numbers are those of this text. */
static const char *good =
    "elevsim: dem-case-1\n"                                                         /*  1 */
    "materials: [abs-particles, steel]\n"                                           /*  2 */
    "run:\n"                                                                        /*  3 */
    "  duration_s: 0.01\n"                                                          /*  4 */
    "  dt_fraction: 0.1\n"                                                          /*  5 */
    "  gravity: earth\n"                                                            /*  6 */
    "  max_impact_speed_m_s: 2\n"                                                   /*  7 */
    "parts:\n"                                                                      /*  8 */
    "  - {type: plane, point_m: [0, 0, 0], normal: [0, 0, 1], material: steel}\n"   /*  9 */
    "particles:\n"                                                                  /* 10 */
    "  - {position_m: [0, 0, 0.1], radius_m: 0.003, material: abs-particles}\n"     /* 11 */
    "  - {position_m: [0, 0, 0.2], radius_m: 0.003, material: abs-particles}\n"     /* 12 */
    "insert:\n"                                                                     /* 13 */
    "  - name: cloud\n"                                                             /* 14 */
    "    type: box\n"                                                               /* 15 */
    "    lo_m: [0.05, 0, 0.01]\n"                                                   /* 16 */
    "    hi_m: [0.1, 0.05, 0.06]\n"                                                 /* 17 */
    "    count: 100\n"                                                              /* 18 */
    "    radius: {distribution: uniform, min_m: 0.0025, max_m: 0.0035}\n"           /* 19 */
    "    material: abs-particles\n";                                                /* 20 */

/* The good text with line `line` (1-based) replaced by `with` (which may hold several lines,
 * or be "" to delete it). */
static char *variant(int line, const char *with)
{
    static char buf[8192];
    const char *p = good;
    size_t k = 0;
    for (int l = 1; *p; l++) {
        const char *e = strchr(p, '\n');
        size_t len = (size_t)(e - p) + 1;
        if (l == line) k += (size_t)snprintf(buf + k, sizeof buf - k, "%s", with);
        else {
            memcpy(buf + k, p, len);
            k += len;
        }
        p += len;
    }
    buf[k] = '\0';
    return buf;
}

/* Open (stage 0) or open + init (stage 1); check the code and the message. */
static void expect(const char *what, const char *text, int stage, int code, const char *sub)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_dem_case *c = NULL;
    int rc = mdl_dem_case_open_string(m, "c.yaml", text, ".", &c);
    if (stage == 1 && rc == 0) rc = mdl_dem_case_init(m, c);
    char w[160];
    snprintf(w, sizeof w, "%s: code", what);
    EXPECT_CODE(rc, code, w);
    snprintf(w, sizeof w, "%s: message", what);
    EXPECT_HAS(mdl_ctx_errmsg(m), sub, w);
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
}

int main(void)
{
    /* the good case */
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_dem_case *c = NULL;
    int rc = mdl_dem_case_open_string(m, "c.yaml", good, ".", &c);
    if (rc) printf("open: %s\n", mdl_ctx_errmsg(m));
    EXPECT_CODE(rc, MDL_OK, "good case opens");
    if (c) {
        EXPECT_CODE(mdl_dem_case_init(m, c), MDL_OK, "good case initialises");
        dem_ctx *d = mdl_dem_case_get_ctx(c);
        EXPECT_ABS((double)dem_particle_count(d), 102, 0, "2 explicit + 100 inserted particles");
        EXPECT_ABS((double)dem_part_count(d), 1, 0, "one part");
        int id;
        dem_material mat;
        EXPECT_CODE(dem_material_find(d, "abs-particles", &id), DEM_OK, "abs-particles loaded");
        dem_material_get(d, id, &mat);
        EXPECT_REL(mat.density_kg_m3, 1780, 0, "ABS density from materials.yaml (Table 6.1)");
        EXPECT_REL(mat.G_Pa, 8.89e8, 1e-12, "ABS shear modulus (Table 6.1)");
        EXPECT_REL(mat.nu, 0.35, 0, "ABS Poisson ratio (Table 6.1)");
        dem_material_find(d, "steel", &id);
        dem_material_get(d, id, &mat);
        /* the benchmark's steel walls: E = 2.1e11 Pa = 2 G (1 + nu), G = 8.08e10, nu = 0.3 */
        EXPECT_REL(mat.E_Pa, 2.1e11, 0.001, "steel E = 2 G (1 + nu) = benchmark's 2.1e11 Pa");
        double g[3];
        dem_ctx_get_gravity(d, g);
        EXPECT_REL(g[2], -DEM_GRAVITY_EARTH_M_S2, 0, "gravity preset earth");
        EXPECT_REL(mdl_dem_case_get_run(c)->duration_s, 0.01, 0, "run.duration_s");
        EXPECT_CODE(dem_ctx_step(d, 100), DEM_OK, "100 steps run");
        dem_particle p;
        dem_particle_get(d, 1, &p);
        /* free fall from rest for 100 dt: v = -g t (no contact yet) */
        EXPECT_REL(p.v_m_s[2], -DEM_GRAVITY_EARTH_M_S2 * dem_ctx_get_time(d), 1e-9,
                   "particle 1 falls freely");
    }
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);

    /* initial and inserted speeds above the declared impact speed (2 m/s, line 7) */
    expect("explicit particle too fast",
           variant(12, "  - {position_m: [0, 0, 0.2], velocity_m_s: [0, 30, -40], radius_m: 0.003, "
                       "material: abs-particles}\n"), 0, MDL_E_INPUT,
           "c.yaml:12: particles[1].velocity_m_s: speed 50 m/s above run.max_impact_speed_m_s = "
           "2 m/s");
    expect("inserted particles too fast", variant(20, "    material: abs-particles\n"
                                                      "    velocity_m_s: [0, 0, -3]\n"),
           0, MDL_E_INPUT, "c.yaml:21: insert[0].velocity_m_s: speed 3 m/s above");
    expect("unknown top-level key", variant(3, "bogus_m: 1\nrun:\n"), 0, MDL_E_INPUT,
           "c.yaml:3: unknown key 'bogus_m'");
    expect("unknown key in insert", variant(18, "    count: 100\n    colour: red\n"), 0,
           MDL_E_INPUT, "c.yaml:19: unknown key 'colour' in 'insert[0]'");
    expect("unknown key in run", variant(7, "  maximum_speed_m_s: 2\n"), 0, MDL_E_INPUT,
           "c.yaml:7: unknown key 'maximum_speed_m_s' in 'run'");
    expect("NaN", variant(4, "  duration_s: nan\n"), 0, MDL_E_INPUT,
           "c.yaml:4: duration_s = 'nan': must be finite");
    expect("YAML .nan", variant(4, "  duration_s: .nan\n"), 0, MDL_E_INPUT,
           "c.yaml:4: duration_s = '.nan': not a number");
    expect("NaN in a vector", variant(11, "  - {position_m: [0, .nan, 0.1], radius_m: 0.003, "
                                          "material: abs-particles}\n"),
           0, MDL_E_INPUT, "c.yaml:11: position_m = '.nan'");
    expect("malformed YAML", variant(16, "    lo_m: [0.05, 0, 0.01\n"), 0, MDL_E_INPUT,
           "c.yaml:17:");
    expect("unit mismatch", variant(11, "  - {position_m: [0, 0, 0.1], radius_mm: 3, material: "
                                        "abs-particles}\n"),
           0, MDL_E_INPUT, "c.yaml:11: particles[0].radius_mm: unit mismatch: expected radius_m");
    expect("unit mismatch in a rate", variant(18, "    mass_rate_kg_h: 100\n"), 0, MDL_E_INPUT,
           "c.yaml:18: insert[0].mass_rate_kg_h: unit mismatch: expected mass_rate_kg_s");
    expect("unit missing", variant(4, "  duration: 0.01\n"), 0, MDL_E_INPUT,
           "c.yaml:4: run.duration: unit mismatch: expected duration_s");
    expect("unknown material", variant(2, "materials: [abs-particles, stel]\n"), 0, MDL_E_INPUT,
           "c.yaml:2: materials[1]: material 'stel' is not in");
    expect("unknown material lists the known", variant(2, "materials: [abs-particles, stel]\n"),
           0, MDL_E_INPUT, "(known: steel, glass, abs-printed, abs-particles, plexiglas, rubber)");
    expect("unknown material of a part", variant(9, "  - {type: plane, point_m: [0, 0, 0], "
                                                    "normal: [0, 0, 1], material: glass}\n"),
           0, MDL_E_INPUT, "c.yaml:9: parts[0]: material 'glass' unknown (known: abs-particles, "
                           "steel)");
    expect("unstable dt at init", variant(5, "  dt_s: 1e-4\n"), 1, MDL_E_UNSTABLE,
           "c.yaml:5: run.dt_s: dt_s = 0.0001 is");
    expect("unstable dt fraction at init", variant(5, "  dt_fraction: 1.5\n"), 1, MDL_E_UNSTABLE,
           "c.yaml:5: run.dt_fraction: dt_s =");
    expect("setter refusal re-reported", variant(6, "  gravity: jupiter\n"), 0, MDL_E_INPUT,
           "c.yaml:6: run.gravity: gravity preset 'jupiter' unknown (known: earth, mars, moon)");
    expect("part refusal re-reported", variant(9, "  - {type: plane, point_m: [0, 0, 0], "
                                                  "normal: [0, 0, 0], material: steel}\n"),
           0, MDL_E_INPUT, "c.yaml:9: parts[0]: ");
    expect("overlapping particles", variant(12, "  - {position_m: [0, 0, 0.104], radius_m: "
                                                "0.003, material: abs-particles}\n"),
           0, MDL_E_INPUT, "c.yaml:12: particles[1]: particle 2 at (0, 0, 0.104) m overlaps "
                           "particle 1");
    expect("overfull inserter at init", variant(18, "    count: 100000\n"), 1, MDL_E_INPUT,
           "c.yaml:14: insert[0]: cloud: 100000 particles");
    expect("unknown distribution", variant(19, "    radius: {distribution: lognormal}\n"), 0,
           MDL_E_INPUT, "c.yaml:19: insert[0].radius.distribution: 'lognormal' unknown");
    expect("bad distribution bounds re-reported", variant(19, "    radius: {distribution: "
                                                              "uniform, min_m: 0.004, max_m: "
                                                              "0.002}\n"),
           0, MDL_E_INPUT, "c.yaml:19: insert[0].radius: uniform: min_m = 0.004, max_m = 0.002");
    expect("missing interaction", variant(2, "materials: [abs-particles, steel, {name: sand, "
                                             "poisson: 0.3, shear_modulus_Pa: 1e8, "
                                             "density_kg_m3: 2600}]\n"),
           0, MDL_E_INPUT, "c.yaml:2: materials: no interaction between 'abs-particles' and "
                           "'sand'");
    expect("wrong format tag", variant(1, "elevsim: dem-case-9\n"), 0, MDL_E_INPUT,
           "c.yaml:1: elevsim: 'dem-case-9': this reader knows 'dem-case-1'");
    expect("missing materials file", variant(2, "materials_file: nowhere.yaml\n"
                                                "materials: [abs-particles, steel]\n"),
           0, MDL_E_IO, "c.yaml:2: materials_file: ./nowhere.yaml: cannot open");
    expect("required key", variant(4, ""), 0, MDL_E_INPUT, "required key 'duration_s'");
    expect("interaction with an unloaded material",
           variant(3, "interactions:\n  - {materials: [abs-particles, rubber], restitution: 0.5, "
                      "static_friction: 0.7}\nrun:\n"),
           0, MDL_E_INPUT, "c.yaml:4: interactions[0]: material 'rubber' unknown");
    expect("interaction out of range",
           variant(3, "interactions:\n  - {materials: [abs-particles, steel], restitution: 1.5, "
                      "static_friction: 0.7}\nrun:\n"),
           0, MDL_E_INPUT, "c.yaml:4: restitution = 1.5: must be in [0, 1]");
    expect("interaction with an unknown rolling model",
           variant(3, "interactions:\n  - {materials: [abs-particles, steel], restitution: 0.5, "
                      "static_friction: 0.7, rolling_model: typeZ}\nrun:\n"),
           0, MDL_E_INPUT, "c.yaml:4: interactions[0]: pair abs-particles-steel: rolling model "
                           "'typeZ' unknown");
    return check_summary();
}
