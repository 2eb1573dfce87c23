/* Refusals of a machine that is data name the file, the line and the key, and say
 * what would fit: a casing dimension given by the case, one given by the machine file, one
 * derived from the machine; a capacity the buckets cannot carry (with the largest they carry);
 * a machine with half a motor circuit. The industrial example's files are the base. */
#include "check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/stat.h>
#include <unistd.h>

#include <mdl/cfg.h>
#include <mdl/duty.h>
#include <mdl/elevator.h>
#include <mdl/machine.h>

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) fputs(text, f), fclose(f);
}

/* the example's machine file with `extra` appended */
static void machine_with(const char *src, const char *path, const char *extra)
{
    char in[4096], line[1024];
    snprintf(in, sizeof in, "%s/examples/grain-elevator.machine.yaml", src);
    FILE *f = fopen(in, "r"), *g = fopen(path, "w");
    while (f && g && fgets(line, sizeof line, f)) fputs(line, g);
    if (g) fputs(extra, g), fclose(g);
    if (f) fclose(f);
}

int main(void)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR");
    char text[8192], here[4096], dir[64];
    if (!src) src = getcwd(here, sizeof here) ? strcat(here, "/../..") : "../..";
    /* a directory of its own: the plain and the valgrind run may go at the same time */
    snprintf(dir, sizeof dir, "refusals-%d", (int)getpid());
    if (mkdir(dir, 0777) || chdir(dir)) return printf("cannot work in %s\n", dir), 1;
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_elevator_case *c = NULL;

    /* 1. the case's casing.outer_x_m inside the buckets' sweep (r + reach = 0.43 m) */
    machine_with(src, "refusal.machine.yaml", "");
    snprintf(text, sizeof text,
             "elevsim: coupled-case-1\ndem_case: %s/examples/grain-elevator.dem.yaml\n"
             "machine: refusal.machine.yaml\ndrive: {frequency_Hz: 50, initial_speed_m_s: 2.5}\n"
             "bucket: {material: polyethylene}\ncasing:\n  walls_material: steel\n"
             "  covers_material: glass\n  outer_x_m: 0.40\n", src);
    write_file("refusal-case.yaml", text);
    EXPECT_CODE(mdl_elevator_case_open(m, "refusal-case.yaml", &c), MDL_E_INPUT,
                "outer walls inside the sweep refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "refusal-case.yaml:9: casing.outer_x_m = 0.4", "file:line: key");
    EXPECT_HAS(mdl_ctx_errmsg(m), "give more than 0.43 m", "what would fit");

    /* 2. the machine file's casing.boot_floor_half_m: slopes through the sweep */
    machine_with(src, "refusal.machine.yaml", "casing:\n  boot_floor_half_m: 0.05\n");
    snprintf(text, sizeof text,
             "elevsim: coupled-case-1\ndem_case: %s/examples/grain-elevator.dem.yaml\n"
             "machine: refusal.machine.yaml\ndrive: {frequency_Hz: 50, initial_speed_m_s: 2.5}\n"
             "bucket: {material: polyethylene}\n"
             "casing: {walls_material: steel, covers_material: glass}\n", src);
    write_file("refusal-case.yaml", text);
    EXPECT_CODE(mdl_elevator_case_open(m, "refusal-case.yaml", &c), MDL_E_INPUT,
                "boot slopes through the sweep refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "refusal.machine.yaml:", "the machine file named");
    EXPECT_HAS(mdl_ctx_errmsg(m), "casing.boot_floor_half_m = 0.05", "the key and value");
    EXPECT_HAS(mdl_ctx_errmsg(m), "give more than 0.16", "what would fit");

    /* 2b. an unknown key in the machine file's casing section */
    machine_with(src, "refusal.machine.yaml", "casing:\n  outer_wall_m: 0.6\n");
    EXPECT_CODE(mdl_elevator_case_open(m, "refusal-case.yaml", &c), MDL_E_INPUT,
                "unknown casing key refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "outer_wall_m", "the unknown key named");

    /* 3. a derived dimension that does not fit: named as derived, with the machine file */
    mdl_casing_spec none = mdl_casing_spec_none();
    const mdl_casing_basis b = {0.3, 12, 0.13, 0.125, 0.11, 0.25};
    mdl_casing cas = mdl_casing_derive(&b, &none);
    const mdl_casing_where w = {NULL, NULL, "grain.machine.yaml"};
    cas.outer_x_m = 0.35; /* as if derived from a bucket smaller than the one checked */
    EXPECT_CODE(mdl_casing_check(m, &cas, 0.3, 12, 0.13, 0.11, &w), MDL_E_INPUT, "refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "derived from grain.machine.yaml (no casing.outer_x_m given)",
               "a derived value says so");
    cas = mdl_casing_derive(&b, &none);
    EXPECT_CODE(mdl_casing_check(m, &cas, 0.3, 12, 0.13, 0.11, &w), MDL_OK,
                "the derived casing itself passes");

    /* 4. a capacity the buckets cannot carry */
    machine_with(src, "refusal.machine.yaml", "");
    write_file("refusal-drive.yaml", "machine: refusal.machine.yaml\nload:\n"
                                     "  mass_rate_t_h: 50\n  material: wheat\n");
    mdl_cfg *cfg = NULL;
    drive_params P;
    mdl_duty_info info;
    drive_analytic_load L;
    EXPECT_CODE(mdl_machine_load(m, "refusal.machine.yaml", &P), MDL_OK, "machine");
    EXPECT_CODE(mdl_cfg_open(m, "refusal-drive.yaml", &cfg), MDL_OK, "drive case");
    EXPECT_CODE(mdl_duty_read_load(m, mdl_node_child(mdl_cfg_root(cfg), "load"),
                                   "refusal.machine.yaml", &P, 2.5, &L, &info),
                MDL_E_INPUT, "50 t/h refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "refusal-drive.yaml:3: mass_rate_t_h = 50", "file:line: key");
    EXPECT_HAS(mdl_ctx_errmsg(m), "at most 33.56 t/h", "the largest capacity at that speed");
    mdl_cfg_close(&cfg);
    write_file("refusal-drive.yaml", "machine: refusal.machine.yaml\nload:\n"
                                     "  mass_rate_t_h: 24\n  material: wheat\n");
    EXPECT_CODE(mdl_cfg_open(m, "refusal-drive.yaml", &cfg), MDL_OK, "drive case");
    EXPECT_CODE(mdl_duty_read_load(m, mdl_node_child(mdl_cfg_root(cfg), "load"),
                                   "refusal.machine.yaml", &P, 2.5, &L, &info), MDL_OK,
                "24 t/h carried");
    EXPECT_REL(L.filling_factor, 24 / 33.56, 1e-3, "filling factor 24 / 33.56");
    EXPECT_REL(L.bulk_density_kg_m3, 770, 0, "wheat's bulk density from the library");
    mdl_cfg_close(&cfg);

    /* 5. half a motor circuit */
    machine_with(src, "refusal.machine.yaml", "");
    {
        char in[4200], line[1024];
        snprintf(in, sizeof in, "%s/examples/grain-elevator.machine.yaml", src);
        FILE *f = fopen(in, "r"), *g = fopen("refusal.machine.yaml", "w");
        while (f && g && fgets(line, sizeof line, f)) {
            fputs(line, g);
            if (!strncmp(line, "  poles: 4", 10)) fputs("  Rs_ohm: 0.6\n", g);
        }
        if (f) fclose(f);
        if (g) fclose(g);
    }
    EXPECT_CODE(mdl_machine_load(m, "refusal.machine.yaml", &P), MDL_E_INPUT,
                "half a circuit refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "motor.Rr_ohm missing: give the whole equivalent circuit",
               "the missing key and what would fit");
    mdl_ctx_free(&m);
    return check_summary();
}
