/* Regression driver for the fuzz harnesses, built with any C compiler (no libFuzzer): feeds
 * every file given (or every file of a directory given) to LLVMFuzzerTestOneInput, once each,
 * and fails when one takes longer than the limit -- the inputs of this directory include the
 * hangs and exponential expansions the readers refuse. A crash or sanitizer report fails
 * the test by itself. usage: replay [--max-ms MS] FILE|DIR... */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "fuzz_common.h"

static double max_ms = 10000;
static int n_files, n_slow;

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e3 * (double)t.tv_sec + 1e-6 * (double)t.tv_nsec;
}

static int run_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: %s: cannot open: %s\n", path, strerror(errno));
        return -1;
    }
    size_t cap = 1 << 16, n = 0;
    unsigned char *buf = malloc(cap);
    for (;;) {
        if (!buf) abort();
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap) break;
        buf = realloc(buf, cap *= 2);
    }
    fclose(f);
    const double t0 = now_ms();
    LLVMFuzzerTestOneInput(buf, n);
    const double ms = now_ms() - t0;
    free(buf);
    n_files++;
    printf("%s: %zu bytes, %.1f ms%s\n", path, n, ms, ms > max_ms ? " TOO SLOW" : "");
    if (ms > max_ms) n_slow++;
    return 0;
}

static int cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static int run_path(const char *path)
{
    struct stat st;
    if (stat(path, &st)) {
        fprintf(stderr, "replay: %s: %s\n", path, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) return run_file(path);
    DIR *d = opendir(path);
    if (!d) return -1;
    char **names = NULL;
    size_t nn = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.') continue;
        names = realloc(names, (nn + 1) * sizeof *names);
        if (!names) abort();
        size_t len = strlen(path) + strlen(e->d_name) + 2;
        names[nn] = malloc(len);
        snprintf(names[nn++], len, "%s/%s", path, e->d_name);
    }
    closedir(d);
    qsort(names, nn, sizeof *names, cmp);
    int rc = 0;
    for (size_t i = 0; i < nn; i++) {
        if (run_path(names[i])) rc = -1;
        free(names[i]);
    }
    free(names);
    return rc;
}

int main(int argc, char **argv)
{
    int rc = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--max-ms") && i + 1 < argc) {
            max_ms = atof(argv[++i]);
            continue;
        }
        if (run_path(argv[i])) rc = 1;
    }
    printf("%d inputs, %d slower than %.0f ms\n", n_files, n_slow, max_ms);
    return rc || n_slow || n_files == 0;
}
