/* Restart files: the complete dynamic state of a dem_ctx, so that a resumed run is bit for bit
 * the uninterrupted one (same thread count).
 *
 * Why verbatim: the neighbour list is stored as it is (CSR start/j, history, touch flags, the
 * cell grid of the last build) rather than rebuilt on reading. A rebuild would re-sort the
 * store and re-order the pair loop, so the force sums -- and from there every bit of the
 * trajectory -- would differ from the run that did not stop. Likewise the forces and torques of
 * the last evaluation are stored, not recomputed: they were evaluated with the half-step
 * velocities and advanced the contact history once; recomputing from the full-step state gives
 * other numbers and advances the history twice. x0/y0/z0 keep the rebuild criterion on the same
 * steps.
 *
 * Layout (docs/output-format.md): root attributes for the scalars; /materials, /particles,
 * /nlist, /rng, /parts, /inserts, /clumps groups. Everything is read and checked into scratch first, and
 * applied to the ctx only when the whole file is consistent. */
#include <dem/io.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "io_internal.h"

#include "contact/law.h"
#include "rolling/rolling.h"
#include "insert/insert_state.h"
#include "part/part_impl.h"
#include "part/part_state.h"

#define RESTART_FORMAT "elevsim-dem-restart"
/* 2: adds /clumps (clump bodies); 3: adds each pair's contact law and its parameters
 * (/materials/pair_laws, pair_law_params). Versions 1 and 2 are still read (without the law
 * check: they hold only the Hertz-Mindlin constants of a pair). */
#define RESTART_VERSION 4

/* The double arrays of the store, in file order, with their dataset names. */
#define STORE_DOUBLES(X)                                                                          \
    X(x) X(y) X(z) X(vx) X(vy) X(vz) X(wx) X(wy) X(wz) X(fx) X(fy) X(fz) X(tx) X(ty) X(tz)       \
    X(r) X(m) X(inv_m) X(inv_I) X(x0) X(y0) X(z0)
#define COUNT_ONE(f) +1
enum { N_STORE_DOUBLES = 0 STORE_DOUBLES(COUNT_ONE) };

/* Per material: rho E G nu; per pair: E* G* beta mu_s mu_r eta_r rolling damping_exact. */
enum { MAT_COLS = 4, PAIR_COLS = 8, NAME_LEN = 64, LAW_LEN = 32 };

/* The law's name of pair (a, b) into 32 bytes, and its parameters. */
static void pair_law_row(const dem_pair_rec *p, char *name, double *par)
{
    memset(name, 0, LAW_LEN);
    snprintf(name, LAW_LEN, "%s", p->law ? p->law->name : "hertz_mindlin");
    for (int k = 0; k < DEM_LAW_MAX_PARAMS; k++) par[k] = p->law_par[k];
}

static void pair_row(const dem_pair_rec *p, double *row)
{
    row[0] = p->E_star;
    row[1] = p->G_star;
    row[2] = p->beta;
    row[3] = p->mu_s;
    row[4] = p->mu_r;
    row[5] = p->eta_r;
    row[6] = p->roll ? dem_rolling_index(p->roll) : 0; /* rolling/rolling_list.h; unset: none */
    row[7] = p->damping_exact;
}

#define TRY(expr)                                                                                 \
    do {                                                                                          \
        if ((rc = (expr)) != DEM_OK) goto done;                                                   \
    } while (0)

static int write_blob(dem_ctx *ctx, dem_hid file, const char *group, const void *buf, size_t n,
                      const char *shown)
{
    dem_hid g;
    int rc = dem_h5_group(ctx, file, group, shown, &g);
    if (rc) return rc;
    uint64_t d = n;
    rc = dem_h5_write_sum(ctx, g, "state", DEM_H5_U8, 1, &d, buf, shown);
    dem_h5_group_close(g);
    return rc;
}

/* Pack a module's state into a malloc'ed buffer (*buf NULL and *n 0 when the module has none). */
static int pack(dem_ctx *ctx, size_t (*fn)(const dem_ctx *, void *, size_t), void **buf,
                size_t *n, const char *what)
{
    *buf = NULL;
    *n = 0;
    if (!fn) return DEM_OK;
    size_t need = fn(ctx, NULL, 0);
    if (!need) return DEM_OK;
    void *b = malloc(need);
    if (!b) return DEM_FAIL(ctx, DEM_E_NOMEM, "restart: %zu bytes for the %s state", need, what);
    size_t got = fn(ctx, b, need);
    if (got != need) {
        free(b);
        return DEM_FAIL(ctx, DEM_E_INTERNAL, "restart: %s state size changed (%zu, then %zu)",
                        what, need, got);
    }
    *buf = b;
    *n = need;
    return DEM_OK;
}

