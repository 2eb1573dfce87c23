/* The recording reader (mdl/recording.h) on good and bad files: a bad file is rejected with the
 * file, line and column named, and no recording is returned (nothing half-read). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mdl/recording.h>

#include "check.h"

static const char *head = "# elevsim-measurement v1\n# machine: validation-elevator\n"
                          "# filling: none            (none | direct-flow | scooping | bucket-discharge)\n"
                          "# takeup_force_N: 180\n# note: empty run, frequency steps\n";

static void put(const char *path, const char *a, const char *b)
{
    FILE *f = fopen(path, "w");
    if (!f) exit(1);
    fputs(a, f);
    fputs(b, f);
    fclose(f);
}

/* Open a bad file: expect MDL_E_INPUT, *out NULL and a message containing want. */
static void bad(mdl_ctx *ctx, const char *name, const char *hdr, const char *body, const char *want)
{
    put(name, hdr, body);
    mdl_recording *r = (mdl_recording *)1;
    int rc = mdl_recording_open(ctx, name, &r);
    char what[256];
    snprintf(what, sizeof what, "%s rejected", name);
    EXPECT_CODE(rc, MDL_E_INPUT, what);
    EXPECT_TRUE(r == NULL, "nothing half-read: no recording returned");
    EXPECT_HAS(mdl_ctx_errmsg(ctx), want, name);
}

