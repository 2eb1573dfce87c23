/* common/atomic_file.h: atomic replacement of output files, the one helper every library uses
 * (docs/style.md §9). Write a temporary beside the target, fsync it, rename it over the target,
 * fsync the directory. rename(2) is atomic on POSIX file systems, so a reader (or a crash) sees
 * either the old complete file or the new complete file, never a half-written one; the fsync
 * before the rename keeps a power cut from leaving a renamed but empty file (ext4 with delayed
 * allocation would otherwise allow it).
 *
 * Header-only and private to the libraries' sources (not installed): dem/ and drive/ never see
 * each other, so the helper lives below both. Each function returns 0, or -1 with a message
 * naming the path in msg (msg may be NULL); a failed commit removes the temporary. The caller
 * maps -1 to its library's I/O status (DEM_E_IO, DRIVE_E_IO, MDL_E_IO, CPL_E_IO).
 *
 *   char tmp[4200];
 *   FILE *f = atomic_file_open(path, tmp, sizeof tmp);   // "<path>.tmp"
 *   ... fprintf(f, ...) ...
 *   if (atomic_file_close(f, tmp, path, msg, n)) return fail(...);
 *
 * Files written by other libraries (HDF5, PLplot) to a temporary name are put in place with
 * atomic_file_commit(tmp, path, msg, n). */
#ifndef ELEVSIM_COMMON_ATOMIC_FILE_H
#define ELEVSIM_COMMON_ATOMIC_FILE_H

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* The temporary's name for path: "<path>.tmp" into tmp. 0, or -1 if it does not fit. */
static inline int atomic_file_tmp_name(const char *path, char *tmp, size_t tmp_size)
{
    int n = snprintf(tmp, tmp_size, "%s.tmp", path);
    return n < 0 || (size_t)n >= tmp_size ? -1 : 0;
}

/* Open "<path>.tmp" for writing (its name in tmp). NULL on failure (errno set). */
static inline FILE *atomic_file_open(const char *path, char *tmp, size_t tmp_size)
{
    if (atomic_file_tmp_name(path, tmp, tmp_size)) {
        errno = ENAMETOOLONG;
        return NULL;
    }
    return fopen(tmp, "w");
}

static inline int atomic_file_fsync_(const char *p, int dir)
{
    int fd = open(p, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

/* Put the complete temporary tmp in place of path. */
static inline int atomic_file_commit(const char *tmp, const char *path, char *msg, size_t msg_size)
{
    if (atomic_file_fsync_(tmp, 0)) {
        int e = errno;
        remove(tmp);
        if (msg) snprintf(msg, msg_size, "%.400s: fsync of '%.400s' failed: %s", path, tmp, strerror(e));
        return -1;
    }
    if (rename(tmp, path)) {
        int e = errno;
        remove(tmp);
        if (msg) snprintf(msg, msg_size, "%.400s: rename from '%.400s' failed: %s", path,
                          tmp, strerror(e));
        return -1;
    }
    /* The directory entry: some file systems refuse fsync on a directory (EINVAL); the rename
     * is done, so only a real I/O error is reported. */
    char dir[4096];
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 0;
    if (!slash) snprintf(dir, sizeof dir, ".");
    else {
        if (n == 0) n = 1; /* "/file" */
        if (n >= sizeof dir) n = sizeof dir - 1;
        memcpy(dir, path, n);
        dir[n] = '\0';
    }
    if (atomic_file_fsync_(dir, 1) && errno == EIO) {
        if (msg) snprintf(msg, msg_size, "%.400s: fsync of directory '%.400s' failed: %s", path, dir,
                          strerror(errno));
        return -1;
    }
    return 0;
}

/* Close the stream f of temporary tmp (bad: the caller's own write error, or 0) and commit it
 * over path; a write or close error removes the temporary and leaves path as it was. */
static inline int atomic_file_close(FILE *f, const char *tmp, const char *path, int bad, char *msg,
                                    size_t msg_size)
{
    bad |= ferror(f);
    bad |= fclose(f) != 0;
    if (bad) {
        remove(tmp);
        if (msg) snprintf(msg, msg_size, "%.400s: write failed", path);
        return -1;
    }
    return atomic_file_commit(tmp, path, msg, msg_size);
}

#endif
