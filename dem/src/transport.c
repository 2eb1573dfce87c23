/* transport.c: the DEM over MPI ranks (dem/comm.h, docs/design.md "Distributed runs").
 *
 * Slabs along z (dem/decomp.h). Each rank owns the particles of its slab at [0, n) of its store
 * and holds, at [n, n + ng), ghosts: copies of the neighbours' particles within the neighbour
 * list's cut-off w = 2 r_max + skin + reach of its faces. A slab is never thinner than w, so
 * ghosts come only from the two neighbouring ranks (the first and the last have one).
 *
 * Pairs: an owned-owned pair is listed as on one process (j > i); an owned-ghost pair only on
 * the rank that owns its lower id (neighbour.c), so each pair is evaluated once in the whole run
 * -- its history lives there, its dissipation is booked once -- and the force it puts on the
 * ghost is sent back to the ghost's owner (the reverse exchange, LAMMPS's "newton on"). The
 * per-step traffic is then 9 doubles per ghost forward (position, velocity, spin) and 6 back
 * (force, torque).
 *
 * Rebuilds are collective: a rank that needs one makes all rebuild (the flag's max). At a
 * rebuild each rank sends the particles that left its slab to their owners together with the
 * contact histories whose lower id they are, then builds the ghosts afresh. Particles move
 * less than the skin between rebuilds, so the migration targets only neighbours; it is an
 * all-to-all all the same (a particle that jumps, a restart's first step: no special case). At
 * dem_ctx_init every rank holds the whole case and keeps what lies in its slab.
 *
 * Deterministic for a given rank count: everything received is placed in rank order, what
 * stays keeps its order, and sums over ranks run in rank order (dem_comm_sum). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_impl.h"

#ifdef ELEVSIM_HAVE_MPI
#include <mpi.h>
MPI_Comm dem_comm_mpi_of(const dem_comm *c);
#endif

#define FWD 9 /* x y z vx vy vz wx wy wz */
#define REV 6 /* fx fy fz tx ty tz */
#define HPACK (2 + DEM_HIST)

struct dem_xport {
    int rank, size;
    dem_decomp *dd;
    double width;        /* ghost width [m] */
    /* the ghosts this rank sends: owned indices, to the lower (0) and the upper (1) neighbour */
    size_t *send[2], nsend[2], cap_send[2];
    size_t nrecv[2];     /* ghosts from the lower, then the upper neighbour, at [n, n + ng) */
    int64_t *gid;        /* ids of the ghosts (their map entries are dropped at the rebuild) */
    size_t cap_gid;
    double *buf[2], *rbuf[2];
    size_t cap_buf[2], cap_rbuf[2];
    long ghosts_sent;    /* over the run: ghosts built (for the communication model) */
    long rebuilds;       /* list builds with a valid list before them (the balance's clock) */
    double imbalance;    /* max / mean slab cost after the last balance */
};

#ifdef ELEVSIM_HAVE_MPI
static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap) return DEM_OK;
    size_t nc = *cap ? *cap : 1024;
    while (nc < need) nc *= 2;
    void *q = realloc(*p, nc * elem);
    if (!q) return DEM_E_NOMEM;
    *p = q, *cap = nc;
    return DEM_OK;
}
#define grow_d(p, cap, need) grow((void **)(p), (cap), (need), sizeof(double))

/* Every rank's mine[0..my) one after the other in rank order, on every rank (collective);
 * *all malloc'ed (the caller frees it), *tot its length. */
static int allgather(dem_ctx *ctx, const double *mine, size_t my, double **all, size_t *tot)
{
    struct dem_xport *x = ctx->xp;
    MPI_Comm c = dem_comm_mpi_of(ctx->comm);
    *all = NULL, *tot = 0;
    int *cnt = malloc(2 * (size_t)x->size * sizeof *cnt), *dsp = cnt ? cnt + x->size : NULL;
    int st = dem_comm_agree(ctx->comm, ctx, cnt ? DEM_OK : DEM_FAIL(ctx, DEM_E_NOMEM, "gather"));
    if (st) return st;
    int m = (int)my;
    MPI_Allgather(&m, 1, MPI_INT, cnt, 1, MPI_INT, c);
    long t = 0;
    for (int r = 0; r < x->size; r++) dsp[r] = (int)t, t += cnt[r];
    double *a = malloc(((size_t)t + 1) * sizeof *a);
    st = dem_comm_agree(ctx->comm, ctx, a ? DEM_OK : DEM_FAIL(ctx, DEM_E_NOMEM, "gather"));
    if (!st) {
        MPI_Allgatherv(mine, m, MPI_DOUBLE, a, cnt, dsp, MPI_DOUBLE, c);
        *all = a, *tot = (size_t)t;
    }
    free(cnt);
    return st;
}
#endif

