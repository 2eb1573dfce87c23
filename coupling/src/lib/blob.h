/* blob.h: the layout of a command's block in a coupled checkpoint (cpl/checkpoint.h), shared by
 * the run (run_checkpoint.c) and the filling observer (filling_checkpoint.c): a fixed header
 * struct, then arrays of bytes in a fixed order. Each packer lists its arrays (cpl_blob_arr)
 * for the counts of a header; these helpers size, write and read them. The block is read by the
 * build that wrote it: the header carries the sizes to check, nothing is converted. Private to
 * coupling/src/lib. */
#ifndef ELEVSIM_CPL_BLOB_H
#define ELEVSIM_CPL_BLOB_H

#include <stdlib.h>
#include <string.h>

typedef struct {
    void *ptr;
    size_t bytes;
} cpl_blob_arr;

/* Bytes of a block: header + arrays. */
static inline size_t cpl_blob_size(size_t head_bytes, const cpl_blob_arr *a, size_t n)
{
    size_t s = head_bytes;
    for (size_t i = 0; i < n; i++) s += a[i].bytes;
    return s;
}

/* A new block (malloc) of the header and the arrays in order; NULL when out of memory. */
static inline unsigned char *cpl_blob_pack(const void *head, size_t head_bytes,
                                           const cpl_blob_arr *a, size_t n, size_t *len)
{
    *len = cpl_blob_size(head_bytes, a, n);
    unsigned char *b = malloc(*len ? *len : 1), *p = b;
    if (!b) return NULL;
    memcpy(p, head, head_bytes), p += head_bytes;
    for (size_t i = 0; i < n; i++)
        if (a[i].bytes) memcpy(p, a[i].ptr, a[i].bytes), p += a[i].bytes;
    return b;
}

/* Copy the arrays out of a block whose size was checked against cpl_blob_size. */
static inline void cpl_blob_read(const void *block, size_t head_bytes, const cpl_blob_arr *a,
                                 size_t n)
{
    const unsigned char *p = (const unsigned char *)block + head_bytes;
    for (size_t i = 0; i < n; i++)
        if (a[i].bytes) memcpy(a[i].ptr, p, a[i].bytes), p += a[i].bytes;
}

/* The scalars of a header to and from the fields they carry (the same order both ways). */
static inline void cpl_blob_scalars_out(double *const *from, double *to, int n)
{
    for (int i = 0; i < n; i++) to[i] = *from[i];
}
static inline void cpl_blob_scalars_in(const double *from, double *const *to, int n)
{
    for (int i = 0; i < n; i++) *to[i] = from[i];
}

#endif