static int write_file(dem_ctx *ctx, dem_hid f, const char *path)
{
    int rc = DEM_OK;
    dem_hid g = -1;
    void *pb = NULL, *ib = NULL, *cb = NULL;
    size_t pn = 0, in = 0, cn = 0;
    const dem_store *s = &ctx->p;
    const dem_nlist *nl = &ctx->nl;
    double *mat = NULL, *pairs = NULL, *lawp = NULL;
    char *names = NULL, *lawn = NULL;

    /* scalars */
    int32_t ver = RESTART_VERSION, nthr = ctx->n_threads, nmat = ctx->nmat;
    int64_t i64[5] = {ctx->step, ctx->next_id, ctx->rebuilds, ctx->lost, ctx->contacts};
    uint64_t np = s->n, seed = ctx->seed;
    TRY(dem_h5_attr_str(ctx, f, "format", RESTART_FORMAT, path));
    TRY(dem_h5_attr(ctx, f, "version", DEM_H5_I32, 1, &ver, path));
    TRY(dem_h5_attr(ctx, f, "time_s", DEM_H5_F64, 1, &ctx->t, path));
    TRY(dem_h5_attr(ctx, f, "step", DEM_H5_I64, 1, &i64[0], path));
    TRY(dem_h5_attr(ctx, f, "next_id", DEM_H5_I64, 1, &i64[1], path));
    TRY(dem_h5_attr(ctx, f, "rebuilds", DEM_H5_I64, 1, &i64[2], path));
    TRY(dem_h5_attr(ctx, f, "lost", DEM_H5_I64, 1, &i64[3], path));
    TRY(dem_h5_attr(ctx, f, "contacts", DEM_H5_I64, 1, &i64[4], path));
    TRY(dem_h5_attr(ctx, f, "lost_mass_kg", DEM_H5_F64, 1, &ctx->lost_mass, path));
    TRY(dem_h5_attr(ctx, f, "lost_energy_J", DEM_H5_F64, 1, &ctx->lost_energy, path));
    const int64_t taken = ctx->taken;
    TRY(dem_h5_attr(ctx, f, "taken", DEM_H5_I64, 1, &taken, path));
    TRY(dem_h5_attr(ctx, f, "taken_mass_kg", DEM_H5_F64, 1, &ctx->taken_mass, path));
    TRY(dem_h5_attr(ctx, f, "dissipated_J", DEM_H5_F64, 1, &ctx->dissipated, path));
    TRY(dem_h5_attr(ctx, f, "work_contacts_J", DEM_H5_F64, 1, &ctx->work_contacts, path));
    TRY(dem_h5_attr(ctx, f, "work_parts_in_J", DEM_H5_F64, 1, &ctx->work_parts_in, path));
    TRY(dem_h5_attr(ctx, f, "elastic_parts_J", DEM_H5_F64, 1, &ctx->U_parts, path));
    TRY(dem_h5_attr(ctx, f, "elastic_initial_J", DEM_H5_F64, 1, &ctx->U0, path));
    TRY(dem_h5_attr(ctx, f, "dt_s", DEM_H5_F64, 1, &ctx->dt, path));
    TRY(dem_h5_attr(ctx, f, "rayleigh_dt_s", DEM_H5_F64, 1, &ctx->t_rayleigh, path));
    TRY(dem_h5_attr(ctx, f, "skin_m", DEM_H5_F64, 1, &ctx->skin, path));
    TRY(dem_h5_attr(ctx, f, "threads", DEM_H5_I32, 1, &nthr, path));
    TRY(dem_h5_attr(ctx, f, "seed", DEM_H5_U64, 1, &seed, path));
    TRY(dem_h5_attr(ctx, f, "n_particles", DEM_H5_U64, 1, &np, path));
    TRY(dem_h5_attr(ctx, f, "n_materials", DEM_H5_I32, 1, &nmat, path));

    /* the case's materials and pairs, to refuse a restart into another case */
    mat = malloc((size_t)(nmat ? nmat : 1) * MAT_COLS * sizeof *mat);
    pairs = malloc((size_t)(nmat ? nmat * nmat : 1) * PAIR_COLS * sizeof *pairs);
    names = calloc((size_t)(nmat ? nmat : 1), NAME_LEN);
    lawn = calloc((size_t)(nmat ? nmat * nmat : 1), LAW_LEN);
    lawp = malloc((size_t)(nmat ? nmat * nmat : 1) * DEM_LAW_MAX_PARAMS * sizeof *lawp);
    if (!mat || !pairs || !names || !lawn || !lawp) {
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        goto done;
    }
    for (int a = 0; a < nmat; a++) {
        const dem_material_rec *m = &ctx->mat[a];
        double *row = mat + a * MAT_COLS;
        row[0] = m->rho;
        row[1] = m->E;
        row[2] = m->G;
        row[3] = m->nu;
        snprintf(names + a * NAME_LEN, NAME_LEN, "%s", m->name);
        for (int b = 0; b < nmat; b++) {
            pair_row(dem_pair_of(ctx, a, b), pairs + (a * nmat + b) * PAIR_COLS);
            pair_law_row(dem_pair_of(ctx, a, b), lawn + (a * nmat + b) * LAW_LEN,
                         lawp + (a * nmat + b) * DEM_LAW_MAX_PARAMS);
        }
    }
    TRY(dem_h5_group(ctx, f, "materials", path, &g));
    {
        uint64_t d1[2] = {(uint64_t)nmat, MAT_COLS}, d2[3] = {(uint64_t)nmat, (uint64_t)nmat,
                                                               PAIR_COLS},
                 d3[2] = {(uint64_t)nmat, NAME_LEN};
        TRY(dem_h5_write_sum(ctx, g, "properties", DEM_H5_F64, 2, d1, mat, path));
        TRY(dem_h5_write_sum(ctx, g, "pairs", DEM_H5_F64, 3, d2, pairs, path));
        TRY(dem_h5_write_sum(ctx, g, "names", DEM_H5_U8, 2, d3, names, path));
        const uint64_t d4[3] = {(uint64_t)nmat, (uint64_t)nmat, LAW_LEN},
                       d5[3] = {(uint64_t)nmat, (uint64_t)nmat, DEM_LAW_MAX_PARAMS};
        TRY(dem_h5_write_sum(ctx, g, "pair_laws", DEM_H5_U8, 3, d4, lawn, path));
        TRY(dem_h5_write_sum(ctx, g, "pair_law_params", DEM_H5_F64, 3, d5, lawp, path));
    }
    dem_h5_group_close(g);
    g = -1;

    /* particles, store order */
    TRY(dem_h5_group(ctx, f, "particles", path, &g));
    {
        uint64_t d = s->n;
#define WRITE_D(fld) TRY(dem_h5_write_sum(ctx, g, #fld, DEM_H5_F64, 1, &d, s->fld, path));
        STORE_DOUBLES(WRITE_D)
#undef WRITE_D
        TRY(dem_h5_write_sum(ctx, g, "material", DEM_H5_I32, 1, &d, s->mat, path));
        TRY(dem_h5_write_sum(ctx, g, "id", DEM_H5_I64, 1, &d, s->id, path));
    }
    dem_h5_group_close(g);
    g = -1;

    /* neighbour list, verbatim */
    if (nl->pending)
        /* dem_ctx_step consumes the stash within the step that made it */
        return DEM_FAIL(ctx, DEM_E_INTERNAL, "%s: neighbour list has stashed history between "
                        "steps", path);
    TRY(dem_h5_group(ctx, f, "nlist", path, &g));
    {
        uint64_t nls = nl->n_listed, ne = nl->n_entries;
        uint64_t ns = nl->cap_start ? nls + 1 : 0;
        uint64_t ncell = 0;
        if (nl->cap_cells) ncell = (uint64_t)nl->nc[0] * (uint64_t)nl->nc[1] * (uint64_t)nl->nc[2] + 1;
        uint64_t nci = nl->cap_cellidx ? nls : 0;
        int32_t nc[3] = {nl->nc[0], nl->nc[1], nl->nc[2]};
        uint64_t dh[2] = {ne, DEM_HIST};
        TRY(dem_h5_attr(ctx, g, "n_listed", DEM_H5_U64, 1, &nls, path));
        TRY(dem_h5_attr(ctx, g, "n_entries", DEM_H5_U64, 1, &ne, path));
        TRY(dem_h5_attr(ctx, g, "lo_m", DEM_H5_F64, 3, nl->lo, path));
        TRY(dem_h5_attr(ctx, g, "cell_m", DEM_H5_F64, 1, &nl->cell, path));
        TRY(dem_h5_attr(ctx, g, "n_cells", DEM_H5_I32, 3, nc, path));
        TRY(dem_h5_write_sum(ctx, g, "start", DEM_H5_U64, 1, &ns, nl->start, path));
        TRY(dem_h5_write_sum(ctx, g, "j", DEM_H5_I32, 1, &ne, nl->j, path));
        TRY(dem_h5_write_sum(ctx, g, "history", DEM_H5_F64, 2, dh, nl->hist, path));
        TRY(dem_h5_write_sum(ctx, g, "touch", DEM_H5_U8, 1, &ne, nl->touch, path));
        TRY(dem_h5_write_sum(ctx, g, "cell_start", DEM_H5_U64, 1, &ncell, nl->cell_start, path));
        TRY(dem_h5_write_sum(ctx, g, "cell_idx", DEM_H5_U64, 1, &nci, nl->cell_idx, path));
    }
    dem_h5_group_close(g);
    g = -1;

    /* RNG stream */
    TRY(dem_h5_group(ctx, f, "rng", path, &g));
    {
        uint64_t n = gsl_rng_size(ctx->rng);
        TRY(dem_h5_attr_str(ctx, g, "type", gsl_rng_name(ctx->rng), path));
        TRY(dem_h5_write_sum(ctx, g, "state", DEM_H5_U8, 1, &n, gsl_rng_state(ctx->rng), path));
    }
    dem_h5_group_close(g);
    g = -1;

    /* opaque module states */
    TRY(pack(ctx, dem_parts_state_pack, &pb, &pn, "parts"));
    TRY(write_blob(ctx, f, "parts", pb, pn, path));
    TRY(pack(ctx, dem_inserts_state_pack, &ib, &in, "inserters"));
    TRY(write_blob(ctx, f, "inserts", ib, in, path));
    TRY(pack(ctx, dem_clumps_state_pack, &cb, &cn, "clumps"));
    TRY(write_blob(ctx, f, "clumps", cb, cn, path));
done:
    dem_h5_group_close(g);
    free(pb);
    free(ib);
    free(cb);
    free(mat);
    free(pairs);
    free(names);
    free(lawn);
    free(lawp);
    return rc;
}