void dem_xport_free(dem_ctx *ctx)
{
    struct dem_xport *x = ctx->xp;
    if (!x) return;
    dem_decomp_free(&x->dd);
    for (int k = 0; k < 2; k++) {
        free(x->send[k]);
        free(x->buf[k]);
        free(x->rbuf[k]);
    }
    free(x->gid);
    free(x);
    ctx->xp = NULL;
}

int dem_xport_sum(const dem_ctx *ctx, double *v, int n)
{
    if (!ctx->xp) return DEM_OK;
    return dem_comm_sum(ctx->comm, v, n);
}

int dem_xport_owns(const dem_ctx *ctx, double z)
{
    return !ctx->xp || dem_decomp_owner(ctx->xp->dd, z) == ctx->xp->rank;
}

static inline int in_box(const dem_store *s, size_t k, const double lo[3], const double hi[3])
{
    return s->x[k] >= lo[0] && s->x[k] <= hi[0] && s->y[k] >= lo[1] && s->y[k] <= hi[1] &&
           s->z[k] >= lo[2] && s->z[k] <= hi[2];
}

int dem_xport_gather_box(dem_ctx *ctx, const double lo[3], const double hi[3], double **out,
                         size_t *n)
{
    const dem_store *s = &ctx->p;
    *out = NULL, *n = 0;
    size_t m = 0;
    for (size_t k = 0; k < s->n; k++) m += in_box(s, k, lo, hi);
    double *mine = malloc((4 * m + 1) * sizeof *mine);
    int st = mine ? DEM_OK : DEM_FAIL(ctx, DEM_E_NOMEM, "insertion: out of memory");
    size_t q = 0;
    for (size_t k = 0; mine && k < s->n; k++)
        if (in_box(s, k, lo, hi))
            mine[q++] = s->x[k], mine[q++] = s->y[k], mine[q++] = s->z[k], mine[q++] = s->r[k];
    if (!ctx->xp) { /* one process: its own */
        *out = mine, *n = m;
        return st;
    }
#ifdef ELEVSIM_HAVE_MPI
    size_t tot = 0;
    st = dem_comm_agree(ctx->comm, ctx, st);
    if (!st && !(st = allgather(ctx, mine, 4 * m, out, &tot))) *n = tot / 4;
#endif
    free(mine);
    return st;
}

int dem_xport_sync(dem_ctx *ctx, int rc, int *flag)
{
    if (!ctx->xp) return rc;
    if (!flag) return dem_comm_agree(ctx->comm, ctx, rc);
#ifdef ELEVSIM_HAVE_MPI
    /* one reduction for both (a step's latency on shared memory is a few of these): the max of
     * -(first failing rank) and of the flag */
    int v[2] = {rc != DEM_OK ? -ctx->xp->rank : -ctx->xp->size, *flag}, w[2];
    MPI_Allreduce(v, w, 2, MPI_INT, MPI_MAX, dem_comm_mpi_of(ctx->comm));
    *flag = w[1];
    if (-w[0] == ctx->xp->size) return DEM_OK;
#endif
    return dem_comm_agree(ctx->comm, ctx, rc); /* someone failed: its code and message */
}

#ifdef ELEVSIM_HAVE_MPI
/* The list's cut-off: the widest pair the list can hold (neighbour.c's cell size). */
static double cutoff(const dem_ctx *ctx)
{
    double rmin, rmax;
    dem_radius_range(ctx, &rmin, &rmax);
    if (!isfinite(rmax) || rmax <= 0) rmax = 1e-3;
    return 2.0 * rmax + ctx->skin + ctx->contact_reach;
}

/* Drop the ghosts: unmap their ids (a ghost's map entry points past the owned range). */
static void drop_ghosts(dem_ctx *ctx)
{
    struct dem_xport *x = ctx->xp;
    const size_t n = ctx->p.n;
    for (size_t g = 0; g < ctx->ng; g++) {
        const int64_t id = x->gid[g];
        if ((size_t)id < ctx->id_cap && ctx->idx_of_id[id] >= (int64_t)n) ctx->idx_of_id[id] = -1;
    }
    ctx->ng = 0;
    x->nrecv[0] = x->nrecv[1] = 0;
}

