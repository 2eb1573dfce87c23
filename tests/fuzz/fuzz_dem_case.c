/* Fuzz harness: the DEM case reader (mdl/dem_case.h), from text; relative paths (materials
 * file, STL parts) resolve against the examples directory. The case is read, not initialised:
 * init inserts the particles a case asks for, which a fuzzer would make millions. */
#include <mdl/dem_case.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 0;
    char *text = fuzz_text(data, size);
    mdl_dem_case *c = NULL;
    int rc = mdl_dem_case_open_string(ctx, "fuzz.yaml", text, ELEVSIM_SOURCE_DIR "/examples", &c);
    fuzz_note(rc, mdl_ctx_errmsg(ctx));
    mdl_dem_case_close(&c);
    free(text);
    mdl_ctx_free(&ctx);
    return 0;
}
