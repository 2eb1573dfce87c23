/* Shared by the fuzz harnesses: the libFuzzer entry point each defines, and a scratch file for
 * the readers that take a path. */
#ifndef ELEVSIM_FUZZ_COMMON_H
#define ELEVSIM_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* A private directory for this process (made once; its files and it removed at exit). */
static char fuzz_dir_[64];
static char fuzz_made_[8][256];
static int fuzz_n_made_;
static void fuzz_dir_remove_(void)
{
    for (int i = 0; i < fuzz_n_made_; i++) remove(fuzz_made_[i]);
    rmdir(fuzz_dir_);
}
static inline const char *fuzz_dir(void)
{
    if (!fuzz_dir_[0]) {
        snprintf(fuzz_dir_, sizeof fuzz_dir_, "/tmp/elevsim-fuzz-XXXXXX");
        if (!mkdtemp(fuzz_dir_)) abort();
        atexit(fuzz_dir_remove_);
    }
    return fuzz_dir_;
}
/* Note a file of the directory for removal at exit. */
static inline void fuzz_made(const char *path)
{
    for (int i = 0; i < fuzz_n_made_; i++)
        if (!strcmp(fuzz_made_[i], path)) return;
    if (fuzz_n_made_ < 8) snprintf(fuzz_made_[fuzz_n_made_++], sizeof fuzz_made_[0], "%s", path);
}

/* Write data to <fuzz_dir>/<name> and return that path (static storage). */
static inline const char *fuzz_file(const char *name, const uint8_t *data, size_t size)
{
    static char path[128];
    snprintf(path, sizeof path, "%s/%s", fuzz_dir(), name);
    FILE *f = fopen(path, "wb");
    if (!f) abort();
    if (size && fwrite(data, 1, size, f) != size) abort();
    if (fclose(f)) abort();
    fuzz_made(path);
    return path;
}

/* With ELEVSIM_FUZZ_VERBOSE set, print the reader's verdict (replay shows what each regression
 * input gives; a campaign stays quiet). */
static inline void fuzz_note(int rc, const char *msg)
{
    static int verbose = -1;
    if (verbose < 0) verbose = getenv("ELEVSIM_FUZZ_VERBOSE") != NULL;
    if (verbose) printf("  -> %s\n", rc ? msg : "accepted");
}

/* The input as a NUL-terminated string (a NUL inside ends it, as for a reader of text). */
static inline char *fuzz_text(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1);
    if (!s) abort();
    memcpy(s, data, size);
    s[size] = '\0';
    return s;
}

#endif