/* Counts to every rank, then the data, both all-to-all (doubles, `per` of them per item). */
static int alltoall(dem_ctx *ctx, const double *sbuf, const int *scount, int per, double **rbuf,
                    size_t *cap, int *rcount, long *nrecv)
{
    struct dem_xport *x = ctx->xp;
    MPI_Comm c = dem_comm_mpi_of(ctx->comm);
    MPI_Alltoall(scount, 1, MPI_INT, rcount, 1, MPI_INT, c);
    int *sd = malloc(4 * (size_t)x->size * sizeof *sd);
    if (!sd) return DEM_E_NOMEM;
    int *sc = sd + x->size, *rd = sc + x->size, *rc = rd + x->size;
    long tot = 0, stot = 0;
    for (int r = 0; r < x->size; r++) {
        sc[r] = scount[r] * per, rc[r] = rcount[r] * per;
        sd[r] = (int)stot, rd[r] = (int)tot;
        stot += sc[r], tot += rc[r];
    }
    int st = grow_d(rbuf, cap, (size_t)tot + 1);
    if (!st) MPI_Alltoallv(sbuf, sc, sd, MPI_DOUBLE, *rbuf, rc, rd, MPI_DOUBLE, c);
    free(sd);
    *nrecv = tot / per;
    return st;
}
#endif

int dem_xport_init(dem_ctx *ctx)
{
    if (!ctx->comm || dem_comm_size(ctx->comm) == 1) return DEM_OK;
#ifndef ELEVSIM_HAVE_MPI
    return DEM_FAIL(ctx, DEM_E_INPUT, "a communicator of %d ranks in a build without MPI",
                    dem_comm_size(ctx->comm));
#else
    const int size = dem_comm_size(ctx->comm);
    int rc = DEM_OK;
    if (!ctx->have_domain)
        rc = DEM_FAIL(ctx, DEM_E_INPUT, "a run on %d ranks needs a domain (run.domain): the "
                      "slabs split its height", size);
    else if (ctx->cl && (ctx->cl->ntypes || ctx->cl->nb))
        rc = DEM_FAIL(ctx, DEM_E_INPUT, "clumps are not distributed over ranks yet (%d ranks)",
                      size);
    struct dem_xport *x = NULL;
    if (!rc && !(x = calloc(1, sizeof *x))) rc = DEM_FAIL(ctx, DEM_E_NOMEM, "transport");
    if (!rc) {
        x->rank = dem_comm_rank(ctx->comm), x->size = size;
        x->width = cutoff(ctx);
        rc = dem_decomp_create(ctx, size, ctx->dom_lo[2], ctx->dom_hi[2], x->width, &x->dd);
    }
    ctx->xp = x;
    rc = dem_comm_agree(ctx->comm, ctx, rc);
    if (rc) {
        dem_xport_free(ctx);
        return rc;
    }
    /* every rank holds the whole case: each keeps what falls in its slab (a history read from
     * a restart stays in the stash of every rank and is taken up where its particle is) */
    dem_store *st = &ctx->p;
    /* the faces at the particles' height quantiles (every rank sees them all, so the faces come
     * out the same on each): an equal share of particles per slab from the first step. Below
     * 100 particles a rank the slabs stay equal (a quantile of a handful says little). */
    double imb0 = 1, imb1 = 1;
    if (st->n >= 100 * (size_t)size &&
        (rc = dem_decomp_balance(ctx, x->dd, st->n, st->z, NULL, &imb0, &imb1)))
        return dem_comm_agree(ctx->comm, ctx, rc);
    unsigned char *keep = malloc(st->n ? st->n : 1);
    if (!keep) rc = DEM_FAIL(ctx, DEM_E_NOMEM, "transport: distributing %zu particles", st->n);
    for (size_t k = 0; keep && k < st->n; k++)
        keep[k] = dem_decomp_owner(x->dd, st->z[k]) == x->rank;
    if (keep) dem_store_compact(ctx, keep);
    free(keep);
    return dem_comm_agree(ctx->comm, ctx, rc);
#endif
}

#ifdef ELEVSIM_HAVE_MPI
/* The part contacts' histories go with their particles too: dest[k] is the new owner of the
 * particle at index k, read through idx_of_id before the store changes (collective). */
