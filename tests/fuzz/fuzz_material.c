/* Fuzz harness: the material lab-values reader (mdl/labtest.h, `lab-values-1`), from text;
 * its materials file resolves against examples/material. Read only, not fitted. */
#include <mdl/labtest.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 0;
    char *text = fuzz_text(data, size);
    mdl_labfit *f = NULL;
    int rc = mdl_labfit_open_string(ctx, "lab.yaml", text, ELEVSIM_SOURCE_DIR "/examples/material",
                                    &f);
    fuzz_note(rc, mdl_ctx_errmsg(ctx));
    mdl_labfit_close(&f);
    free(text);
    mdl_ctx_free(&ctx);
    return 0;
}
