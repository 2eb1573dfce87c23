/* io_internal.h: helpers shared by the output and restart writers (private to dem/src/io).
 *
 * docs/style.md §5 keeps hdf5.h out of everything but *_io.c files, so HDF5 handles cross this
 * header as dem_hid (int64_t, which is what hid_t is in HDF5 >= 1.10; h5util_io.c checks it). */
#ifndef ELEVSIM_DEM_IO_INTERNAL_H
#define ELEVSIM_DEM_IO_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include <dem/io.h>

#include "dem_impl.h"

typedef int64_t dem_hid;

/* Element types of datasets and attributes (file: little-endian of the same width). */
enum { DEM_H5_F64, DEM_H5_I32, DEM_H5_I64, DEM_H5_U64, DEM_H5_U8 };

/* HDF5's automatic error printing, saved and switched off for the duration of a public call
 * (a library prints nothing, docs/style.md §3), then restored. */
typedef struct {
    void (*func)(void); /* H5E_auto2_t, as a generic function pointer */
    void *data;
} dem_h5quiet;
void dem_h5_quiet_begin(dem_h5quiet *q);
void dem_h5_quiet_end(const dem_h5quiet *q);

/* malloc'ed "<path><suffix>", or NULL. */
char *dem_io_path_with(const char *path, const char *suffix);
/* dem_io_commit: dem/io.h */
/* Plain copy of src to dst (dst truncated); DEM_E_IO names `shown`. */
int dem_io_copy(dem_ctx *ctx, const char *src, const char *dst, const char *shown);
/* Copy `src` to "<path>.tmp" and commit it over `path` (a consistent copy of a file that is
 * still being appended to). */
int dem_io_copy_commit(dem_ctx *ctx, const char *src, const char *path);

/* Create `tmp` (truncating), or DEM_E_IO. */
int dem_h5_create(dem_ctx *ctx, const char *tmp, const char *shown, dem_hid *file);
/* The same in the HDF5 1.8+ format, whose metadata carry checksums (restart files). */
int dem_h5_create_sum(dem_ctx *ctx, const char *tmp, const char *shown, dem_hid *file);
/* Flush and close; DEM_E_IO names `shown` and the call. */
int dem_h5_close(dem_ctx *ctx, dem_hid file, const char *shown);
/* Open read-only; DEM_E_IO when missing or not HDF5. */
int dem_h5_open_read(dem_ctx *ctx, const char *path, dem_hid *file);
void dem_h5_close_quiet(dem_hid file);
/* Create a group. */
int dem_h5_group(dem_ctx *ctx, dem_hid loc, const char *name, const char *shown, dem_hid *grp);
/* Open an existing group; DEM_E_INPUT names it when missing. */
int dem_h5_open_group(dem_ctx *ctx, dem_hid loc, const char *name, const char *shown,
                      dem_hid *grp);
void dem_h5_group_close(dem_hid grp);

/* Write a whole dataset of rank 1..3 (dims[0] may be 0). */
int dem_h5_write(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                 const uint64_t *dims, const void *data, const char *shown);
/* The same, chunked with a Fletcher-32 checksum per chunk (verified by every read). */
int dem_h5_write_sum(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                     const uint64_t *dims, const void *data, const char *shown);
/* Scalar or small 1-D attribute (n elements) on loc. */
int dem_h5_attr(dem_ctx *ctx, dem_hid loc, const char *name, int type, size_t n,
                const void *data, const char *shown);
/* String attribute. */
int dem_h5_attr_str(dem_ctx *ctx, dem_hid loc, const char *name, const char *s,
                    const char *shown);

/* Dimensions of a dataset: *rank and dims[0..rank); DEM_E_INPUT when missing. */
int dem_h5_dims(dem_ctx *ctx, dem_hid loc, const char *name, int *rank, uint64_t dims[3],
                const char *shown);
/* Read a whole dataset whose element count must be `count` (checked: DEM_E_INPUT names the
 * dataset and both numbers). */
int dem_h5_read(dem_ctx *ctx, dem_hid loc, const char *name, int type, size_t count, void *data,
                const char *shown);
/* Read an attribute of n elements. */
int dem_h5_read_attr(dem_ctx *ctx, dem_hid loc, const char *name, int type, size_t n,
                     void *data, const char *shown);
/* Read a string attribute into buf (NUL-terminated, truncated to cap). */
int dem_h5_read_attr_str(dem_ctx *ctx, dem_hid loc, const char *name, char *buf, size_t cap,
                         const char *shown);

/* An extendible, chunked dataset of rows of `cols` elements, appended to. */
typedef struct {
    dem_hid dset;
    int type, rank;
    uint64_t cols[2]; /* trailing dims (rank - 1 of them) */
    uint64_t rows;
} dem_h5_table;
int dem_h5_table_create(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                        const uint64_t *trailing, dem_h5_table *t, const char *shown);
int dem_h5_table_append(dem_ctx *ctx, dem_h5_table *t, uint64_t nrows, const void *data,
                        const char *shown);
void dem_h5_table_close(dem_h5_table *t);
/* Open an existing table written by dem_h5_table_create; DEM_E_INPUT when missing or of another
 * shape (rank, trailing dims). t->rows gets its row count. */
int dem_h5_table_open(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                      const uint64_t *trailing, dem_h5_table *t, const char *shown);
/* Shrink (or grow) a table to `rows` rows. */
int dem_h5_table_set_rows(dem_ctx *ctx, dem_h5_table *t, uint64_t rows, const char *shown);
/* Read rows [0, nrows) of a table into data. */
int dem_h5_table_read(dem_ctx *ctx, dem_h5_table *t, uint64_t nrows, void *data,
                      const char *shown);
/* Open a file read-write; DEM_E_IO. */
int dem_h5_open_rw(dem_ctx *ctx, const char *path, const char *shown, dem_hid *file);
/* Flush a file open for writing so that its on-disk image is complete. */
int dem_h5_flush(dem_ctx *ctx, dem_hid file, const char *shown);

/* log_io.c: what partlog_parts.c needs of a part log. */
struct dem_io_partlog;
dem_ctx *dem_io_partlog_ctx(const struct dem_io_partlog *log);
int dem_io_partlog_nparts(const struct dem_io_partlog *log);

#endif