static int migrate_part_history(dem_ctx *ctx, const int *dest, size_t n)
{
    struct dem_xport *x = ctx->xp;
    const size_t W = dem_parts_stash_width();
    size_t ns = 0;
    int *cnt = calloc(2 * (size_t)x->size, sizeof *cnt), *rcnt = cnt ? cnt + x->size : NULL;
    int *d = NULL;
    unsigned char *keep = NULL;
    double *sb = NULL, *rb = NULL;
    size_t cap_rb = 0;
    long nin = 0, nout = 0;
    int st = cnt ? dem_parts_stash_begin(ctx, &ns) : DEM_E_NOMEM;
    if (!st && (!(d = malloc((ns ? ns : 1) * sizeof *d)) || !(keep = malloc(ns ? ns : 1))))
        st = DEM_E_NOMEM;
    for (size_t k = 0; !st && k < ns; k++) {
        const int64_t id = dem_parts_stash_id(ctx, k);
        const int64_t i = id >= 0 && (size_t)id < ctx->id_cap ? ctx->idx_of_id[id] : -1;
        d[k] = i >= 0 && (size_t)i < n ? dest[i] : x->rank;
        keep[k] = d[k] == x->rank;
        if (!keep[k]) cnt[d[k]]++, nout++;
    }
    if (!st && !(sb = malloc((size_t)(nout ? nout : 1) * W * sizeof *sb))) st = DEM_E_NOMEM;
    if (!st) { /* by destination rank, each in stash order */
        long *off = calloc((size_t)x->size, sizeof *off);
        if (!off) st = DEM_E_NOMEM;
        for (int r = 1; off && r < x->size; r++) off[r] = off[r - 1] + cnt[r - 1];
        for (size_t k = 0; off && k < ns; k++)
            if (!keep[k]) dem_parts_stash_pack(ctx, k, sb + W * (size_t)off[d[k]]++);
        free(off);
    }
    st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "part histories") : DEM_OK);
    if (!st) {
        st = alltoall(ctx, sb, cnt, (int)W, &rb, &cap_rb, rcnt, &nin);
        if (!st && ns + (size_t)nin > 0) st = dem_parts_stash_keep(ctx, keep, rb, (size_t)nin);
        st = dem_comm_agree(ctx->comm, ctx, st);
    }
    free(cnt), free(d), free(keep), free(sb), free(rb);
    return st;
}
#endif

#ifdef ELEVSIM_HAVE_MPI
/* Rebalance every this many rebuilds (the first one after init included), as LAMMPS's
 * `fix balance N` / LIGGGHTS's `fix balance`: a settled bed rebuilds rarely, a flowing one
 * often, and the cost moves with the material. */
#define BALANCE_EVERY 20

/* The faces moved to the measured cost (collective): each particle's cost in the thread
 * blocks' model (dem_forces_costs: listed pairs, contacts, part candidates), gathered with its
 * height from every rank, so that every rank moves its faces to the same quantiles. */
static int rebalance(dem_ctx *ctx)
{
    struct dem_xport *x = ctx->xp;
    const dem_store *s = &ctx->p;
    const size_t n = s->n;
    double *mine = malloc((2 * n + 1) * sizeof *mine), *cost = malloc((n + 1) * sizeof *cost);
    int st = dem_comm_agree(ctx->comm, ctx, mine && cost ? DEM_OK
                                                         : DEM_FAIL(ctx, DEM_E_NOMEM, "balance"));
    double *all = NULL, *z = NULL;
    size_t tot = 0;
    if (!st) {
        dem_forces_costs(ctx, cost);
        for (size_t i = 0; i < n; i++) mine[2 * i] = s->z[i], mine[2 * i + 1] = cost[i];
        st = allgather(ctx, mine, 2 * n, &all, &tot);
    }
    const size_t N = tot / 2;
    if (!st) st = dem_comm_agree(ctx->comm, ctx, (z = malloc((N + 1) * sizeof *z)) ? DEM_OK
                                     : DEM_FAIL(ctx, DEM_E_NOMEM, "balance"));
    if (!st) {
        for (size_t k = 0; k < N; k++) z[k] = all[2 * k], all[k] = all[2 * k + 1];
        double b = 1, a = 1;
        st = dem_comm_agree(ctx->comm, ctx, dem_decomp_balance(ctx, x->dd, N, z, all, &b, &a));
        x->imbalance = a;
    }
    free(mine), free(cost), free(all), free(z);
    return st;
}
#endif

