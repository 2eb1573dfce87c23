/* The case keys of clumps (docs/case-format.md): a `clumps:` table with a preset (cube8 with
 * edge_m, grit_5x5x8) and an explicit member list, an explicit body in `particles`, and a clump
 * inserter in `insert` (random poses from the seed: the same seed gives the same poses, another
 * seed others). The loaded bodies have the preset's mass; the run steps. Bad input is refused
 * with file:line and the key: unknown key, unit mismatch, unknown preset, preset and members
 * both, cube8 without edge_m, radius too large, an unknown clump name, a sphere-only key on a
 * clump inserter, a zero quaternion. A type distribution (clump: [a, b] with mass_fraction)
 * gives the number fractions its mass fractions imply. run.coarse_grain: 2 doubles the grains and the spheres and
 * divides the inserters' counts by 8. Public API only. */
#include <mdl/dem_case.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <dem/dem.h>
#include <dem/clump.h>

#include "check.h"

static const char *good =
    "elevsim: dem-case-1\n"                                                          /*  1 */
    "materials: [abs-particles, steel]\n"                                            /*  2 */
    "run: {duration_s: 0.01, dt_fraction: 0.2, max_impact_speed_m_s: 2, seed: 3}\n" /*  3 */
    "parts:\n"                                                                       /*  4 */
    "  - {type: plane, point_m: [0, 0, 0], normal: [0, 0, 1], material: steel}\n"    /*  5 */
    "clumps:\n"                                                                      /*  6 */
    "  cube: {material: abs-particles, preset: cube8, edge_m: 0.01}\n"               /*  7 */
    "  grit: {material: abs-particles, preset: grit_5x5x8}\n"                        /*  8 */
    "  dumbbell:\n"                                                                  /*  9 */
    "    material: abs-particles\n"                                                  /* 10 */
    "    members:\n"                                                                 /* 11 */
    "      - {offset_m: [0, 0, -0.003], radius_m: 0.003}\n"                          /* 12 */
    "      - {offset_m: [0, 0, 0.003], radius_m: 0.003}\n"                           /* 13 */
    "particles:\n"                                                                   /* 14 */
    "  - {clump: cube, position_m: [0, 0, 0.05], orientation: [1, 0, 0, 0.2], spin_rad_s: [0, 0, 3]}\n" /* 15 */
    "  - {position_m: [0.05, 0, 0.05], radius_m: 0.003, material: abs-particles}\n"  /* 16 */
    "insert:\n"                                                                      /* 17 */
    "  - {name: grains, type: box, clump: grit, count: 20, lo_m: [-0.05, -0.05, 0.1], hi_m: [0.05, 0.05, 0.15]}\n" /* 18 */
    "  - {type: cylinder, clump: dumbbell, count: 5, base_m: [0, 0, 0.2], radius_m: 0.03, length_m: 0.03}\n"; /* 19 */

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

static void refused(const char *text, const char *sub, const char *what)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_dem_case *c = NULL;
    int rc = mdl_dem_case_open_string(m, "c.yaml", text, ".", &c);
    EXPECT_CODE(rc, MDL_E_INPUT, what);
    EXPECT_HAS(mdl_ctx_errmsg(m), sub, what);
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
}

/* Load, init, return the pose of the first inserted grit body. */
static int load(const char *text, double x[3], dem_ctx **keep, mdl_dem_case **cc, mdl_ctx **mm)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_dem_case *c = NULL;
    int rc = mdl_dem_case_open_string(m, "c.yaml", text, ".", &c);
    if (!rc) rc = mdl_dem_case_init(m, c);
    if (rc) printf("load: %s\n", mdl_ctx_errmsg(m));
    if (!rc) {
        dem_clump b;
        dem_clump_get(mdl_dem_case_get_ctx(c), 1, &b);
        memcpy(x, b.x_m, 3 * sizeof *x);
    }
    *keep = c ? mdl_dem_case_get_ctx(c) : NULL;
    *cc = c;
    *mm = m;
    return rc;
}