int dem_io_restart_write(dem_ctx *ctx, const char *path)
{
    if (!path || !*path) return DEM_FAIL(ctx, DEM_E_INPUT, "restart: empty path");
    if (!ctx->initialised)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: restart written before dem_ctx_init", path);
    char *tmp = dem_io_path_with(path, ".tmp");
    if (!tmp) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    dem_h5quiet q;
    dem_h5_quiet_begin(&q);
    dem_hid f;
    int rc = dem_h5_create_sum(ctx, tmp, path, &f);
    if (!rc) {
        rc = write_file(ctx, f, path);
        int rc2 = dem_h5_close(ctx, f, path);
        if (!rc) rc = rc2;
        if (!rc) rc = dem_io_commit(ctx, tmp, path);
        else remove(tmp);
    }
    dem_h5_quiet_end(&q);
    free(tmp);
    return rc;
}

/* ---- reading ------------------------------------------------------------------------------ */

/* Everything read from the file before it is applied. */
typedef struct {
    double t, lost_mass, lost_energy, dissipated, dt, t_rayleigh, skin, taken_mass;
    double work_contacts, work_parts_in, U_parts, U0;
    int64_t step, next_id, rebuilds, lost, contacts, taken;
    uint64_t n, seed;
    int32_t nthreads;
    double *d[N_STORE_DOUBLES];
    int32_t *mat;
    int64_t *id;
    /* list */
    uint64_t n_listed, n_entries, n_start, n_cellstart, n_cellidx;
    double lo[3], cell;
    int32_t nc[3];
    uint64_t *start, *cell_start, *cell_idx;
    int32_t *j;
    double *hist;
    unsigned char *touch;
    unsigned char *rng;
    size_t rng_n;
    unsigned char *parts, *ins, *clumps;
    size_t parts_n, ins_n, clumps_n;
} rstate;