int dem_xport_migrate(dem_ctx *ctx, dem_saved_hist **sv, size_t *nsv)
{
    struct dem_xport *x = ctx->xp;
    if (!x) return DEM_OK;
#ifdef ELEVSIM_HAVE_MPI
    dem_store *s = &ctx->p;
    /* the list's costs are read before the ghosts go (a pair's partner may be one) */
    /* the same decision on every rank: a count of the builds (the one at init has no list) */
    if (x->rebuilds++ % BALANCE_EVERY == 1) {
        const int rc = rebalance(ctx);
        if (rc) return rc;
    }
    drop_ghosts(ctx);
    const size_t n = s->n;
    int st = DEM_OK;
    int *dest = malloc((n ? n : 1) * sizeof *dest);
    unsigned char *keep = malloc(n ? n : 1);
    int *pc = calloc(2 * (size_t)x->size, sizeof *pc), *hc = pc ? pc + x->size : NULL;
    int *prc = calloc(2 * (size_t)x->size, sizeof *prc), *hrc = prc ? prc + x->size : NULL;
    int *hdest = malloc((*nsv ? *nsv : 1) * sizeof *hdest);
    double *pb = NULL, *hb = NULL, *rp = NULL, *rh = NULL;
    size_t cap_rp = 0, cap_rh = 0;
    if (!dest || !keep || !pc || !prc || !hdest) st = DEM_E_NOMEM;
    long nout = 0, hout = 0;
    for (size_t k = 0; !st && k < n; k++) {
        dest[k] = dem_decomp_owner(x->dd, s->z[k]);
        keep[k] = dest[k] == x->rank;
        if (!keep[k]) pc[dest[k]]++, nout++;
    }
    /* a history goes where its lower id's particle goes (a: owned here, neighbour.c) */
    for (size_t q = 0; !st && q < *nsv; q++) {
        const dem_saved_hist *h = &(*sv)[q];
        const int64_t ia = (size_t)h->a < ctx->id_cap ? ctx->idx_of_id[h->a] : -1;
        hdest[q] = ia >= 0 && (size_t)ia < n ? dest[ia] : x->rank;
        if (hdest[q] != x->rank) hc[hdest[q]]++, hout++;
    }
    if (!st && (!(pb = malloc((size_t)(nout ? nout : 1) * DEM_PACK * sizeof *pb)) ||
                !(hb = malloc((size_t)(hout ? hout : 1) * HPACK * sizeof *hb))))
        st = DEM_E_NOMEM;
    st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "migration buffers") : DEM_OK);
    if (!st) st = migrate_part_history(ctx, dest, n);
    if (!st) {
        /* pack by destination rank, each in index order */
        long *po = calloc((size_t)x->size * 2, sizeof *po), *ho = po ? po + x->size : NULL;
        if (!po) st = DEM_E_NOMEM;
        for (int r = 1; po && r < x->size; r++) po[r] = po[r - 1] + pc[r - 1], ho[r] = ho[r - 1] + hc[r - 1];
        for (size_t k = 0; po && k < n; k++)
            if (!keep[k]) dem_store_pack(ctx, k, pb + DEM_PACK * po[dest[k]]++);
        for (size_t q = 0; po && q < *nsv; q++) {
            if (hdest[q] == x->rank) continue;
            double *o = hb + HPACK * ho[hdest[q]]++;
            o[0] = (double)(*sv)[q].a, o[1] = (double)(*sv)[q].b;
            memcpy(o + 2, (*sv)[q].h, DEM_HIST * sizeof *o);
        }
        free(po);
        st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "migration") : DEM_OK);
    }
    long pin = 0, hin = 0;
    if (!st) {
        st = alltoall(ctx, pb, pc, DEM_PACK, &rp, &cap_rp, prc, &pin);
        if (!st) st = alltoall(ctx, hb, hc, HPACK, &rh, &cap_rh, hrc, &hin);
        st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "migration exchange") : DEM_OK);
    }
    if (!st) {
        /* what stays keeps its order; arrivals follow in rank order */
        dem_store_compact(ctx, keep);
        int64_t maxid = -1;
        for (long q = 0; q < pin; q++)
            if ((int64_t)rp[DEM_PACK * q + 15] > maxid) maxid = (int64_t)rp[DEM_PACK * q + 15];
        if (dem_store_reserve(ctx, s->n + (size_t)pin) || dem_store_id_map(ctx, maxid))
            st = DEM_E_NOMEM;
        for (long q = 0; !st && q < pin; q++) dem_store_unpack(ctx, s->n++, rp + DEM_PACK * q);
        /* the histories that stay, then those received */
        size_t w = 0;
        for (size_t q = 0; q < *nsv; q++)
            if (hdest[q] == x->rank) (*sv)[w++] = (*sv)[q];
        dem_saved_hist *nv = realloc(*sv, (w + (size_t)hin + 1) * sizeof *nv);
        if (!nv) st = DEM_E_NOMEM;
        else {
            for (long q = 0; q < hin; q++) {
                const double *i = rh + HPACK * q;
                nv[w].a = (int64_t)i[0], nv[w].b = (int64_t)i[1];
                memcpy(nv[w].h, i + 2, DEM_HIST * sizeof *i);
                w++;
            }
            *sv = nv;
            *nsv = w;
        }
        st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "migration: out of memory") : DEM_OK);
    }
    free(dest), free(keep), free(pc), free(prc), free(hdest), free(pb), free(hb), free(rp), free(rh);
    return st;
