/* Fuzz harness: the recording reader (mdl/recording.h) and, on what it accepts, the check of
 * the inputs against the machine the header names. */
#include <mdl/recording.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 0;
    const char *path = fuzz_file("rec.csv", data, size);
    mdl_recording *r = NULL;
    int rc = mdl_recording_open(ctx, path, &r);
    if (rc == MDL_OK) {
        for (int c = 0; c < mdl_recording_get_n_cols(r); c++)
            mdl_recording_get_column(r, mdl_recording_get_col_name(r, c));
        rc = mdl_recording_check_machine(ctx, r);
        mdl_recording_close(&r);
    }
    fuzz_note(rc, mdl_ctx_errmsg(ctx));
    mdl_ctx_free(&ctx);
    return 0;
}