static void rstate_free(rstate *r)
{
    for (int k = 0; k < N_STORE_DOUBLES; k++) free(r->d[k]);
    free(r->mat);
    free(r->id);
    free(r->start);
    free(r->cell_start);
    free(r->cell_idx);
    free(r->j);
    free(r->hist);
    free(r->touch);
    free(r->rng);
    free(r->parts);
    free(r->ins);
    free(r->clumps);
}

static void *alloc_n(size_t n, size_t elem) { return malloc((n ? n : 1) * elem); }

static int open_group(dem_ctx *ctx, dem_hid f, const char *name, const char *path, dem_hid *g)
{
    return dem_h5_open_group(ctx, f, name, path, g);
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return x < y ? -1 : x > y;
}

/* Read a 1-D dataset of any length into a new buffer. */
static int read_any(dem_ctx *ctx, dem_hid g, const char *name, int type, size_t elem, void **out,
                    size_t *n, const char *path)
{
    int rank;
    uint64_t d[3];
    int rc = dem_h5_dims(ctx, g, name, &rank, d, path);
    if (rc) return rc;
    if (rank != 1)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: dataset %s has rank %d, want 1", path, name, rank);
    if (d[0] > ((uint64_t)1 << 40))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: dataset %s implausibly large (%llu)", path, name,
                        (unsigned long long)d[0]);
    void *b = alloc_n((size_t)d[0], elem);
    if (!b) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory reading %s", path, name);
    rc = dem_h5_read(ctx, g, name, type, (size_t)d[0], b, path);
    if (rc) {
        free(b);
        return rc;
    }
    *out = b;
    *n = (size_t)d[0];
    return DEM_OK;
}

/* Append "; what" (or "what") to a branch's list of changes, cut at its capacity. */
static void note_change(dem_ctx *ctx, const char *what, int first)
{
    char *c = ctx->restart_changes;
    const size_t used = strlen(c), cap = sizeof ctx->restart_changes, n = strlen(what);
    if (used + n + 3 >= cap) return;
    if (first && used) {
        memmove(c + n + 2, c, used + 1);
        memcpy(c, what, n);
        memcpy(c + n, "; ", 2);
    } else
        snprintf(c + used, cap - used, "%s%s", used ? "; " : "", what);
}

/* A value of `path` that differs from the case's: an error; in a branch, where `mode` lets it
 * change (1: listed; 2: derived from listed ones, or the mirror of a listed pair), accepted. */
static int differ(dem_ctx *ctx, const char *path, int mode, const char *fmt, ...)
{
    char what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (!ctx->restart_branch) return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %s", path, what);
    if (!mode)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: %s: a branch cannot change it (it keeps the "
                        "particles' masses and contact histories)", path, what);
    if (mode == 1) note_change(ctx, what, 0);
    return DEM_OK;
}

/* Version >= 3: each pair's contact law and its parameters as in the case. */
static int check_laws(dem_ctx *ctx, dem_hid g, const char *path)
{
    const size_t np = (size_t)ctx->nmat * (size_t)ctx->nmat;
    char *lawn = malloc((np ? np : 1) * LAW_LEN);
    double *lawp = malloc((np ? np : 1) * DEM_LAW_MAX_PARAMS * sizeof *lawp);
    int rc = DEM_OK;
    if (!lawn || !lawp) rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    if (!rc) rc = dem_h5_read(ctx, g, "pair_laws", DEM_H5_U8, np * LAW_LEN, lawn, path);
    if (!rc)
        rc = dem_h5_read(ctx, g, "pair_law_params", DEM_H5_F64, np * DEM_LAW_MAX_PARAMS, lawp, path);
    for (int a = 0; !rc && a < ctx->nmat; a++)
        for (int b = 0; !rc && b < ctx->nmat; b++) {
            char name[LAW_LEN];
            double par[DEM_LAW_MAX_PARAMS];
            const dem_pair_rec *pr = dem_pair_of(ctx, a, b);
            pair_law_row(pr, name, par);
            const size_t q = (size_t)a * (size_t)ctx->nmat + (size_t)b;
            char *fn = lawn + q * LAW_LEN;
            fn[LAW_LEN - 1] = '\0';
            if (strcmp(fn, name)) {
                rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: interaction '%s'-'%s': contact law '%s' in "
                              "the restart, '%s' in the case", path, ctx->mat[a].name,
                              ctx->mat[b].name, fn, name);
                break;
            }
            const int n = pr->law ? pr->law->n_params : 0;
            for (int k = 0; !rc && k < n; k++)
                if (lawp[q * DEM_LAW_MAX_PARAMS + k] != par[k])
                    rc = differ(ctx, path, a <= b ? 1 : 2, "interaction '%s'-'%s': %s.%s = %.17g "
                                "in the restart, %.17g in the case", ctx->mat[a].name,
                                ctx->mat[b].name,
                                name, pr->law->params[k].key, lawp[q * DEM_LAW_MAX_PARAMS + k],
                                par[k]);
        }
    free(lawn);
    free(lawp);
    return rc;
}

