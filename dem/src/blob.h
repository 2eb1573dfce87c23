/* blob.h: a byte buffer for the restart-state blobs (parts, clumps): native-endian values
 * copied in sequence. Writing with p = NULL only counts the size; a read past the end sets
 * `bad` and zero-fills, so a truncated blob is refused once at the caller's check. */
#ifndef ELEVSIM_DEM_BLOB_H
#define ELEVSIM_DEM_BLOB_H

#include <stddef.h>
#include <string.h>

typedef struct {
    unsigned char *p;
    size_t n, cap; /* bytes put so far (also past cap: the size needed), capacity */
} dem_blob_w;

typedef struct {
    const unsigned char *p;
    size_t n, len; /* read position, length */
    int bad;
} dem_blob_r;

static inline void dem_blob_put(dem_blob_w *w, const void *src, size_t len)
{
    if (w->p && w->n + len <= w->cap) memcpy(w->p + w->n, src, len);
    w->n += len;
}

static inline void dem_blob_get(dem_blob_r *r, void *dst, size_t len)
{
    if (r->bad || r->n + len > r->len) {
        r->bad = 1;
        memset(dst, 0, len);
        return;
    }
    memcpy(dst, r->p + r->n, len);
    r->n += len;
}

#endif
