/* Table 8.1 as the data file table-8.1.yaml (mdl/table81.h): the shipped table has the book's 17
 * rows by rising speed, the regime the book observed changes halfway between the measured
 * speeds (gravity up to 0.69, mixed at 0.79, centrifugal from 0.89 m/s), a belt speed of the
 * table is found within 5 mm/s; a table with a bad regime, a row out of order or an unknown key
 * is refused naming file and line. */
#include <stdio.h>
#include <string.h>

#include <mdl/table81.h>

#include "check.h"

/* A table file with one row changed into `row`; the status of reading it and its message. */
static int read_bad(mdl_ctx *m, const char *row, const char **msg)
{
    const char *path = "table81-bad.yaml";
    FILE *f = fopen(path, "w");
    if (!f) return -100;
    fprintf(f, "table: \"8.1\"\nrows:\n"
               "  - {frequency_Hz: 20, drum_speed_rpm: 29.9, belt_speed_m_s: 0.39, regime: gravity}\n"
               "%s\n", row);
    fclose(f);
    mdl_table81 t;
    const int rc = mdl_table81_load(m, path, &t);
    *msg = mdl_ctx_errmsg(m);
    return rc;
}

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_table81 t;
    EXPECT_CODE(mdl_table81_load(m, NULL, &t), MDL_OK, "the shipped table reads");
    EXPECT_TRUE(t.n == 17, "17 converter frequencies");
    EXPECT_ABS(t.row[6].frequency_Hz, 50, 0, "50 Hz the 7th");
    EXPECT_ABS(t.row[6].drum_speed_rpm, 76, 0, "76 min^-1 at 50 Hz");
    EXPECT_ABS(t.row[16].belt_speed_m_s, 1.97, 0, "1.97 m/s at 100 Hz");
    EXPECT_TRUE(mdl_table81_regime(&t, 0.69) == MDL_REGIME_GRAVITY, "0.69 m/s gravity");
    EXPECT_TRUE(mdl_table81_regime(&t, 0.79) == MDL_REGIME_MIXED, "0.79 m/s mixed");
    EXPECT_TRUE(mdl_table81_regime(&t, 0.89) == MDL_REGIME_CENTRIFUGAL, "0.89 m/s centrifugal");
    EXPECT_ABS(mdl_table81_regime_end(&t, MDL_REGIME_GRAVITY), 0.74, 1e-12, "gravity|mixed 0.74");
    EXPECT_ABS(mdl_table81_regime_end(&t, MDL_REGIME_MIXED), 0.84, 1e-12, "mixed|centrifugal 0.84");
    EXPECT_TRUE(mdl_table81_find_speed(&t, 1.193, 0.005) == 8, "1.19 m/s is row 8");
    EXPECT_TRUE(mdl_table81_find_speed(&t, 0.5, 0.005) == -1, "0.5 m/s is not in the table");
    const char *msg;
    EXPECT_CODE(read_bad(m, "  - {frequency_Hz: 25, drum_speed_rpm: 37.6, belt_speed_m_s: 0.49, "
                            "regime: sideways}", &msg), MDL_E_INPUT, "unknown regime refused");
    EXPECT_HAS(msg, "table81-bad.yaml:4", msg);
    EXPECT_CODE(read_bad(m, "  - {frequency_Hz: 25, drum_speed_rpm: 37.6, belt_speed_m_s: 0.29, "
                            "regime: gravity}", &msg), MDL_E_INPUT, "falling speed refused");
    EXPECT_HAS(msg, "rising", msg);
    EXPECT_CODE(read_bad(m, "  - {frequency_Hz: 25, drum_speed_rpm: 37.6, belt_speed_m_s: 0.49, "
                            "regime: gravity, colour: red}", &msg), MDL_E_INPUT, "unknown key refused");
    EXPECT_HAS(msg, "colour", msg);
    /* the quick check: one speed of each regime (book: 30, 40 and 60 Hz) */
    EXPECT_TRUE(t.n_check == 3, "three check speeds");
    EXPECT_TRUE(t.check_row[0] == 2 && t.check_row[1] == 4 && t.check_row[2] == 8,
                "the 30, 40 and 60 Hz rows");
    for (int k = 0; k < t.n_check; k++)
        EXPECT_TRUE(mdl_table81_regime(&t, t.row[t.check_row[k]].belt_speed_m_s) == k + 1,
                    "one per regime: gravity, mixed, centrifugal");
    EXPECT_CODE(read_bad(m, "check_speeds_m_s: [0.39, 0.5]", &msg), MDL_E_INPUT,
                "a check speed not in the table refused");
    EXPECT_HAS(msg, "table81-bad.yaml:4", msg);
    EXPECT_HAS(msg, "0.5 m/s is not a belt speed", msg);
    mdl_ctx_free(&m);
    return check_summary();
}