static int check_case(dem_ctx *ctx, dem_hid f, const char *path, int ver)
{
    int rc = DEM_OK;
    dem_hid g = -1;
    int32_t nmat;
    double *mat = NULL, *pairs = NULL;
    char *names = NULL;
    TRY(dem_h5_read_attr(ctx, f, "n_materials", DEM_H5_I32, 1, &nmat, path));
    if (nmat != ctx->nmat) {
        rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: restart has %d materials, the case %d", path,
                      (int)nmat, ctx->nmat);
        goto done;
    }
    size_t nm = (size_t)(nmat > 0 ? nmat : 1);
    mat = malloc(nm * MAT_COLS * sizeof *mat);
    pairs = malloc(nm * nm * PAIR_COLS * sizeof *pairs);
    names = malloc(nm * NAME_LEN);
    if (!mat || !pairs || !names) {
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        goto done;
    }
    TRY(open_group(ctx, f, "materials", path, &g));
    TRY(dem_h5_read(ctx, g, "properties", DEM_H5_F64, (size_t)nmat * MAT_COLS, mat, path));
    TRY(dem_h5_read(ctx, g, "pairs", DEM_H5_F64, (size_t)(nmat * nmat) * PAIR_COLS, pairs, path));
    TRY(dem_h5_read(ctx, g, "names", DEM_H5_U8, (size_t)nmat * NAME_LEN, names, path));
    static const char *const mcol[MAT_COLS] = {"density_kg_m3", "E_Pa", "G_Pa", "nu"};
    static const char *const pcol[PAIR_COLS] = {"E_star", "G_star",  "beta",    "mu_s",
                                                "mu_r",   "eta_r",   "rolling", "damping"};
    for (int a = 0; a < nmat; a++) {
        const dem_material_rec *m = &ctx->mat[a];
        names[a * NAME_LEN + NAME_LEN - 1] = '\0';
        if (strcmp(names + a * NAME_LEN, m->name)) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: material %d is '%s' in the restart, '%s' in "
                          "the case", path, a, names + a * NAME_LEN, m->name);
            goto done;
        }
        const double have[MAT_COLS] = {m->rho, m->E, m->G, m->nu};
        /* a branch keeps the particles' masses: the density must match */
        for (int k = 0; k < MAT_COLS; k++)
            if (mat[a * MAT_COLS + k] != have[k])
                TRY(differ(ctx, path, k > 0, "material '%s': %s = %.17g in the restart, %.17g in "
                           "the case", m->name, mcol[k], mat[a * MAT_COLS + k], have[k]));
    }
    for (int a = 0; a < nmat; a++)
        for (int b = 0; b < nmat; b++) {
            double row[PAIR_COLS];
            pair_row(dem_pair_of(ctx, a, b), row);
            const double *fr = pairs + (a * nmat + b) * PAIR_COLS;
            /* a branch keeps the contact history: the rolling model (its layout) must match */
            for (int k = 0; k < PAIR_COLS; k++)
                if (fr[k] != row[k])
                    TRY(differ(ctx, path, k == 6 ? 0 : k < 2 || a > b ? 2 : 1,
                               "interaction '%s'-'%s': %s = %.17g in the restart, %.17g in the "
                               "case", ctx->mat[a].name, ctx->mat[b].name, pcol[k], fr[k],
                               row[k]));
        }
    if (ver >= 3) rc = check_laws(ctx, g, path);
done:
    dem_h5_group_close(g);
    free(mat);
    free(pairs);
    free(names);
    return rc;
}

