/* Fuzz harness: the coupled case reader (mdl/elevator.h). The input is written as case.yaml
 * next to a copy of the default run's DEM case, so that `dem_case:` can name a real one. */
#include <mdl/elevator.h>

#include "fuzz_common.h"

static void copy_example(const char *name)
{
    char src[1024], dst[256];
    snprintf(src, sizeof src, "%s/examples/%s", ELEVSIM_SOURCE_DIR, name);
    snprintf(dst, sizeof dst, "%s/%s", fuzz_dir(), name);
    FILE *in = fopen(src, "rb"), *out = fopen(dst, "wb");
    if (!in || !out) abort();
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, out) != n) abort();
    fclose(in);
    if (fclose(out)) abort();
    fuzz_made(dst);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int ready;
    if (!ready) {
        copy_example("validation-default.dem.yaml");
        ready = 1;
    }
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 0;
    const char *path = fuzz_file("case.yaml", data, size);
    mdl_elevator_case *c = NULL;
    int rc = mdl_elevator_case_open(ctx, path, &c);
    fuzz_note(rc, mdl_ctx_errmsg(ctx));
    if (rc == MDL_OK) mdl_elevator_case_close(&c);
    mdl_ctx_free(&ctx);
    return 0;
}
