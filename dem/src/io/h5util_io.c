/* Thin HDF5 helpers for the writers: every failing call becomes DEM_E_IO (or DEM_E_INPUT for a
 * file whose content is wrong) with the path and the call in the message. */
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "io_internal.h"

_Static_assert(sizeof(hid_t) == sizeof(dem_hid), "hid_t is not 64 bits: HDF5 < 1.10?");
_Static_assert(sizeof(size_t) == sizeof(uint64_t), "size_t arrays are stored as uint64");

static hid_t mem_type(int t)
{
    switch (t) {
    case DEM_H5_F64: return H5T_NATIVE_DOUBLE;
    case DEM_H5_I32: return H5T_NATIVE_INT32;
    case DEM_H5_I64: return H5T_NATIVE_INT64;
    case DEM_H5_U64: return H5T_NATIVE_UINT64;
    default: return H5T_NATIVE_UINT8;
    }
}

/* The file type is fixed little-endian so files are the same bytes on any host. */
static hid_t file_type(int t)
{
    switch (t) {
    case DEM_H5_F64: return H5T_IEEE_F64LE;
    case DEM_H5_I32: return H5T_STD_I32LE;
    case DEM_H5_I64: return H5T_STD_I64LE;
    case DEM_H5_U64: return H5T_STD_U64LE;
    default: return H5T_STD_U8LE;
    }
}

/* A creation property list without object modification times: HDF5 stamps each object header
 * with the wall-clock time by default, which makes two runs' files differ in bytes although
 * their data are identical. */
static hid_t untimed(hid_t cls)
{
    hid_t pl = H5Pcreate(cls);
    if (pl >= 0) H5Pset_obj_track_times(pl, 0);
    return pl;
}