int main(void)
{
    double x1[3], x2[3], x3[3];
    dem_ctx *d;
    mdl_dem_case *c;
    mdl_ctx *m;
    EXPECT_CODE(load(good, x1, &d, &c, &m), MDL_OK, "the good case loads and initialises");
    if (d) {
        EXPECT_TRUE(dem_clump_type_count(d) == 3, "three clump types");
        EXPECT_TRUE(dem_clump_count(d) == 26, "1 explicit + 20 grit + 5 dumbbell bodies");
        EXPECT_TRUE(dem_particle_count(d) == 8 + 1 + 20 * 16 + 5 * 2, "members and the sphere");
        int ty;
        dem_clump_type_find(d, "grit", &ty);
        dem_clump_props p;
        dem_clump_type_get_props(d, ty, &p);
        dem_clump b;
        dem_clump_get(d, 0, &b);
        EXPECT_REL(b.q[3] / b.q[0], 0.2, 1e-12, "the orientation as given (normalised)");
        EXPECT_ABS(b.w_rad_s[2], 3.0, 1e-12, "the spin as given [rad/s]");
        dem_particle_view v;
        dem_particle_get_view(d, &v);
        double mg = 0;
        for (size_t i = 0; i < v.n; i++)
            if (v.clump[i] >= 1 && v.clump[i] <= 20) mg += v.m[i];
        EXPECT_REL(mg, 20 * p.mass_kg, 1e-12, "20 grit bodies of the preset's mass");
        EXPECT_CODE(dem_ctx_step(d, 200), DEM_OK, "steps");
    }
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    /* a type distribution: clump: [grit, cube] by mass fraction 1:1, 60 bodies; the number
     * fraction of grit is (1/M_grit)/(1/M_grit + 1/M_cube); placed heaviest first */
    EXPECT_CODE(load(variant(18, "  - {name: grains, type: box, clump: [grit, cube], mass_fraction: [0.5, 0.5], "
                                 "count: 60, lo_m: [-0.05, -0.05, 0.1], hi_m: [0.05, 0.05, 0.15]}\n"),
                     x3, &d, &c, &m), MDL_OK, "a clump type distribution loads");
    if (d) {
        int tg, tc;
        dem_clump_type_find(d, "grit", &tg);
        dem_clump_type_find(d, "cube", &tc);
        dem_clump_props pg, pc;
        dem_clump_type_get_props(d, tg, &pg);
        dem_clump_type_get_props(d, tc, &pc);
        const double fg = (1 / pg.mass_kg) / (1 / pg.mass_kg + 1 / pc.mass_kg);
        long ng = 0, first_grit = -1, cube_after = 0;
        for (long b = 1; b <= 60; b++) {
            dem_clump cb;
            dem_clump_get(d, b, &cb);
            if (cb.type == tg) {
                ng++;
                if (first_grit < 0) first_grit = b;
            } else if (first_grit >= 0) {
                cube_after++;
            }
        }
        const double sd = sqrt(60 * fg * (1 - fg));
        printf("type distribution: %ld grit of 60 (expected %.1f, sd %.1f)\n", ng, 60 * fg, sd);
        EXPECT_ABS((double)ng, 60 * fg, 4 * sd, "grit count: number fraction from the mass fractions (4 sd)");
        EXPECT_TRUE(ng > 0 && ng < 60 && cube_after == 0, "both types, the heavier placed first");
    }
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    /* a mass-rate clump inserter: 0.5 kg/s of grit from t = 0 for 0.02 s: a body is due when the
     * schedule reaches the placed mass + half a body, so 0.01 kg in bodies of M at the end */
    EXPECT_CODE(load(variant(18, "  - {name: grains, type: box, clump: grit, mass_rate_kg_s: 0.5, "
                                 "duration_s: 0.02, lo_m: [-0.05, -0.05, 0.1], hi_m: [0.05, 0.05, 0.15]}\n"),
                     x3, &d, &c, &m), MDL_OK, "a mass-rate clump inserter loads");
    if (d) {
        int tg;
        dem_clump_type_find(d, "grit", &tg);
        dem_clump_props pg;
        dem_clump_type_get_props(d, tg, &pg);
        const long before = dem_clump_count(d);
        EXPECT_CODE(dem_ctx_step(d, (long)ceil(0.025 / dem_ctx_get_dt(d))), DEM_OK, "steps");
        dem_clump_insert_stats st;
        EXPECT_CODE(dem_clump_insert_get_stats(d, 0, &st), DEM_OK, "stats");
        printf("mass rate from the case: %ld bodies before the steps, %ld placed, %.5g kg, done %d\n",
               before, st.placed, st.mass_kg, st.done);
        EXPECT_ABS(st.mass_kg, 0.01, 0.5 * pg.mass_kg, "0.5 kg/s x 0.02 s placed, within half a body [kg]");
        EXPECT_TRUE(st.done && dem_clump_count(d) == before + st.placed, "done, bodies added in the steps");
    }
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    refused(variant(18, "  - {name: grains, type: box, clump: grit, count: 5, mass_rate_kg_s: 0.5, "
                        "lo_m: [-0.05, -0.05, 0.1], hi_m: [0.05, 0.05, 0.15]}\n"),
            "c.yaml:18: insert[0]: grains: a mass rate (mass_rate_kg_s = 0.5) takes no count (5)",
            "count with a mass rate");
    refused(variant(18, "  - {name: grains, type: box, clump: [grit, cube], mass_fraction: [1], count: 6, "
                        "lo_m: [-0.05, -0.05, 0.1], hi_m: [0.05, 0.05, 0.15]}\n"),
            "c.yaml:18: insert[0].mass_fraction: 1 values for 2 clump types", "fraction count");
    /* coarse graining x2: grains x2 in size (mass x8), inserter counts / 8 (rounded), the
     * explicit sphere's radius x2 */
    {
        double mass1 = 0;
        load(good, x2, &d, &c, &m);
        int ty;
        dem_clump_props p;
        dem_clump_type_find(d, "cube", &ty);
        dem_clump_type_get_props(d, ty, &p);
        mass1 = p.mass_kg;
        mdl_dem_case_close(&c);
        mdl_ctx_free(&m);
        EXPECT_CODE(load(variant(3, "run: {duration_s: 0.01, dt_fraction: 0.2, "
                                    "max_impact_speed_m_s: 2, seed: 3, coarse_grain: 2}\n"),
                         x3, &d, &c, &m), MDL_OK, "coarse_grain: 2 loads");
        if (d) {
            dem_clump_type_find(d, "cube", &ty);
            dem_clump_type_get_props(d, ty, &p);
            EXPECT_REL(p.mass_kg, 8 * mass1, 1e-3, "coarse grained cube: 8 x the mass");
            EXPECT_TRUE(dem_clump_count(d) == 1 + 3 + 1, "counts / 8: 1 + round(20/8) + round(5/8)");
            dem_particle_view v;
            dem_particle_get_view(d, &v);
            double rs = 0;
            for (size_t i = 0; i < v.n; i++)
                if (v.clump[i] < 0) rs = v.r[i];
            EXPECT_REL(rs, 0.006, 1e-12, "coarse grained sphere radius x2 [m]");
        }
        mdl_dem_case_close(&c);
        mdl_ctx_free(&m);
    }
    load(good, x2, &d, &c, &m);
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    load(variant(3, "run: {duration_s: 0.01, dt_fraction: 0.2, max_impact_speed_m_s: 2, seed: 4}\n"),
         x3, &d, &c, &m);
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    EXPECT_TRUE(!memcmp(x1, x2, sizeof x1), "same seed: the same random poses");
    EXPECT_TRUE(memcmp(x1, x3, sizeof x1) != 0, "another seed: other poses");

    refused(variant(7, "  cube: {material: abs-particles, preset: cube8, edge_m: 0.01, colour: red}\n"),
            "c.yaml:7", "unknown key in a clump type");
    refused(variant(7, "  cube: {material: abs-particles, preset: cube8, edge_mm: 10}\n"),
            "unit mismatch: expected edge_m", "unit mismatch");
    refused(variant(8, "  grit: {material: abs-particles, preset: grit_1x1x1}\n"),
            "c.yaml:8: clumps.grit.preset: 'grit_1x1x1' unknown (known: cube8", "unknown preset");
    refused(variant(7, "  cube: {material: abs-particles, preset: cube8}\n"),
            "clumps.cube.edge_m: required", "cube8 without edge_m");
    refused(variant(7, "  cube: {material: abs-particles, preset: cube8, edge_m: 0.01, radius_m: 0.006}\n"),
            "c.yaml:7: clumps.cube.radius_m = 0.006: must be <= edge_m/2", "radius too large");
    refused(variant(8, "  grit: {material: abs-particles, preset: grit_5x5x8, edge_m: 0.01}\n"),
            "fixed dimensions", "edge_m on a grit preset");
    refused(variant(10, "    material: abs-particles\n    preset: cube8\n"),
            "c.yaml:10: clumps.dumbbell: give either preset or members", "preset and members");
    refused(variant(12, "      - {offset_m: [0, 0, -0.003], radius_mm: 3}\n"),
            "c.yaml:12: clumps.dumbbell.members[0].radius_mm: unit mismatch", "member unit mismatch");
    refused(variant(15, "  - {clump: cubes, position_m: [0, 0, 0.05]}\n"),
            "c.yaml:15: particles[0]: clump type 'cubes' unknown (known: cube, grit, dumbbell)",
            "unknown clump name");
    refused(variant(15, "  - {clump: cube, position_m: [0, 0, 0.05], orientation: [0, 0, 0, 0]}\n"),
            "c.yaml:15: particles[0]: clump 0: orientation quaternion is zero", "zero quaternion");
    refused(variant(15, "  - {clump: cube, position_m: [0, 0, 0.05], radius_m: 0.003}\n"),
            "c.yaml:15: unknown key 'radius_m'", "sphere key on a body");
    refused(variant(18, "  - {name: grains, type: box, clump: grit, count: 20, material: steel, lo_m: [-0.05, -0.05, 0.1], hi_m: [0.05, 0.05, 0.15]}\n"),
            "insert[0].material: not for a clump inserter", "material on a clump inserter");
    refused(variant(18, "  - {name: grains, type: rectangle, clump: grit, count: 20}\n"),
            "insert[0].type: 'rectangle' unknown for a clump inserter", "rectangle for clumps");
    refused(variant(18, "  - {name: grains, type: box, clump: grit, lo_m: [-0.05, -0.05, 0.1], hi_m: [0.05, 0.05, 0.15]}\n"),
            "c.yaml:18", "clump inserter without count");
    return check_summary();
}
