/* Checkpoint and resume of a coupled run (cpl/run.h): the run's own state (the series so far,
 * the bucket passes, the per-bucket looks, the entry-speed and spill sums, the boot bed as it
 * was at the start, the snapshot clock and times) packed as the caller's block of the coupled
 * checkpoint (cpl/checkpoint.h). Layout (blob.h): a header of counts, then the arrays in the
 * order of `arrays`. */
#include <cpl/checkpoint.h>
#include <cpl/run.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blob.h"
#include "err.h"
#include "run_impl.h"

enum { RUN_MAGIC = 0x72756e31 }; /* "run1" */

typedef struct {
    uint32_t magic, n_ser, size_pass, nb;
    uint64_t cap, npass, n, losses_told, nsnap;
    double scal[13];
} run_head;

/* The run's doubles that carry over (the same order both ways). */
static void scalars(cpl_run *r, double *v[13])
{
    double *t[13] = {&r->spilled_kg, &r->v1_mom, &r->v1_mass, &r->bed_top, &r->bed_depth,
                     &r->bed_swept, &r->bed_kg, &r->r_sweep, &r->bw_prev, &r->t,
                     &r->elastic0_J, &r->t_off, &r->next_snap};
    memcpy(v, t, sizeof t);
}

static int arrays(cpl_run *r, const run_head *h, cpl_blob_arr a[6])
{
    const cpl_blob_arr t[6] = {{r->flag, h->cap},
                          {r->pass, h->npass * sizeof *r->pass},
                          {r->z_prev, h->nb * sizeof *r->z_prev},
                          {r->J_prev, 6 * (size_t)h->nb * sizeof *r->J_prev},
                          {r->ser, h->n * sizeof *r->ser},
                          {r->snap_t, h->nsnap * sizeof *r->snap_t}};
    memcpy(a, t, sizeof t);
    return 6;
}

static int pack(cpl_run *r, unsigned char **out, size_t *len)
{
    run_head h = {RUN_MAGIC, CPL_RUN_SER_N, sizeof(run_pass), (uint32_t)r->nb, r->cap,
                  r->npass, r->n, r->losses_told, r->nsnap, {0}};
    double *v[13];
    scalars(r, v);
    cpl_blob_scalars_out(v, h.scal, 13);
    cpl_blob_arr a[6];
    const int na = arrays(r, &h, a);
    *out = cpl_blob_pack(&h, sizeof h, a, (size_t)na, len);
    return *out ? CPL_OK : CPL_E_NOMEM;
}

int cpl_run_checkpoint(cpl_run *run, const char *path)
{
    if (cpl_run_checkpoint_due_snapshot(run)) return CPL_E_IO;
    unsigned char *b = NULL;
    size_t n = 0;
    if (pack(run, &b, &n)) return CPL_E_NOMEM;
    const int rc = cpl_sim_checkpoint_write(run->sim, path, b, n);
    free(b);
    if (rc) CPL_FAIL(&run->err, rc, "%s", cpl_sim_errmsg(run->sim));
    return rc;
}

/* Size the run's growable arrays for the block's counts. */
static int reserve(cpl_run *r, const run_head *h)
{
    unsigned char *f = realloc(r->flag, h->cap ? h->cap : 1);
    if (!f) return CPL_E_NOMEM;
    r->flag = f, r->cap = h->cap;
    run_pass *p = realloc(r->pass, (h->npass ? h->npass : 1) * sizeof *p);
    if (!p) return CPL_E_NOMEM;
    r->pass = p, r->cappass = h->npass;
    double(*s)[CPL_RUN_SER_N] = realloc(r->ser, (h->n ? h->n : 1) * sizeof *s);
    if (!s) return CPL_E_NOMEM;
    r->ser = s, r->capser = h->n;
    double *st = realloc(r->snap_t, (h->nsnap ? h->nsnap : 1) * sizeof *st);
    if (!st) return CPL_E_NOMEM;
    r->snap_t = st, r->capsnap = h->nsnap;
    return CPL_OK;
}

int cpl_run_unpack(cpl_run *run, const void *buf, size_t len)
{
    run_head h;
    if (len < sizeof h) return CPL_FAIL(&run->err, CPL_E_INPUT, "run checkpoint: %zu bytes", len);
    memcpy(&h, buf, sizeof h);
    if (h.magic != RUN_MAGIC)
        return CPL_FAIL(&run->err, CPL_E_INPUT, "run checkpoint: not written by elevsim run (the "
                        "checkpoint's block is another command's)");
    if (h.n_ser != CPL_RUN_SER_N || h.size_pass != sizeof(run_pass) ||
        (int)h.nb != run->nb || h.cap > len || h.npass > len || h.n > len || h.nsnap > len)
        return CPL_FAIL(&run->err, CPL_E_INPUT, "run checkpoint: not one of this build and case "
                        "(%u series channels, %u buckets; this run has %d, %d)", h.n_ser, h.nb,
                        CPL_RUN_SER_N, run->nb);
    cpl_blob_arr a[6];
    int na = arrays(run, &h, a);
    const size_t want = cpl_blob_size(sizeof h, a, (size_t)na);
    if (want != len)
        return CPL_FAIL(&run->err, CPL_E_INPUT, "run checkpoint: %zu bytes, its counts say %zu",
                        len, want);
    if (reserve(run, &h)) return CPL_FAIL(&run->err, CPL_E_NOMEM, "out of memory");
    na = arrays(run, &h, a); /* the pointers after reserve */
    cpl_blob_read(buf, sizeof h, a, (size_t)na);
    double *v[13];
    scalars(run, v);
    cpl_blob_scalars_in(h.scal, v, 13);
    run->npass = h.npass, run->n = h.n, run->losses_told = h.losses_told, run->nsnap = h.nsnap;
    return CPL_OK;
}
