/* The coupled case reader (mdl/elevator.h): the shipped default case opens into a DEM ctx with
 * the casing parts, the sheet's bucket, the machine with its overrides; and wrong input is
 * refused naming file, line and key (unknown key, unknown material, bad override). */
#include <stdlib.h>

#include "check.h"

#include <dem/dem.h>
#include <dem/part.h>
#include <mdl/elevator.h>

static const char *write_case(const char *name, const char *text)
{
    FILE *f = fopen(name, "w");
    if (!f) return NULL;
    fputs(text, f);
    fclose(f);
    return name;
}

int main(void)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR");
    char path[4096], dem_path[4096];
    snprintf(path, sizeof path, "%s/examples/validation-default.yaml", src ? src : "../..");
    snprintf(dem_path, sizeof dem_path, "%s/examples/validation-default.dem.yaml",
             src ? src : "../..");
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_elevator_case *c = NULL;
    int rc = mdl_elevator_case_open(m, path, &c);
    EXPECT_CODE(rc, MDL_OK, "the default case opens");
    if (rc) {
        printf("%s\n", mdl_ctx_errmsg(m));
        return check_summary();
    }
    const mdl_elevator_settings *s = mdl_elevator_case_get_settings(c);
    const drive_params *p = mdl_elevator_case_get_machine(c);
    dem_ctx *d = mdl_elevator_case_get_dem(c);
    EXPECT_REL(s->frequency_Hz, 40, 0, "drive.frequency_Hz");
    EXPECT_REL(p->head_height_m, 1.60, 0, "machine head height [m]");
    EXPECT_REL(p->n_buckets, 18, 0, "machine bucket count");
    EXPECT_TRUE(s->parametric_bucket && s->bucket_nv == MDL_BUCKET_NV &&
                s->bucket_nt == MDL_BUCKET_NT, "the sheet's parametric bucket");
    double cav;
    mdl_bucket_volumes(m, &s->bucket, NULL, &cav);
    EXPECT_REL(s->bucket_cavity_m3, cav, 1e-12, "bucket cavity V_k [m^3]");
    EXPECT_REL(s->bucket.rear_offset_m, 0.002, 1e-12, "rear wall on the 4 mm belt's face [m]");
    EXPECT_TRUE(s->casing, "casing on");
    EXPECT_CODE(s->drum_first_part, s->casing_first_part + MDL_CASING_N,
                "the two drums follow the casing parts");
    EXPECT_CODE(dem_part_count(d), s->drum_first_part + 2,
                "casing and drum parts made (buckets come with the sim)");
    EXPECT_REL(s->drum_outer_radius_m, 0.127, 1e-12, "drum + belt half thickness [m]");
    int steel;
    dem_material_find(d, "steel", &steel);
    EXPECT_CODE(s->casing_material, steel, "casing walls are steel");
    EXPECT_TRUE(s->duration_s > 0 && s->duration_s == s->run->duration_s, "duration from the DEM case");
    mdl_elevator_case_close(&c);

    /* errors */
    char text[8192];
    snprintf(text, sizeof text,
             "elevsim: coupled-case-1\ndem_case: %s\ndrive: {frequency_Hz: 40}\ncolour: red\n",
             dem_path);
    rc = mdl_elevator_case_open(m, write_case("bad_key.yaml", text), &c);
    EXPECT_CODE(rc, MDL_E_INPUT, "unknown key refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "colour", "message names the key");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad_key.yaml:4", "message names file and line");
    snprintf(text, sizeof text,
             "elevsim: coupled-case-1\ndem_case: %s\ndrive: {frequency_Hz: 40}\n"
             "bucket: {material: unobtainium}\n", dem_path);
    rc = mdl_elevator_case_open(m, write_case("bad_mat.yaml", text), &c);
    EXPECT_CODE(rc, MDL_E_INPUT, "unknown material refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "unobtainium", "message names the material");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad_mat.yaml:4", "and file:line");
    snprintf(text, sizeof text,
             "elevsim: coupled-case-1\ndem_case: %s\ndrive: {frequency_Hz: 40}\n"
             "machine_overrides:\n  takeup_force_N: 150\n", dem_path);
    rc = mdl_elevator_case_open(m, write_case("override.yaml", text), &c);
    EXPECT_CODE(rc, MDL_OK, "override case opens");
    if (!rc) EXPECT_REL(mdl_elevator_case_get_machine(c)->takeup_force_N, 150, 0,
                        "takeup_force_N overridden [N]");
    mdl_elevator_case_close(&c);
    snprintf(text, sizeof text,
             "elevsim: coupled-case-1\ndem_case: %s\ndrive: {frequency_Hz: 40}\n"
             "machine_overrides:\n  takeup_farce_N: 150\n", dem_path);
    rc = mdl_elevator_case_open(m, write_case("bad_override.yaml", text), &c);
    EXPECT_CODE(rc, MDL_E_INPUT, "unknown override refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "takeup_farce_N", "message names it");
    /* a file the case names fails: the case's file:line and key come first */
    rc = mdl_elevator_case_open(m, write_case("no_dem.yaml", "elevsim: coupled-case-1\n"
                                              "dem_case: no-such.dem.yaml\n"), &c);
    EXPECT_CODE(rc, MDL_E_IO, "missing DEM case");
    EXPECT_HAS(mdl_ctx_errmsg(m), "no_dem.yaml:2: dem_case: no-such.dem.yaml: cannot open",
               "the referencing case's line, then the DEM case's own message");
    snprintf(text, sizeof text, "elevsim: coupled-case-1\ndem_case: %s\n"
             "machine: no-such-machine.yaml\n", dem_path);
    rc = mdl_elevator_case_open(m, write_case("no_machine.yaml", text), &c);
    EXPECT_TRUE(rc != MDL_OK, "missing machine file");
    EXPECT_HAS(mdl_ctx_errmsg(m), "no_machine.yaml:3: machine: ", "machine: case line first");
    snprintf(text, sizeof text, "elevsim: coupled-case-1\ndem_case: %s\ndrive: {frequency_Hz: 40}\n"
             "bucket: {stl_file: no-such-bucket.stl}\n", dem_path);
    rc = mdl_elevator_case_open(m, write_case("no_stl.yaml", text), &c);
    EXPECT_TRUE(rc != MDL_OK, "missing bucket STL");
    EXPECT_HAS(mdl_ctx_errmsg(m), "no_stl.yaml:4: bucket.stl_file: ", "STL: case line first");
    mdl_ctx_free(&m);
    return check_summary();
}