int main(void)
{
    mdl_ctx *ctx = NULL;
    mdl_ctx_create(&ctx);
    const char *cols = "time_s,vfd_frequency_Hz,feed_rate_kg_s,motor_power_W,motor_current_A,drum_speed_rpm,"
                       "takeup_position_m\n";
    /* a good file, uneven sampling and a missing sample */
    char body[1024];
    snprintf(body, sizeof body, "%s0.000,20.0,0.0,95.1,0.52,29.8,0.00012\n0.010,20.0,0.0,95.3,,29.9,0.00012\n"
                                "0.025,20.0,0.0,95.2,0.52,29.9,0.00013\n", cols);
    put("good.csv", head, body);
    mdl_recording *r = NULL;
    int rc = mdl_recording_open(ctx, "good.csv", &r);
    EXPECT_CODE(rc, MDL_OK, "good file reads");
    if (!r) return check_summary();
    EXPECT_TRUE(mdl_recording_get_n_rows(r) == 3, "3 rows");
    EXPECT_TRUE(mdl_recording_get_n_cols(r) == 7, "7 columns");
    const mdl_recording_header *h = mdl_recording_get_header(r);
    EXPECT_HAS(h->machine, "validation-elevator", "machine");
    EXPECT_HAS(h->filling, "none", "filling (first word)");
    EXPECT_TRUE(h->n_overrides == 1 && !strcmp(h->override_key[0], "takeup_force_N"), "one override");
    EXPECT_ABS(h->override_value[0], 180, 0, "takeup_force_N value");
    EXPECT_TRUE(h->override_line[0] == 4, "override line 4");
    EXPECT_TRUE(isnan(mdl_recording_get_column(r, "motor_current_A")[1]), "empty field is a missing sample");
    EXPECT_ABS(mdl_recording_get_column(r, "drum_speed_rpm")[2], 29.9, 1e-12, "value");
    EXPECT_TRUE(mdl_recording_get_column(r, "belt_speed_m_s") == NULL, "absent column is NULL");
    EXPECT_TRUE(mdl_recording_col_kind("vfd_frequency_Hz") == MDL_REC_INPUT, "frequency is an input");
    EXPECT_TRUE(mdl_recording_col_kind("motor_power_W") == MDL_REC_OUTPUT, "power is an output");
    /* round trip through the writer */
    {
        const char *names[7];
        const double *c[7];
        for (int i = 0; i < 7; i++) {
            names[i] = mdl_recording_get_col_name(r, i);
            c[i] = mdl_recording_get_column(r, names[i]);
        }
        rc = mdl_recording_write(ctx, "roundtrip.csv", h, 7, names, 3, c, NULL);
        EXPECT_CODE(rc, MDL_OK, "write");
        mdl_recording *r2 = NULL;
        rc = mdl_recording_open(ctx, "roundtrip.csv", &r2);
        EXPECT_CODE(rc, MDL_OK, "round trip reads");
        if (r2) {
            EXPECT_ABS(mdl_recording_get_column(r2, "motor_power_W")[1], 95.3, 1e-12, "round-trip value");
            EXPECT_TRUE(isnan(mdl_recording_get_column(r2, "motor_current_A")[1]), "round-trip missing sample");
            EXPECT_ABS(mdl_recording_get_header(r2)->override_value[0], 180, 0, "round-trip override");
        }
        mdl_recording_close(&r2);
    }
    mdl_recording_close(&r);
    EXPECT_TRUE(r == NULL, "close NULLs the handle");

    /* bad files: file, line, column named */
    snprintf(body, sizeof body, "%s0.000,20.0,0.0,95.1,0.52,29.8,0.00012\n0.010,20.0,0.0,9x5.3,0.52,29.9,0.00012\n", cols);
    bad(ctx, "badnum.csv", head, body, "badnum.csv:8:4 (motor_power_W): bad number '9x5.3'");
    snprintf(body, sizeof body, "%s0.010,20.0,0.0,95.1,0.52,29.8,0.00012\n0.010,20.0,0.0,95.3,0.52,29.9,0.00012\n", cols);
    bad(ctx, "time.csv", head, body, "time.csv:8:1 (time_s): time 0.01 not after 0.01");
    bad(ctx, "unit.csv", head, "time_s,vfd_frequency_Hz,drum_speed_rad_s\n0,20,3\n1,20,3\n",
        "unit.csv:6:3: column 'drum_speed_rad_s': wrong unit suffix 'rad_s' (want drum_speed_rpm)");
    bad(ctx, "col.csv", head, "time_s,vfd_frequency_Hz,motor_power_W,torque_x\n0,20,3,1\n1,20,3,1\n",
        "col.csv:6:4: column 'torque_x': unknown column");
    bad(ctx, "key.csv", "# elevsim-measurement v1\n# machine: validation-elevator\n# belt_stiffness: 3\n",
        "time_s,vfd_frequency_Hz,motor_power_W\n0,20,3\n1,20,3\n", "key.csv:3: unknown header key 'belt_stiffness'");
    bad(ctx, "nomachine.csv", "# elevsim-measurement v1\n# note: x\n", "time_s,vfd_frequency_Hz,motor_power_W\n0,20,3\n",
        "nomachine.csv:3: header has no 'machine' key");
    snprintf(body, sizeof body, "%s0.000,20.0,0.0,95.1,0.52,29.8,0.00012\n0.010,20.0,0.0,95.3,0.52\n", cols);
    bad(ctx, "short.csv", head, body, "short.csv:8:6 (drum_speed_rpm): row has 5 fields, want 7");
    bad(ctx, "noout.csv", head, "time_s,vfd_frequency_Hz\n0,20\n1,20\n", "noout.csv:6: need at least one input and one output");
    bad(ctx, "version.csv", "# elevsim-measurement v2\n# machine: validation-elevator\n",
        "time_s,vfd_frequency_Hz,motor_power_W\n0,20,3\n1,20,3\n", "version.csv:1:1: first line must be");
    bad(ctx, "override.csv", "# elevsim-measurement v1\n# machine: validation-elevator\n# gear_efficiency: high\n",
        "time_s,vfd_frequency_Hz,motor_power_W\n0,20,3\n1,20,3\n", "override.csv:3: gear_efficiency = 'high': not a number");
    bad(ctx, "inf.csv", head, "time_s,vfd_frequency_Hz,motor_power_W\n0,20,inf\n1,20,3\n", "inf.csv:7:3 (motor_power_W): bad number 'inf'");
    /* bounded replays and no silent NaN: the span, an empty column, strict numbers */
    bad(ctx, "span.csv", head, "time_s,vfd_frequency_Hz,motor_power_W\n0,20,3\n1e9,20,3\n",
        "span.csv:8:1 (time_s): the recording spans 1e+09 s (0 to 1e+09 s), more than 86400 s");
    bad(ctx, "empty_col.csv", head, "time_s,vfd_frequency_Hz,motor_power_W\n0,20,\n1,20,\n",
        "empty_col.csv:6:3: column 'motor_power_W' has no samples");
    bad(ctx, "hex.csv", head, "time_s,vfd_frequency_Hz,motor_power_W\n0,0x14,3\n1,20,3\n",
        "hex.csv:7:2 (vfd_frequency_Hz): bad number '0x14'");
    /* inputs the machine cannot be given (validation elevator: converter 20..100 Hz) */
    put("vfd.csv", head, "time_s,vfd_frequency_Hz,motor_power_W\n0,20,3\n1,1e6,3\n");
    mdl_recording *rv = NULL;
    EXPECT_CODE(mdl_recording_open(ctx, "vfd.csv", &rv), MDL_OK, "vfd.csv reads");
    if (rv) {
        EXPECT_CODE(mdl_recording_check_machine(ctx, rv), MDL_E_INPUT, "1 MHz refused");
        EXPECT_HAS(mdl_ctx_errmsg(ctx), "vfd.csv:8:2 (vfd_frequency_Hz): 1000000 outside the "
                   "converter's range vfd.f_min_Hz..f_max_Hz [20, 100]", "vfd range message");
    }
    mdl_recording_close(&rv);
    EXPECT_CODE(mdl_recording_open(ctx, "good.csv", &rv), MDL_OK, "good.csv reads");
    EXPECT_CODE(rv ? mdl_recording_check_machine(ctx, rv) : -99, MDL_OK, "good.csv fits");
    mdl_recording_close(&rv);
    /* a UTF-8 byte-order mark is accepted, as in the YAML files */
    {
        FILE *f = fopen("bom.csv", "w");
        fprintf(f, "\xEF\xBB\xBF%s%s0.000,20.0,0.0,95.1,0.52,29.8,0.00012\n"
                "0.010,20.0,0.0,95.3,,29.9,0.00012\n", head, cols);
        fclose(f);
    }
    EXPECT_CODE(mdl_recording_open(ctx, "bom.csv", &rv), MDL_OK, "recording with a BOM reads");
    mdl_recording_close(&rv);
    mdl_recording *none = NULL;
    EXPECT_CODE(mdl_recording_open(ctx, ".", &none), MDL_E_IO, "a directory is E_IO");
    EXPECT_HAS(mdl_ctx_errmsg(ctx), ".: is a directory", "named as a directory");
    EXPECT_CODE(mdl_recording_open(ctx, "does-not-exist.csv", &none), MDL_E_IO, "missing file is E_IO");
    EXPECT_HAS(mdl_ctx_errmsg(ctx), "does-not-exist.csv", "message names the file");
    mdl_ctx_free(&ctx);
    return check_summary();
}
