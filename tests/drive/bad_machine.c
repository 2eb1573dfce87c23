/* Bad machine files: each error names the file, the line and the key. */
#include "drive_test.h"
#include "check.h"

#include <string.h>

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    rewind(f);
    char *s = malloc(n + 1);
    if (fread(s, 1, n, f) != (size_t)n) n = 0;
    s[n] = 0;
    fclose(f);
    return s;
}

/* Write the shipped file with `from` replaced by `to` to path; returns 0 on success. */
static int variant(const char *src, const char *path, const char *from, const char *to)
{
    const char *at = strstr(src, from);
    if (!at) return -1;
    FILE *f = fopen(path, "w");
    fwrite(src, 1, at - src, f);
    fputs(to, f);
    fputs(at + strlen(from), f);
    fclose(f);
    return 0;
}

int main(void)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    char path[4096];
    mdl_machine_path(m, "validation-elevator", path, sizeof path);
    char *src = slurp(path);
    EXPECT_TRUE(src != NULL, "shipped machine file readable");
    drive_params p;
    EXPECT_CODE(mdl_machine_load(m, path, &p), MDL_OK, "shipped machine loads");
    EXPECT_REL(p.takeup_force_N, 200, 0, "take-up force from file");

    /* a misspelt key (line 16 of the shipped file: EA_N) */
    variant(src, "bad1.yaml", "  EA_N: 1.0e5", "  EA_Nm: 1.0e5");
    EXPECT_CODE(mdl_machine_load(m, "bad1.yaml", &p), MDL_E_INPUT, "misspelt key refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad1.yaml:", "message names the file");
    EXPECT_HAS(mdl_ctx_errmsg(m), "EA_N", "message names the key");
    /* an out-of-range value, naming line and key */
    variant(src, "bad2.yaml", "  efficiency: 0.75", "  efficiency: 1.75");
    EXPECT_CODE(mdl_machine_load(m, "bad2.yaml", &p), MDL_E_INPUT, "efficiency 1.75 refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad2.yaml:51: efficiency = 1.75", "file:line: key = value");
    /* an unknown key */
    variant(src, "bad3.yaml", "  force_N: 200", "  force_N: 200\n  forse_N: 300");
    EXPECT_CODE(mdl_machine_load(m, "bad3.yaml", &p), MDL_E_INPUT, "unknown key refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad3.yaml:33: unknown key 'forse_N'", "unknown key: file:line: key");
    /* a bad take-up type */
    variant(src, "bad4.yaml", "  type: gravity ", "  type: screw ");
    EXPECT_CODE(mdl_machine_load(m, "bad4.yaml", &p), MDL_E_INPUT, "take-up type refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad4.yaml:31: takeup.type = 'screw'", "type: file:line: key");
    /* overrides by flat name */
    mdl_machine_load(m, path, &p);
    EXPECT_CODE(mdl_machine_override(m, &p, "takeup_force_N", 300, "rec.csv:2"), MDL_OK, "override");
    EXPECT_REL(p.takeup_force_N, 300, 0, "override applied");
    EXPECT_CODE(mdl_machine_override(m, &p, "takeup_forse_N", 300, "rec.csv:3"), MDL_E_INPUT,
                "unknown override refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "rec.csv:3: unknown parameter 'takeup_forse_N'", "override message");
    /* the drive checks what it is given, too */
    p.belt_EA_N = -1;
    drive_ctx *c = NULL;
    EXPECT_CODE(drive_ctx_create(&p, &c), DRIVE_E_INPUT, "negative EA refused by drive");
    EXPECT_HAS(drive_ctx_errmsg(c), "belt_EA_N = -1", "drive names the parameter");
    drive_ctx_free(&c);
    /* a key in other units than SI, named as a unit mismatch (line 6: drums.radius_m) */
    variant(src, "bad_unit.yaml", "  radius_m:", "  radius_mm:");
    EXPECT_CODE(mdl_machine_load(m, "bad_unit.yaml", &p), MDL_E_INPUT, "radius_mm refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad_unit.yaml:6: drums.radius_mm: unit mismatch: expected "
               "radius_m", "unit hint as in the DEM cases");
    /* an odd pole count (no motor has one), in the file and as an override */
    variant(src, "bad_poles.yaml", "  poles: 4 ", "  poles: 3 ");
    EXPECT_CODE(mdl_machine_load(m, "bad_poles.yaml", &p), MDL_E_INPUT, "3 poles refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "bad_poles.yaml:37: motor.poles = 3: must be even",
               "poles: file:line: key = value");
    EXPECT_CODE(mdl_machine_load(m, path, &p), MDL_OK, "shipped machine loads");
    EXPECT_CODE(mdl_machine_override(m, &p, "motor_poles", 5, "case.yaml:9"), MDL_E_INPUT,
                "override 5 poles refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "case.yaml:9: motor_poles = 5: must be even", "override msg");
    p.motor_poles = 3;
    drive_ctx *dc = NULL;
    EXPECT_CODE(drive_ctx_create(&p, &dc), DRIVE_E_INPUT, "drive refuses 3 poles");
    drive_ctx_free(&dc);
    free(src);
    mdl_ctx_free(&m);
    return check_summary();
}
