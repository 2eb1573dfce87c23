/* Checkpoint and resume of the filling observer (cpl/filling.h): its whole state (the
 * per-bucket looks and open passes, the series so far, the passes, the delivered-particle flags
 * and masses, the circulation counters and RNG) packed as the caller's block of a coupled
 * checkpoint (cpl/checkpoint.h), as run_checkpoint.c packs a run's. Layout (blob.h): a header
 * of counts and scalars, then the arrays in the order of `arrays` (the buckets' fixed parts
 * first). */
#include <cpl/filling.h>

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "blob.h"
#include "filling_impl.h"

enum { FILL_MAGIC = 0x66696c32, FILL_NS = 9 }; /* "fil2" */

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

/* The arrays of the block for counts h: the buckets' fixed parts (fixed, nb of them: the series
 * pointers are left out, they are arrays), 8 of the observer's, 4 per bucket. */
static size_t arrays(cpl_filling *f, const fill_head *h, bucket_obs *fixed, cpl_blob_arr *a)
{
    size_t n = 0;
    a[n++] = (cpl_blob_arr){fixed, h->nb * sizeof *fixed};
    a[n++] = (cpl_blob_arr){f->ts, h->nobs * sizeof(double)};
    a[n++] = (cpl_blob_arr){f->dlv_t, h->nobs * sizeof(double)};
    a[n++] = (cpl_blob_arr){f->dlv_m, h->nobs * sizeof(double)};
    a[n++] = (cpl_blob_arr){f->pw, h->nobs * sizeof(double)};
    a[n++] = (cpl_blob_arr){f->tq, h->nobs * sizeof(double)};
    a[n++] = (cpl_blob_arr){f->bed, h->nobs * sizeof(double)};
    a[n++] = (cpl_blob_arr){f->pass, h->npass * sizeof *f->pass};
    a[n++] = (cpl_blob_arr){f->flag, h->capflag};
    for (uint32_t k = 0; k < h->nb; k++) {
        a[n++] = (cpl_blob_arr){f->b[k].F, h->nobs * sizeof(double)};
        a[n++] = (cpl_blob_arr){f->b[k].S, h->nobs * sizeof(double)};
        a[n++] = (cpl_blob_arr){f->b[k].W, h->nobs * sizeof(double)};
        a[n++] = (cpl_blob_arr){f->b[k].Z, h->nobs};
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
    cpl_blob_scalars_out(v, h.scal, FILL_NS);
    return h;
}

/* Room for the array list and the buckets' fixed parts of f. */
static int lists(cpl_filling *f, cpl_blob_arr **a, bucket_obs **fixed)
{
    *a = malloc((9 + 4 * (size_t)f->nb) * sizeof **a);
    *fixed = malloc((f->nb ? (size_t)f->nb : 1) * sizeof **fixed);
    if (*a && *fixed) return 0;
    free(*a), free(*fixed);
    return -1;
}

int cpl_filling_pack(cpl_filling *f, void **out, size_t *len)
{
    const fill_head h = head_of(f);
    cpl_blob_arr *a;
    bucket_obs *fixed;
    if (lists(f, &a, &fixed))
        return CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
    for (int k = 0; k < f->nb; k++) {
        fixed[k] = f->b[k];
        fixed[k].F = fixed[k].S = fixed[k].W = NULL, fixed[k].Z = NULL;
    }
    const size_t na = arrays(f, &h, fixed, a);
    *out = cpl_blob_pack(&h, sizeof h, a, na, len);
    free(a), free(fixed);
    return *out ? CPL_OK : CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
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

/* Read the arrays of a checked block into f; the buckets keep their series pointers. */
static int read_arrays(cpl_filling *f, const fill_head *h, const void *buf, size_t len)
{
    cpl_blob_arr *a;
    bucket_obs *fixed;
    if (lists(f, &a, &fixed))
        return CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
    size_t na = arrays(f, h, fixed, a);
    const size_t want = cpl_blob_size(sizeof *h, a, na);
    int rc = CPL_OK;
    if (want != len)
        rc = CPL_FAIL(&f->err, CPL_E_INPUT, "filling checkpoint: %zu bytes, its counts say %zu",
                      len, want);
    else if (reserve(f, h->nobs, h->npass, h->capflag))
        rc = CPL_FAIL(&f->err, CPL_E_NOMEM, "filling checkpoint: out of memory");
    if (!rc) {
        na = arrays(f, h, fixed, a); /* the pointers after reserve */
        cpl_blob_read(buf, sizeof *h, a, na);
        for (int k = 0; k < f->nb; k++) {
            bucket_obs o = fixed[k];
            o.F = f->b[k].F, o.S = f->b[k].S, o.W = f->b[k].W, o.Z = f->b[k].Z;
            f->b[k] = o;
        }
    }
    free(a), free(fixed);
    return rc;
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
    int rc = read_arrays(f, &h, buf, len);
    if (rc) return rc;
    double *v[FILL_NS];
    scalars(f, v);
    cpl_blob_scalars_in(h.scal, v, FILL_NS);
    f->nobs = h.nobs, f->npass = h.npass, f->v_n = h.v_n;
    f->lost_seen = h.lost_seen, f->owed = h.owed, f->returned = h.returned, f->rng = h.rng;
    return CPL_OK;
}
