/* Fuzz harness: the machine file reader (mdl/machine.h): parameters, then the effects
 * section, then the parameters as the drive checks them. */
#include <mdl/machine.h>

#include <drive/ctx.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mdl_ctx *ctx = NULL;
    if (mdl_ctx_create(&ctx)) return 0;
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open_mem(ctx, "machine.yaml", data, size, &cfg);
    if (rc == MDL_OK) {
        drive_params p;
        mdl_machine_effects e;
        rc = mdl_machine_read(ctx, mdl_cfg_root(cfg), &p);
        if (!rc) rc = mdl_machine_read_effects(ctx, mdl_cfg_root(cfg), &e);
        if (rc == MDL_OK) {
            drive_ctx *d = NULL;
            drive_ctx_create(&p, &d);
            drive_ctx_free(&d);
        }
        mdl_cfg_close(&cfg);
    }
    fuzz_note(rc, mdl_ctx_errmsg(ctx));
    mdl_ctx_free(&ctx);
    return 0;
}