void dem_h5_quiet_begin(dem_h5quiet *q)
{
    H5E_auto2_t f = NULL;
    void *d = NULL;
    H5Eget_auto2(H5E_DEFAULT, &f, &d);
    q->func = (void (*)(void))f;
    q->data = d;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

void dem_h5_quiet_end(const dem_h5quiet *q)
{
    H5Eset_auto2(H5E_DEFAULT, (H5E_auto2_t)q->func, q->data);
}

int dem_h5_create(dem_ctx *ctx, const char *tmp, const char *shown, dem_hid *file)
{
    /* the root group is created with the file creation list: no time stamp on it either */
    hid_t fc = untimed(H5P_FILE_CREATE);
    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, fc, H5P_DEFAULT);
    H5Pclose(fc);
    if (f < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Fcreate('%s') failed", shown, tmp);
    *file = f;
    return DEM_OK;
}

int dem_h5_create_sum(dem_ctx *ctx, const char *tmp, const char *shown, dem_hid *file)
{
    /* Format of HDF5 >= 1.8: object headers and other metadata carry checksums too */
    hid_t fa = H5Pcreate(H5P_FILE_ACCESS);
    if (fa >= 0) H5Pset_libver_bounds(fa, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    hid_t fc = untimed(H5P_FILE_CREATE);
    hid_t f = fa >= 0 ? H5Fcreate(tmp, H5F_ACC_TRUNC, fc, fa) : -1;
    if (fa >= 0) H5Pclose(fa);
    H5Pclose(fc);
    if (f < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Fcreate('%s') failed", shown, tmp);
    *file = f;
    return DEM_OK;
}

int dem_h5_flush(dem_ctx *ctx, dem_hid file, const char *shown)
{
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
        return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Fflush failed", shown);
    return DEM_OK;
}

int dem_h5_close(dem_ctx *ctx, dem_hid file, const char *shown)
{
    int bad = H5Fflush(file, H5F_SCOPE_GLOBAL) < 0;
    bad |= H5Fclose(file) < 0;
    if (bad) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Fflush/H5Fclose failed", shown);
    return DEM_OK;
}

int dem_h5_open_read(dem_ctx *ctx, const char *path, dem_hid *file)
{
    /* H5Fis_hdf5 first: a garbage or truncated file is DEM_E_IO with a clear word, not a
     * library trace. */
    htri_t is = H5Fis_hdf5(path);
    if (is <= 0)
        return DEM_FAIL(ctx, DEM_E_IO, "%s: %s", path,
                        is == 0 ? "not an HDF5 file (H5Fis_hdf5)"
                                : "cannot be opened (H5Fis_hdf5: missing or unreadable)");
    /* strong close: closing the file closes whatever a failed read of a damaged file left */
    hid_t fa = H5Pcreate(H5P_FILE_ACCESS);
    if (fa >= 0) H5Pset_fclose_degree(fa, H5F_CLOSE_STRONG);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, fa >= 0 ? fa : H5P_DEFAULT);
    if (fa >= 0) H5Pclose(fa);
    if (f < 0)
        return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Fopen failed (truncated or damaged file?)", path);
    *file = f;
    return DEM_OK;
}

void dem_h5_close_quiet(dem_hid file)
{
    if (file >= 0) H5Fclose(file);
}

int dem_h5_group(dem_ctx *ctx, dem_hid loc, const char *name, const char *shown, dem_hid *grp)
{
    hid_t pl = untimed(H5P_GROUP_CREATE);
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, pl, H5P_DEFAULT);
    H5Pclose(pl);
    if (g < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Gcreate2 %s failed", shown, name);
    *grp = g;
    return DEM_OK;
}

int dem_h5_open_group(dem_ctx *ctx, dem_hid loc, const char *name, const char *shown,
                      dem_hid *grp)
{
    hid_t g = H5Lexists(loc, name, H5P_DEFAULT) > 0 ? H5Gopen2(loc, name, H5P_DEFAULT) : -1;
    if (g < 0) return DEM_FAIL(ctx, DEM_E_INPUT, "%s: group /%s missing", shown, name);
    *grp = g;
    return DEM_OK;
}

void dem_h5_group_close(dem_hid grp)
{
    if (grp >= 0) H5Gclose(grp);
}

static int write_ds(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                    const uint64_t *dims, const void *data, const char *shown, int checksum)
{
    hsize_t d[3], ch[3];
    size_t count = 1, row = 8;
    for (int k = 0; k < rank; k++) {
        d[k] = ch[k] = dims[k];
        count *= (size_t)dims[k];
        if (k) row *= (size_t)dims[k];
    }
    hid_t sp = H5Screate_simple(rank, d, NULL);
    if (sp < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Screate_simple for %s failed", shown, name);
    hid_t pl = untimed(H5P_DATASET_CREATE);
    if (checksum && count) {
        /* Fletcher-32 per chunk of ~1 MiB: a flipped bit in the data fails the read instead of
         * restarting from a silently wrong state (chunked layout is what filters need) */
        hsize_t rows = (1u << 20) / row;
        ch[0] = rows < 1 ? 1 : (rows < d[0] ? rows : d[0]);
        H5Pset_chunk(pl, rank, ch);
        H5Pset_fletcher32(pl);
    }
    hid_t ds = H5Dcreate2(loc, name, file_type(type), sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    H5Pclose(pl);
    H5Sclose(sp);
    if (ds < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dcreate2 %s failed", shown, name);
    herr_t e = count ? H5Dwrite(ds, mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    H5Dclose(ds);
    if (e < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dwrite %s failed", shown, name);
    return DEM_OK;
}

int dem_h5_write(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                 const uint64_t *dims, const void *data, const char *shown)
{
    return write_ds(ctx, loc, name, type, rank, dims, data, shown, 0);
}

int dem_h5_write_sum(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                     const uint64_t *dims, const void *data, const char *shown)
{
    return write_ds(ctx, loc, name, type, rank, dims, data, shown, 1);
}

int dem_h5_attr(dem_ctx *ctx, dem_hid loc, const char *name, int type, size_t n,
                const void *data, const char *shown)
{
    hsize_t d = n;
    hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &d, NULL);
    if (sp < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Screate for @%s failed", shown, name);
    hid_t a = H5Acreate2(loc, name, file_type(type), sp, H5P_DEFAULT, H5P_DEFAULT);
    H5Sclose(sp);
    if (a < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Acreate2 @%s failed", shown, name);
    herr_t e = H5Awrite(a, mem_type(type), data);
    H5Aclose(a);
    if (e < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Awrite @%s failed", shown, name);
    return DEM_OK;
}

int dem_h5_attr_str(dem_ctx *ctx, dem_hid loc, const char *name, const char *s,
                    const char *shown)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Tcopy for @%s failed", shown, name);
    H5Tset_size(t, strlen(s) + 1);
    H5Tset_strpad(t, H5T_STR_NULLTERM);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp >= 0 ? H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT) : -1;
    herr_t e = a >= 0 ? H5Awrite(a, t, s) : -1;
    if (a >= 0) H5Aclose(a);
    if (sp >= 0) H5Sclose(sp);
    H5Tclose(t);
    if (e < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Acreate2/H5Awrite @%s failed", shown, name);
    return DEM_OK;
}

int dem_h5_dims(dem_ctx *ctx, dem_hid loc, const char *name, int *rank, uint64_t dims[3],
                const char *shown)
{
    hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
    if (ds < 0) return DEM_FAIL(ctx, DEM_E_INPUT, "%s: dataset %s missing", shown, name);
    hid_t sp = H5Dget_space(ds);
    int r = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    hsize_t d[H5S_MAX_RANK];
    if (r >= 0 && r <= 3) H5Sget_simple_extent_dims(sp, d, NULL);
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(ds);
    if (r < 0 || r > 3)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: dataset %s has rank %d (want 0..3)", shown, name,
                        r);
    *rank = r;
    for (int k = 0; k < r; k++) dims[k] = d[k];
    return DEM_OK;
}

int dem_h5_read(dem_ctx *ctx, dem_hid loc, const char *name, int type, size_t count, void *data,
                const char *shown)
{
    int rank = 0; /* set by dem_h5_dims on success; GCC -O3 cannot see that */
    uint64_t d[3];
    int rc = dem_h5_dims(ctx, loc, name, &rank, d, shown);
    if (rc) return rc;
    uint64_t have = 1;
    for (int k = 0; k < rank; k++) have *= d[k];
    if (have != count)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: dataset %s has %llu elements, want %zu", shown,
                        name, (unsigned long long)have, count);
    if (!count) return DEM_OK;
    hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
    herr_t e = ds >= 0 ? H5Dread(ds, mem_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : -1;
    if (ds >= 0) H5Dclose(ds);
    if (e < 0)
        return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dread %s failed (damaged file: checksum or "
                        "structure)", shown, name);
    return DEM_OK;
}

int dem_h5_read_attr(dem_ctx *ctx, dem_hid loc, const char *name, int type, size_t n,
                     void *data, const char *shown)
{
    if (H5Aexists(loc, name) <= 0)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: attribute @%s missing", shown, name);
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t sp = a >= 0 ? H5Aget_space(a) : -1;
    hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    if (sp >= 0) H5Sclose(sp);
    herr_t e = -1;
    if (np == (hssize_t)n) e = H5Aread(a, mem_type(type), data);
    if (a >= 0) H5Aclose(a);
    if (np != (hssize_t)n)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: attribute @%s has %lld elements, want %zu", shown,
                        name, (long long)np, n);
    if (e < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Aread @%s failed", shown, name);
    return DEM_OK;
}

int dem_h5_read_attr_str(dem_ctx *ctx, dem_hid loc, const char *name, char *buf, size_t cap,
                         const char *shown)
{
    buf[0] = '\0';
    if (H5Aexists(loc, name) <= 0)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: attribute @%s missing", shown, name);
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t ft = a >= 0 ? H5Aget_type(a) : -1;
    herr_t e = -1;
    if (ft >= 0 && H5Tget_class(ft) == H5T_STRING && !H5Tis_variable_str(ft)) {
        size_t sz = H5Tget_size(ft);
        char *tmp = calloc(sz + 1, 1);
        hid_t mt = H5Tcopy(H5T_C_S1);
        H5Tset_size(mt, sz);
        if (tmp && mt >= 0) e = H5Aread(a, mt, tmp);
        if (e >= 0) snprintf(buf, cap, "%s", tmp);
        if (mt >= 0) H5Tclose(mt);
        free(tmp);
    }
    if (ft >= 0) H5Tclose(ft);
    if (a >= 0) H5Aclose(a);
    if (e < 0)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: attribute @%s is not a readable string", shown,
                        name);
    return DEM_OK;
}

int dem_h5_table_create(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                        const uint64_t *trailing, dem_h5_table *t, const char *shown)
{
    hsize_t d[3] = {0, 1, 1}, mx[3] = {H5S_UNLIMITED, 1, 1}, ch[3] = {1, 1, 1};
    size_t row = 1;
    for (int k = 1; k < rank; k++) {
        d[k] = mx[k] = ch[k] = trailing[k - 1];
        row *= (size_t)trailing[k - 1];
    }
    /* ~32 KiB chunks: large enough for sequential appends, small enough for short logs */
    ch[0] = 32768 / (8 * row) + 1;
    hid_t sp = H5Screate_simple(rank, d, mx);
    hid_t pl = untimed(H5P_DATASET_CREATE);
    if (pl >= 0) H5Pset_chunk(pl, rank, ch);
    hid_t ds = (sp >= 0 && pl >= 0)
                   ? H5Dcreate2(loc, name, file_type(type), sp, H5P_DEFAULT, pl, H5P_DEFAULT)
                   : -1;
    if (pl >= 0) H5Pclose(pl);
    if (sp >= 0) H5Sclose(sp);
    if (ds < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dcreate2 %s (extendible) failed", shown, name);
    t->dset = ds;
    t->type = type;
    t->rank = rank;
    t->cols[0] = rank > 1 ? trailing[0] : 1;
    t->cols[1] = rank > 2 ? trailing[1] : 1;
    t->rows = 0;
    return DEM_OK;
}

int dem_h5_table_append(dem_ctx *ctx, dem_h5_table *t, uint64_t nrows, const void *data,
                        const char *shown)
{
    hsize_t nd[3] = {t->rows + nrows, t->cols[0], t->cols[1]};
    if (H5Dset_extent(t->dset, nd) < 0)
        return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dset_extent failed", shown);
    hid_t fs = H5Dget_space(t->dset);
    hsize_t start[3] = {t->rows, 0, 0}, cnt[3] = {nrows, t->cols[0], t->cols[1]};
    herr_t e = fs >= 0 ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) : -1;
    hid_t ms = e >= 0 ? H5Screate_simple(t->rank, cnt, NULL) : -1;
    e = ms >= 0 ? H5Dwrite(t->dset, mem_type(t->type), ms, fs, H5P_DEFAULT, data) : -1;
    if (ms >= 0) H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    if (e < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dwrite (append) failed", shown);
    t->rows += nrows;
    return DEM_OK;
}

void dem_h5_table_close(dem_h5_table *t)
{
    if (t->dset > 0) H5Dclose(t->dset);
    t->dset = -1;
}

int dem_h5_open_rw(dem_ctx *ctx, const char *path, const char *shown, dem_hid *file)
{
    hid_t f = H5Fis_hdf5(path) > 0 ? H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT) : -1;
    if (f < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Fopen('%s', read-write) failed", shown, path);
    *file = f;
    return DEM_OK;
}

int dem_h5_table_open(dem_ctx *ctx, dem_hid loc, const char *name, int type, int rank,
                      const uint64_t *trailing, dem_h5_table *t, const char *shown)
{
    hid_t ds = H5Lexists(loc, name, H5P_DEFAULT) > 0 ? H5Dopen2(loc, name, H5P_DEFAULT) : -1;
    if (ds < 0) return DEM_FAIL(ctx, DEM_E_INPUT, "%s: dataset %s missing", shown, name);
    hid_t sp = H5Dget_space(ds);
    int r = H5Sget_simple_extent_ndims(sp);
    hsize_t d[3] = {0, 1, 1};
    if (r >= 1 && r <= 3) H5Sget_simple_extent_dims(sp, d, NULL);
    H5Sclose(sp);
    int ok = r == rank;
    for (int k = 1; ok && k < rank; k++) ok = d[k] == trailing[k - 1];
    if (!ok) {
        H5Dclose(ds);
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: dataset %s has rank %d, shape [%llu, %llu, %llu]: "
                        "not this log's", shown, name, r, (unsigned long long)d[0],
                        (unsigned long long)d[1], (unsigned long long)d[2]);
    }
    t->dset = ds;
    t->type = type;
    t->rank = rank;
    t->cols[0] = rank > 1 ? trailing[0] : 1;
    t->cols[1] = rank > 2 ? trailing[1] : 1;
    t->rows = d[0];
    return DEM_OK;
}

int dem_h5_table_set_rows(dem_ctx *ctx, dem_h5_table *t, uint64_t rows, const char *shown)
{
    hsize_t nd[3] = {rows, t->cols[0], t->cols[1]};
    if (H5Dset_extent(t->dset, nd) < 0)
        return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dset_extent failed", shown);
    t->rows = rows;
    return DEM_OK;
}

int dem_h5_table_read(dem_ctx *ctx, dem_h5_table *t, uint64_t nrows, void *data,
                      const char *shown)
{
    if (!nrows) return DEM_OK;
    hid_t fs = H5Dget_space(t->dset);
    hsize_t start[3] = {0, 0, 0}, cnt[3] = {nrows, t->cols[0], t->cols[1]};
    herr_t e = fs >= 0 ? H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) : -1;
    hid_t ms = e >= 0 ? H5Screate_simple(t->rank, cnt, NULL) : -1;
    e = ms >= 0 ? H5Dread(t->dset, mem_type(t->type), ms, fs, H5P_DEFAULT, data) : -1;
    if (ms >= 0) H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    if (e < 0) return DEM_FAIL(ctx, DEM_E_IO, "%s: H5Dread (rows) failed", shown);
    return DEM_OK;
}
