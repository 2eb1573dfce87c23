/* A coupled case's duty sets the DEM feed (models/src/elevator_case.c, docs/case-format.md):
 * the grain elevator's case (examples/grain-elevator.yaml, its DEM case feeding 6.67 kg/s)
 * with duty.mass_rate_t_h = 12 opens with the feed inserter at 12 / 3.6 kg/s; a duty above what
 * full buckets carry is refused naming the duty's line, with the largest they carry. */
#include <stdlib.h>
#include <string.h>

#include "check.h"

#include <dem/dem.h>
#include <mdl/elevator.h>

static int open_with_duty(mdl_ctx *m, const char *src, const char *dem, double q,
                          mdl_elevator_case **c)
{
    const char *path = "duty_feed_case.yaml";
    FILE *f = fopen(path, "w");
    if (!f) return -99;
    fprintf(f, "elevsim: coupled-case-1\ndem_case: %s/examples/%s\n"
               "machine: %s/examples/grain-elevator.machine.yaml\n"
               "drive:\n  frequency_Hz: 50\n  initial_speed_m_s: 2.5\n"
               "bucket:\n  material: polyethylene\n"
               "casing:\n  walls_material: steel\n  covers_material: glass\n"
               "duty:\n  mass_rate_t_h: %g\nsummary:\n  material: wheat\n",
            src, dem, src, q);
    fclose(f);
    int rc = mdl_elevator_case_open(m, path, c);
    remove(path);
    return rc;
}

int main(void)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR");
    if (!src) src = "../..";
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_elevator_case *c = NULL;
    int rc = open_with_duty(m, src, "grain-elevator.dem.yaml", 12, &c);
    EXPECT_CODE(rc, MDL_OK, "the grain case with a 12 t/h duty opens");
    if (rc) printf("%s\n", mdl_ctx_errmsg(m));
    if (c) {
        dem_ctx *d = mdl_elevator_case_get_dem(c);
        double x = 0, sum = 0;
        for (int i = 0; i < dem_insert_count(d); i++)
            if (!dem_insert_get_mass_rate(d, i, &x)) sum += x;
        EXPECT_REL(sum, 12 / 3.6, 1e-12, "the feed inserters' rates sum to the duty [kg/s]");
        EXPECT_REL(mdl_elevator_case_get_settings(c)->feed_t_h, 12, 1e-12, "feed_t_h");
        mdl_elevator_case_close(&c);
    }
    rc = open_with_duty(m, src, "grain-elevator.dem.yaml", 50, &c);
    EXPECT_CODE(rc, MDL_E_INPUT, "50 t/h is more than the buckets carry");
    EXPECT_HAS(mdl_ctx_errmsg(m), "duty_feed_case.yaml:13", "the duty's line");
    EXPECT_HAS(mdl_ctx_errmsg(m), "at most 33.", "the largest capacity");
    printf("%s\n", mdl_ctx_errmsg(m));
    mdl_elevator_case_close(&c);
    mdl_ctx_free(&m);
    return check_summary();
}