static int read_state(dem_ctx *ctx, dem_hid f, const char *path, rstate *r)
{
    int rc = DEM_OK;
    dem_hid g = -1;
    char fmt[64];
    int32_t ver;
    if (dem_h5_read_attr_str(ctx, f, "format", fmt, sizeof fmt, path) || strcmp(fmt, RESTART_FORMAT))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: not an elevsim DEM restart (@format = '%s')", path,
                        fmt);
    TRY(dem_h5_read_attr(ctx, f, "version", DEM_H5_I32, 1, &ver, path));
    if (ver < 1 || ver > RESTART_VERSION)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: restart version %d, this build reads 1..%d",
                        path, (int)ver, RESTART_VERSION);
    TRY(check_case(ctx, f, path, ver));
    TRY(dem_h5_read_attr(ctx, f, "time_s", DEM_H5_F64, 1, &r->t, path));
    TRY(dem_h5_read_attr(ctx, f, "step", DEM_H5_I64, 1, &r->step, path));
    TRY(dem_h5_read_attr(ctx, f, "next_id", DEM_H5_I64, 1, &r->next_id, path));
    TRY(dem_h5_read_attr(ctx, f, "rebuilds", DEM_H5_I64, 1, &r->rebuilds, path));
    TRY(dem_h5_read_attr(ctx, f, "lost", DEM_H5_I64, 1, &r->lost, path));
    TRY(dem_h5_read_attr(ctx, f, "contacts", DEM_H5_I64, 1, &r->contacts, path));
    TRY(dem_h5_read_attr(ctx, f, "lost_mass_kg", DEM_H5_F64, 1, &r->lost_mass, path));
    TRY(dem_h5_read_attr(ctx, f, "lost_energy_J", DEM_H5_F64, 1, &r->lost_energy, path));
    r->taken = 0, r->taken_mass = 0; /* version 4: particles taken out (dem_particle_remove) */
    if (ver >= 4) {
        TRY(dem_h5_read_attr(ctx, f, "taken", DEM_H5_I64, 1, &r->taken, path));
        TRY(dem_h5_read_attr(ctx, f, "taken_mass_kg", DEM_H5_F64, 1, &r->taken_mass, path));
    }
    TRY(dem_h5_read_attr(ctx, f, "dissipated_J", DEM_H5_F64, 1, &r->dissipated, path));
    TRY(dem_h5_read_attr(ctx, f, "work_contacts_J", DEM_H5_F64, 1, &r->work_contacts, path));
    TRY(dem_h5_read_attr(ctx, f, "work_parts_in_J", DEM_H5_F64, 1, &r->work_parts_in, path));
    TRY(dem_h5_read_attr(ctx, f, "elastic_parts_J", DEM_H5_F64, 1, &r->U_parts, path));
    TRY(dem_h5_read_attr(ctx, f, "elastic_initial_J", DEM_H5_F64, 1, &r->U0, path));
    TRY(dem_h5_read_attr(ctx, f, "dt_s", DEM_H5_F64, 1, &r->dt, path));
    TRY(dem_h5_read_attr(ctx, f, "rayleigh_dt_s", DEM_H5_F64, 1, &r->t_rayleigh, path));
    TRY(dem_h5_read_attr(ctx, f, "skin_m", DEM_H5_F64, 1, &r->skin, path));
    TRY(dem_h5_read_attr(ctx, f, "threads", DEM_H5_I32, 1, &r->nthreads, path));
    TRY(dem_h5_read_attr(ctx, f, "seed", DEM_H5_U64, 1, &r->seed, path));
    TRY(dem_h5_read_attr(ctx, f, "n_particles", DEM_H5_U64, 1, &r->n, path));
    if (!(r->dt > 0) || !isfinite(r->dt) || !(r->skin >= 0) || !isfinite(r->t) ||
        r->next_id < 1 || r->step < 0 || r->n > ((uint64_t)1 << 40))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: implausible header (dt_s %g, skin_m %g, time_s %g, "
                        "next_id %lld, step %lld, n_particles %llu)", path, r->dt, r->skin, r->t,
                        (long long)r->next_id, (long long)r->step, (unsigned long long)r->n);
    if (ctx->next_id > r->next_id)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: the case already holds ids up to %lld, the "
                        "restart only up to %lld: not the same case", path,
                        (long long)ctx->next_id - 1, (long long)r->next_id - 1);
    const size_t n = (size_t)r->n;

    /* particles */
    TRY(open_group(ctx, f, "particles", path, &g));
    {
        int k = 0;
#define READ_D(fld)                                                                               \
    r->d[k] = alloc_n(n, sizeof(double));                                                         \
    if (!r->d[k]) {                                                                               \
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);                               \
        goto done;                                                                                \
    }                                                                                             \
    TRY(dem_h5_read(ctx, g, #fld, DEM_H5_F64, n, r->d[k], path));                                 \
    k++;
        STORE_DOUBLES(READ_D)
#undef READ_D
    }
    r->mat = alloc_n(n, sizeof *r->mat);
    r->id = alloc_n(n, sizeof *r->id);
    if (!r->mat || !r->id) {
        rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        goto done;
    }
    TRY(dem_h5_read(ctx, g, "material", DEM_H5_I32, n, r->mat, path));
    TRY(dem_h5_read(ctx, g, "id", DEM_H5_I64, n, r->id, path));
    dem_h5_group_close(g);
    g = -1;
    for (size_t i = 0; i < n; i++) {
        if (r->mat[i] < 0 || r->mat[i] >= ctx->nmat) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: particle %lld (row %zu) has material %d of %d",
                          path, (long long)r->id[i], i, (int)r->mat[i], ctx->nmat);
            goto done;
        }
        if (r->id[i] < 1 || r->id[i] >= r->next_id) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: row %zu has id %lld outside [1, next_id = %lld)",
                          path, i, (long long)r->id[i], (long long)r->next_id);
            goto done;
        }
    }

    {
        int64_t *ids = alloc_n(n, sizeof *ids);
        if (!ids) {
            rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
            goto done;
        }
        if (n) memcpy(ids, r->id, n * sizeof *ids);
        qsort(ids, n, sizeof *ids, cmp_i64);
        for (size_t i = 1; i < n; i++)
            if (ids[i] == ids[i - 1]) {
                rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: id %lld appears twice", path,
                              (long long)ids[i]);
                break;
            }
        free(ids);
        if (rc) goto done;
    }

    /* neighbour list */
    TRY(open_group(ctx, f, "nlist", path, &g));
    TRY(dem_h5_read_attr(ctx, g, "n_listed", DEM_H5_U64, 1, &r->n_listed, path));
    TRY(dem_h5_read_attr(ctx, g, "n_entries", DEM_H5_U64, 1, &r->n_entries, path));
    TRY(dem_h5_read_attr(ctx, g, "lo_m", DEM_H5_F64, 3, r->lo, path));
    TRY(dem_h5_read_attr(ctx, g, "cell_m", DEM_H5_F64, 1, &r->cell, path));
    TRY(dem_h5_read_attr(ctx, g, "n_cells", DEM_H5_I32, 3, r->nc, path));
    if (r->n_listed > n || r->n_entries > ((uint64_t)1 << 40)) {
        rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: neighbour list covers %llu of %zu particles with "
                      "%llu entries", path, (unsigned long long)r->n_listed, n,
                      (unsigned long long)r->n_entries);
        goto done;
    }
    {
        size_t cnt;
        const size_t ne = (size_t)r->n_entries;
        TRY(read_any(ctx, g, "start", DEM_H5_U64, sizeof(uint64_t), (void **)&r->start, &cnt,
                     path));
        r->n_start = cnt;
        if ((r->n_listed && cnt != r->n_listed + 1) || cnt > r->n_listed + 1) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: /nlist/start has %zu entries for %llu particles",
                          path, cnt, (unsigned long long)r->n_listed);
            goto done;
        }
        for (size_t i = 0; i + 1 < cnt; i++)
            if (r->start[i] > r->start[i + 1]) {
                rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: /nlist/start decreases at %zu", path, i);
                goto done;
            }
        if (cnt && (r->start[0] != 0 || r->start[cnt - 1] != ne)) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: /nlist/start spans [%llu, %llu], want [0, %zu]",
                          path, (unsigned long long)r->start[0],
                          (unsigned long long)r->start[cnt - 1], ne);
            goto done;
        }
        r->j = alloc_n(ne, sizeof *r->j);
        r->hist = alloc_n(ne * DEM_HIST, sizeof *r->hist);
        r->touch = alloc_n(ne, 1);
        if (!r->j || !r->hist || !r->touch) {
            rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
            goto done;
        }
        TRY(dem_h5_read(ctx, g, "j", DEM_H5_I32, ne, r->j, path));
        TRY(dem_h5_read(ctx, g, "history", DEM_H5_F64, ne * DEM_HIST, r->hist, path));
        TRY(dem_h5_read(ctx, g, "touch", DEM_H5_U8, ne, r->touch, path));
        for (size_t i = 0; i + 1 < cnt; i++)
            for (size_t e = (size_t)r->start[i]; e < (size_t)r->start[i + 1]; e++)
                if (r->j[e] <= (int64_t)i || (uint64_t)r->j[e] >= r->n_listed) {
                    rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: /nlist/j[%zu] = %d out of range (%zu, "
                                  "%llu)", path, e, (int)r->j[e], i,
                                  (unsigned long long)r->n_listed);
                    goto done;
                }
        TRY(read_any(ctx, g, "cell_start", DEM_H5_U64, sizeof(uint64_t),
                     (void **)&r->cell_start, &cnt, path));
        r->n_cellstart = cnt;
        TRY(read_any(ctx, g, "cell_idx", DEM_H5_U64, sizeof(uint64_t), (void **)&r->cell_idx,
                     &cnt, path));
        r->n_cellidx = cnt;
        if (r->n_cellidx > n) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: /nlist/cell_idx has %zu entries for %zu "
                          "particles", path, cnt, n);
            goto done;
        }
    }
    dem_h5_group_close(g);
    g = -1;

    /* RNG */
    TRY(open_group(ctx, f, "rng", path, &g));
    {
        char name[64];
        TRY(dem_h5_read_attr_str(ctx, g, "type", name, sizeof name, path));
        if (strcmp(name, gsl_rng_name(ctx->rng))) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: RNG type '%s' in the restart, '%s' in the case",
                          path, name, gsl_rng_name(ctx->rng));
            goto done;
        }
        TRY(read_any(ctx, g, "state", DEM_H5_U8, 1, (void **)&r->rng, &r->rng_n, path));
        if (r->rng_n != gsl_rng_size(ctx->rng)) {
            rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: RNG state of %zu bytes, '%s' has %zu", path,
                          r->rng_n, name, gsl_rng_size(ctx->rng));
            goto done;
        }
    }
    dem_h5_group_close(g);
    g = -1;

    TRY(open_group(ctx, f, "parts", path, &g));
    TRY(read_any(ctx, g, "state", DEM_H5_U8, 1, (void **)&r->parts, &r->parts_n, path));
    dem_h5_group_close(g);
    g = -1;
    TRY(open_group(ctx, f, "inserts", path, &g));
    TRY(read_any(ctx, g, "state", DEM_H5_U8, 1, (void **)&r->ins, &r->ins_n, path));
    if (ver >= 2) {
        dem_h5_group_close(g);
        g = -1;
        TRY(open_group(ctx, f, "clumps", path, &g));
        TRY(read_any(ctx, g, "state", DEM_H5_U8, 1, (void **)&r->clumps, &r->clumps_n, path));
    }
