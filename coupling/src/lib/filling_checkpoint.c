/* Checkpoint and resume of the filling observer (cpl/filling.h): its whole state (the
 * per-bucket looks and open passes, the series so far, the passes, the delivered-particle flags
 * and masses, the circulation counters and RNG) packed as the caller's block of a coupled
 * checkpoint (cpl/checkpoint.h), as run_checkpoint.c packs a run's. Layout: a header of counts
 * and scalars, the buckets' fixed parts, then the arrays in the order of `arrays`. The block is
 * read by the build that wrote it: sizes are checked, not converted. */
#include <cpl/filling.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "filling_impl.h"

enum { FILL_MAGIC = 0x66696c31, FILL_NS = 9 }; /* "fil1" */

typedef struct {
    uint32_t magic, nb, size_bucket, size_pass;
    uint64_t nobs, npass, capflag, v_n;
    int64_t lost_seen, owed, returned;
    uint64_t rng;
    double scal[FILL_NS];
} fill_head;

static void scalars(cpl_filling *f, double *v[FILL_NS])
{
    double *t[FILL_NS] = {&f->t, &f->t_first, &f->v_sum, &f->delivered, &f->returned_kg,
                          &f->return_mass, &f->bc.Vk, &f->bc.brim, &f->pitch};
    memcpy(v, t, sizeof t);
}

typedef struct {
    void *ptr;
    size_t bytes;
} fill_arr;

/* The arrays of the block for counts h: 5 of the observer's, 4 per bucket. */
static size_t arrays(cpl_filling *f, const fill_head *h, fill_arr *a)
{
    size_t n = 0;
    a[n++] = (fill_arr){f->ts, h->nobs * sizeof(double)};
    a[n++] = (fill_arr){f->dlv_t, h->nobs * sizeof(double)};
    a[n++] = (fill_arr){f->dlv_m, h->nobs * sizeof(double)};
    a[n++] = (fill_arr){f->pass, h->npass * sizeof *f->pass};
    a[n++] = (fill_arr){f->flag, h->capflag};
    for (uint32_t k = 0; k < h->nb; k++) {
        a[n++] = (fill_arr){f->b[k].F, h->nobs * sizeof(double)};
        a[n++] = (fill_arr){f->b[k].S, h->nobs * sizeof(double)};
        a[n++] = (fill_arr){f->b[k].W, h->nobs * sizeof(double)};
        a[n++] = (fill_arr){f->b[k].Z, h->nobs};
    }
    return n;
}

static fill_head head_of(cpl_filling *f)
{
    fill_head h = {FILL_MAGIC, (uint32_t)f->nb, sizeof(bucket_obs), sizeof(cpl_filling_pass),
                   f->nobs, f->npass, f->capflag, f->v_n, f->lost_seen, f->owed, f->returned,
                   f->rng, {0}};
    double *v[FILL_NS];
    scalars(f, v);
    for (int i = 0; i < FILL_NS; i++) h.scal[i] = *v[i];
    return h;
}

int cpl_filling_pack(cpl_filling *f, void **out, size_t *len)
{
    const fill_head h = head_of(f);
    fill_arr *a = malloc((5 + 4 * (size_t)f->nb) * sizeof *a);
    if (!a) return CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
    const size_t na = arrays(f, &h, a);
    size_t n = sizeof h + (size_t)f->nb * sizeof(bucket_obs);
    for (size_t i = 0; i < na; i++) n += a[i].bytes;
    unsigned char *b = malloc(n), *p = b;
    if (!b) {
        free(a);
        return CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
    }
    memcpy(p, &h, sizeof h), p += sizeof h;
    for (int k = 0; k < f->nb; k++) { /* the fixed part; the series pointers are the arrays */
        bucket_obs o = f->b[k];
        o.F = o.S = o.W = NULL, o.Z = NULL;
        memcpy(p, &o, sizeof o), p += sizeof o;
    }
    for (size_t i = 0; i < na; i++)
        if (a[i].bytes) memcpy(p, a[i].ptr, a[i].bytes), p += a[i].bytes;
    free(a);
    *out = b, *len = n;
    return CPL_OK;
}

/* Every series with room for n windows, the passes for np, the flags for nf. */
static int reserve(cpl_filling *f, size_t n, size_t np, size_t nf)
{
    if (cpl_filling_reserve(f, n)) return CPL_E_NOMEM;
    cpl_filling_pass *p = realloc(f->pass, (np ? np : 1) * sizeof *p);
    if (!p) return CPL_E_NOMEM;
    f->pass = p, f->cappass = np;
    unsigned char *fl = realloc(f->flag, nf ? nf : 1);
    if (!fl) return CPL_E_NOMEM;
    f->flag = fl, f->capflag = nf;
    return CPL_OK;
}

int cpl_filling_unpack(cpl_filling *f, const void *buf, size_t len)
{
    fill_head h;
    if (len < sizeof h)
        return CPL_FAIL(&f->err, CPL_E_INPUT, "filling checkpoint: %zu bytes", len);
    memcpy(&h, buf, sizeof h);
    if (h.magic != FILL_MAGIC)
        return CPL_FAIL(&f->err, CPL_E_INPUT, "not written by elevsim fill (the checkpoint's "
                        "block is another command's)");
    if (h.size_bucket != sizeof(bucket_obs) ||
        h.size_pass != sizeof(cpl_filling_pass) || (int)h.nb != f->nb || h.nobs > len ||
        h.npass > len || h.capflag > len)
        return CPL_FAIL(&f->err, CPL_E_INPUT, "filling checkpoint: not one of this build and case "
                        "(%u buckets; this run has %d)", h.nb, f->nb);
    size_t want = sizeof h + (size_t)f->nb * sizeof(bucket_obs);
    want += 3 * h.nobs * sizeof(double) + h.npass * sizeof(cpl_filling_pass) + h.capflag;
    want += (size_t)f->nb * h.nobs * (3 * sizeof(double) + 1);
    if (want != len)
        return CPL_FAIL(&f->err, CPL_E_INPUT, "filling checkpoint: %zu bytes, its counts say %zu",
                        len, want);
    if (reserve(f, h.nobs, h.npass, h.capflag))
        return CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
    const unsigned char *p = (const unsigned char *)buf + sizeof h;
    for (int k = 0; k < f->nb; k++) {
        bucket_obs o;
        memcpy(&o, p, sizeof o), p += sizeof o;
        o.F = f->b[k].F, o.S = f->b[k].S, o.W = f->b[k].W, o.Z = f->b[k].Z;
        f->b[k] = o;
    }
    fill_arr *a = malloc((5 + 4 * (size_t)f->nb) * sizeof *a);
    if (!a) return CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
    const size_t na = arrays(f, &h, a);
    for (size_t i = 0; i < na; i++)
        if (a[i].bytes) memcpy(a[i].ptr, p, a[i].bytes), p += a[i].bytes;
    free(a);
    double *v[FILL_NS];
    scalars(f, v);
    for (int i = 0; i < FILL_NS; i++) *v[i] = h.scal[i];
    f->nobs = h.nobs, f->npass = h.npass, f->v_n = h.v_n;
    f->lost_seen = h.lost_seen, f->owed = h.owed, f->returned = h.returned, f->rng = h.rng;
    return CPL_OK;
}