#else
    (void)sv, (void)nsv;
    return DEM_OK;
#endif
}

#ifdef ELEVSIM_HAVE_MPI
/* Exchange with both neighbours: sbuf[k] (scount[k] items of `per` doubles) to the lower (0)
 * and the upper (1) neighbour, rbuf[k] (rcount[k] items) from them. Non-blocking pairs. */
static void exchange(dem_ctx *ctx, double *const sbuf[2], const size_t scount[2],
                     double *const rbuf[2], const size_t rcount[2], int per, int tag)
{
    struct dem_xport *x = ctx->xp;
    MPI_Comm c = dem_comm_mpi_of(ctx->comm);
    MPI_Request rq[4];
    int nr = 0;
    const int nb[2] = {x->rank - 1, x->rank + 1};
    for (int k = 0; k < 2; k++) {
        if (nb[k] < 0 || nb[k] >= x->size) continue;
        MPI_Irecv(rbuf[k], (int)(rcount[k] * (size_t)per), MPI_DOUBLE, nb[k], tag, c, &rq[nr++]);
        MPI_Isend(sbuf[k], (int)(scount[k] * (size_t)per), MPI_DOUBLE, nb[k], tag, c, &rq[nr++]);
    }
    MPI_Waitall(nr, rq, MPI_STATUSES_IGNORE);
}
#endif

int dem_xport_ghosts(dem_ctx *ctx)
{
    struct dem_xport *x = ctx->xp;
    if (!x) return DEM_OK;
#ifdef ELEVSIM_HAVE_MPI
    dem_store *s = &ctx->p;
    int st = DEM_OK;
    x->nsend[0] = x->nsend[1] = 0;
    for (size_t k = 0; k < s->n && !st; k++) {
        int g[2];
        const int ng = dem_decomp_ghost_ranks(x->dd, s->z[k], g);
        for (int q = 0; q < ng && !st; q++) {
            const int side = g[q] > x->rank;
            if ((st = grow((void **)&x->send[side], &x->cap_send[side], x->nsend[side] + 1,
                           sizeof(size_t))))
                break;
            x->send[side][x->nsend[side]++] = k;
        }
    }
    for (int k = 0; k < 2 && !st; k++) {
        st = grow_d(&x->buf[k], &x->cap_buf[k], (x->nsend[k] + 1) * DEM_PACK);
        for (size_t q = 0; !st && q < x->nsend[k]; q++)
            dem_store_pack(ctx, x->send[k][q], x->buf[k] + DEM_PACK * q);
    }
    st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "ghost lists") : DEM_OK);
    if (st) return st;
    /* the counts, then the ghosts */
    double sc[2] = {(double)x->nsend[0], (double)x->nsend[1]}, rc[2] = {0, 0};
    double *scp[2] = {&sc[0], &sc[1]}, *rcp[2] = {&rc[0], &rc[1]};
    const size_t one[2] = {1, 1};
    exchange(ctx, scp, one, rcp, one, 1, 11);
    x->nrecv[0] = (size_t)rc[0], x->nrecv[1] = (size_t)rc[1];
    for (int k = 0; k < 2 && !st; k++)
        st = grow_d(&x->rbuf[k], &x->cap_rbuf[k], (x->nrecv[k] + 1) * DEM_PACK);
    const size_t ng = x->nrecv[0] + x->nrecv[1];
    if (!st && (dem_store_reserve(ctx, s->n + ng + 1) ||
                (ng > x->cap_gid && !(x->gid = realloc(x->gid, ng * sizeof *x->gid)))))
        st = DEM_E_NOMEM;
    if (!st && ng > x->cap_gid) x->cap_gid = ng;
    st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "ghosts: out of memory") : DEM_OK);
    if (st) return st;
    exchange(ctx, x->buf, x->nsend, x->rbuf, x->nrecv, DEM_PACK, 12);
    int64_t maxid = -1;
    for (int k = 0; k < 2; k++)
        for (size_t q = 0; q < x->nrecv[k]; q++)
            if ((int64_t)x->rbuf[k][DEM_PACK * q + 15] > maxid)
                maxid = (int64_t)x->rbuf[k][DEM_PACK * q + 15];
    st = dem_store_id_map(ctx, maxid);
    st = dem_comm_agree(ctx->comm, ctx, st ? DEM_FAIL(ctx, st, "ghosts: id map") : DEM_OK);
    if (st) return st;
    size_t g = 0;
    for (int k = 0; k < 2; k++)
        for (size_t q = 0; q < x->nrecv[k]; q++, g++) {
            dem_store_unpack(ctx, s->n + g, x->rbuf[k] + DEM_PACK * q);
            x->gid[g] = s->id[s->n + g];
        }
    ctx->ng = ng;
    x->ghosts_sent += (long)(x->nsend[0] + x->nsend[1]);
    return DEM_OK;