done:
    dem_h5_group_close(g);
    return rc;
}

/* Grow *p to hold need elements when its capacity *cap is smaller (never shrinks). */
static int grow_to(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap && *p) return DEM_OK;
    if (need < 1) need = 1;
    void *q = realloc(*p, need * elem);
    if (!q) return DEM_E_NOMEM;
    *p = q;
    *cap = need;
    return DEM_OK;
}

/* Copy the checked state into the ctx. */
static int apply(dem_ctx *ctx, rstate *r, const char *path)
{
    dem_store *s = &ctx->p;
    dem_nlist *nl = &ctx->nl;
    const size_t n = (size_t)r->n, ne = (size_t)r->n_entries;
    const size_t ncs = (size_t)r->n_cellstart, nci = (size_t)r->n_cellidx;
    /* memory first: a failure here leaves the old state in place */
    if (dem_store_reserve(ctx, n)) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    /* id -> index map, sized as store.c's ensure_id_map would (power of two >= 256) */
    size_t idc = ctx->id_cap ? ctx->id_cap : 256;
    while (idc <= (size_t)r->next_id) idc *= 2;
    if (idc != ctx->id_cap) {
        int64_t *m = realloc(ctx->idx_of_id, idc * sizeof *m);
        if (!m) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        ctx->idx_of_id = m;
        ctx->id_cap = idc;
    }
    if (ne > nl->cap_entries || !nl->j) {
        /* neighbour.c grows j, hist and touch together under one capacity */
        size_t c = ne ? ne : 1;
        int32_t *j = realloc(nl->j, c * sizeof *j);
        if (j) nl->j = j;
        double *h = j ? realloc(nl->hist, c * DEM_HIST * sizeof *h) : NULL;
        if (h) nl->hist = h;
        unsigned char *t = h ? realloc(nl->touch, c) : NULL;
        if (!t) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        nl->touch = t;
        nl->cap_entries = c;
    }
    if (grow_to((void **)&nl->start, &nl->cap_start, (size_t)r->n_listed + 1, sizeof(size_t)) ||
        grow_to((void **)&nl->cell_start, &nl->cap_cells, ncs, sizeof(size_t)) ||
        grow_to((void **)&nl->cell_idx, &nl->cap_cellidx, nci, sizeof(size_t)))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);

    for (size_t k = 0; k < ctx->id_cap; k++) ctx->idx_of_id[k] = -1;
    for (size_t i = 0; i < n; i++) ctx->idx_of_id[r->id[i]] = (int64_t)i;
    s->n = n;
    {
        int k = 0;
#define PUT_D(fld)                                                                                \
    if (n) memcpy(s->fld, r->d[k], n * sizeof(double));                                           \
    k++;
        STORE_DOUBLES(PUT_D)
#undef PUT_D
    }
    for (size_t i = 0; i < n; i++) {
        s->mat[i] = r->mat[i];
        s->id[i] = r->id[i];
        s->clump[i] = -1; /* members are marked from the clump bodies below */
    }
    nl->n_listed = (size_t)r->n_listed;
    nl->n_entries = ne;
    nl->start[0] = 0;
    for (size_t i = 0; i < r->n_start; i++) nl->start[i] = (size_t)r->start[i];
    if (ne) {
        memcpy(nl->j, r->j, ne * sizeof *nl->j);
        memcpy(nl->hist, r->hist, ne * DEM_HIST * sizeof *nl->hist);
        memcpy(nl->touch, r->touch, ne);
    }
    for (size_t k = 0; k < ncs; k++) nl->cell_start[k] = (size_t)r->cell_start[k];
    for (size_t k = 0; k < nci; k++) nl->cell_idx[k] = (size_t)r->cell_idx[k];
    memcpy(nl->lo, r->lo, sizeof nl->lo);
    nl->cell = r->cell;
    for (int a = 0; a < 3; a++) nl->nc[a] = r->nc[a];
    free(nl->pending);
    nl->pending = NULL;
    nl->npending = 0;

    ctx->t = r->t;
    ctx->step = r->step;
    ctx->next_id = r->next_id;
    ctx->rebuilds = (long)r->rebuilds;
    ctx->lost = (long)r->lost;
    ctx->contacts = (long)r->contacts;
    ctx->lost_mass = r->lost_mass;
    ctx->lost_energy = r->lost_energy;
    ctx->taken = (long)r->taken;
    ctx->taken_mass = r->taken_mass;
    ctx->dissipated = r->dissipated;
    ctx->work_contacts = r->work_contacts;
    ctx->work_parts_in = r->work_parts_in;
    ctx->U_parts = r->U_parts;
    ctx->U0 = r->U0;
    /* a branch steps with the case's dt (its stiffness may differ), once dem_ctx_init set one */
    if (ctx->restart_branch && ctx->dt > 0 && ctx->dt != r->dt) {
        char what[96];
        snprintf(what, sizeof what, "dt_s = %.6g in the restart, %.6g in the case", r->dt, ctx->dt);
        note_change(ctx, what, 1);
    } else {
        ctx->dt = r->dt;
        ctx->t_rayleigh = r->t_rayleigh;
    }
    ctx->skin = r->skin;
    ctx->seed = (unsigned long)r->seed;
    memcpy(gsl_rng_state(ctx->rng), r->rng, r->rng_n);

    int rc;
    /* unpack (after init) rebuilds the part candidate list at once and attaches the saved
     * histories, keeping the neighbour list as read: a forced list rebuild would re-sort the
     * store a step earlier than the uninterrupted run does (part_state.c) */
    if ((rc = dem_parts_state_unpack(ctx, r->parts, r->parts_n))) return rc;
    if ((rc = dem_inserts_state_unpack(ctx, r->ins, r->ins_n)))
        return rc;
    if ((rc = dem_clumps_state_unpack(ctx, r->clumps, r->clumps_n))) return rc;
    return DEM_OK;
}

int dem_io_restart_read(dem_ctx *ctx, const char *path)
{
    if (!path || !*path) return DEM_FAIL(ctx, DEM_E_INPUT, "restart: empty path");
    ctx->restart_changes[0] = '\0';
    int rc;
    if (!ctx->initialised && (rc = dem_ctx_init(ctx))) return rc;
    dem_h5quiet q;
    dem_h5_quiet_begin(&q);
    dem_hid f;
    rstate r;
    memset(&r, 0, sizeof r);
    rc = dem_h5_open_read(ctx, path, &f);
    if (!rc) {
        rc = read_state(ctx, f, path, &r);
        dem_h5_close_quiet(f);
    }
    dem_h5_quiet_end(&q);
    if (!rc) rc = apply(ctx, &r, path);
    rstate_free(&r);
    return rc;
}

int dem_io_restart_set_branch(dem_ctx *ctx, int on)
{
    if (on != 0 && on != 1)
        return DEM_FAIL(ctx, DEM_E_INPUT, "restart branch: %d, expected 0 or 1", on);
    ctx->restart_branch = on;
    return DEM_OK;
}

const char *dem_io_restart_changes(const dem_ctx *ctx) { return ctx->restart_changes; }
