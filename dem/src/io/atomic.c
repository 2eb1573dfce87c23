/* Atomic replacement of output files, the dem library's side of the one helper
 * (common/atomic_file.h): commit a temporary over its target with the failure recorded in the
 * context, and copy a file into place (an appended log's snapshot). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "io_internal.h"

char *dem_io_path_with(const char *path, const char *suffix)
{
    size_t a = strlen(path), b = strlen(suffix);
    char *s = malloc(a + b + 1);
    if (!s) return NULL;
    memcpy(s, path, a);
    memcpy(s + a, suffix, b + 1);
    return s;
}

int dem_io_commit(dem_ctx *ctx, const char *tmp, const char *path)
{
    char msg[sizeof ctx->msg];
    if (atomic_file_commit(tmp, path, msg, sizeof msg))
        return DEM_FAIL(ctx, DEM_E_IO, "%s", msg);
    return DEM_OK;
}

int dem_io_copy(dem_ctx *ctx, const char *src, const char *dst, const char *shown)
{
    FILE *in = fopen(src, "rb");
    if (!in) return DEM_FAIL(ctx, DEM_E_IO, "%s: fopen of '%s' failed: %s", shown, src, strerror(errno));
    FILE *o = fopen(dst, "wb");
    if (!o) {
        int e = errno;
        fclose(in);
        return DEM_FAIL(ctx, DEM_E_IO, "%s: fopen of '%s' failed: %s", shown, dst, strerror(e));
    }
    char buf[65536];
    size_t k;
    while ((k = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, k, o) != k) break;
    int bad_in = ferror(in), bad_out = ferror(o);
    fclose(in);
    if (fclose(o) || bad_in || bad_out) {
        remove(dst);
        return DEM_FAIL(ctx, DEM_E_IO, "%s: copying '%s' to '%s' failed", shown, src, dst);
    }
    return DEM_OK;
}

int dem_io_copy_commit(dem_ctx *ctx, const char *src, const char *path)
{
    char *tmp = dem_io_path_with(path, ".tmp");
    if (!tmp) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    int rc = dem_io_copy(ctx, src, tmp, path);
    if (!rc) rc = dem_io_commit(ctx, tmp, path);
    free(tmp);
    return rc;
}