#else
    return DEM_OK;
#endif
}

int dem_xport_forward(dem_ctx *ctx)
{
    struct dem_xport *x = ctx->xp;
    if (!x) return DEM_OK;
#ifdef ELEVSIM_HAVE_MPI
    dem_store *s = &ctx->p;
    /* the buffers hold DEM_PACK doubles per ghost since the build: FWD fit */
    for (int k = 0; k < 2; k++) {
        double *o = x->buf[k];
        for (size_t q = 0; q < x->nsend[k]; q++, o += FWD) {
            const size_t i = x->send[k][q];
            o[0] = s->x[i], o[1] = s->y[i], o[2] = s->z[i];
            o[3] = s->vx[i], o[4] = s->vy[i], o[5] = s->vz[i];
            o[6] = s->wx[i], o[7] = s->wy[i], o[8] = s->wz[i];
        }
    }
    exchange(ctx, x->buf, x->nsend, x->rbuf, x->nrecv, FWD, 13);
    size_t g = s->n;
    for (int k = 0; k < 2; k++) {
        const double *in = x->rbuf[k];
        for (size_t q = 0; q < x->nrecv[k]; q++, g++, in += FWD) {
            s->x[g] = in[0], s->y[g] = in[1], s->z[g] = in[2];
            s->vx[g] = in[3], s->vy[g] = in[4], s->vz[g] = in[5];
            s->wx[g] = in[6], s->wy[g] = in[7], s->wz[g] = in[8];
        }
    }
#endif
    return DEM_OK;
}

int dem_xport_reverse(dem_ctx *ctx)
{
    struct dem_xport *x = ctx->xp;
    if (!x) return DEM_OK;
#ifdef ELEVSIM_HAVE_MPI
    dem_store *s = &ctx->p;
    /* ghost forces go back the way the ghosts came: rbuf out, buf in */
    size_t g = s->n;
    for (int k = 0; k < 2; k++) {
        double *o = x->rbuf[k];
        for (size_t q = 0; q < x->nrecv[k]; q++, g++, o += REV) {
            o[0] = s->fx[g], o[1] = s->fy[g], o[2] = s->fz[g];
            o[3] = s->tx[g], o[4] = s->ty[g], o[5] = s->tz[g];
        }
    }
    exchange(ctx, x->rbuf, x->nrecv, x->buf, x->nsend, REV, 14);
    /* added in a fixed order: from the lower neighbour, then from the upper */
    for (int k = 0; k < 2; k++) {
        const double *in = x->buf[k];
        for (size_t q = 0; q < x->nsend[k]; q++, in += REV) {
            const size_t i = x->send[k][q];
            s->fx[i] += in[0], s->fy[i] += in[1], s->fz[i] += in[2];
            s->tx[i] += in[3], s->ty[i] += in[4], s->tz[i] += in[5];
        }
    }
#endif
    return DEM_OK;
}
