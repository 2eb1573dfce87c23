/* Contact and lost-particle diagnostics (dem/diag.h). The state lives with the parts (struct
 * dem_parts, part_impl.h): the sphere-part figures are gathered in dem_parts_forces' serial
 * pass (part_contact.c); the lost-particle watch and the sphere-sphere scan are here. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "contact/hertz_mindlin.h"
#include "part/part_impl.h"

void dem_diag_free(dem_diag_state *d)
{
    free(d->last_part);
    free(d->last_t);
    free(d->w_id);
    free(d->w_xv);
    free(d->loss);
    free(d->part_U);
    memset(d, 0, sizeof *d);
}

static void record_clear(dem_diag_state *d)
{
    d->nloss = 0;
    d->nw = 0;
    memset(&d->c, 0, sizeof d->c);
    d->c.part = -1;
    d->c.part_id = d->c.pair_id[0] = d->c.pair_id[1] = -1;
    d->c.behind_first_id = -1;
    d->c.behind_first_part = -1;
    d->c.behind_first_t_s = NAN;
}

/* Size the last-touch table for every id the ctx has handed out. */
static int size_last(dem_ctx *ctx, dem_diag_state *d)
{
    const size_t need = ctx->id_cap > (size_t)ctx->next_id ? ctx->id_cap : (size_t)ctx->next_id;
    if (need <= d->cap_last && d->last_part) return DEM_OK;
    const size_t nc = need > 2 * d->cap_last ? need : 2 * d->cap_last;
    int32_t *p = realloc(d->last_part, (nc ? nc : 1) * sizeof *p);
    if (!p) return DEM_E_NOMEM;
    d->last_part = p;
    double *t = realloc(d->last_t, (nc ? nc : 1) * sizeof *t);
    if (!t) return DEM_E_NOMEM;
    d->last_t = t;
    for (size_t k = d->cap_last; k < nc; k++) p[k] = -1, t[k] = NAN;
    d->cap_last = nc;
    return DEM_OK;
}

int dem_diag_enable(dem_ctx *ctx, int on)
{
    struct dem_parts *P = dem_parts_get(ctx);
    if (!P) return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics");
    dem_diag_state *d = &P->diag;
    d->on = on != 0;
    if (!d->on) return DEM_OK;
    record_clear(d);
    d->lost_seen = ctx->lost;
    if (size_last(ctx, d)) return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics: last-touch table");
    if (d->cap_part_U < P->n) {
        double *u = realloc(d->part_U, (size_t)P->n * sizeof *u);
        if (!u) return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics: part energies");
        d->part_U = u;
        d->cap_part_U = P->n;
    }
    /* no table without parts (memset of NULL is undefined even for 0 bytes) */
    if (P->n > 0) memset(d->part_U, 0, (size_t)P->n * sizeof *d->part_U);
    return DEM_OK;
}

int dem_diag_reset(dem_ctx *ctx)
{
    if (!ctx->parts) return DEM_OK;
    record_clear(&ctx->parts->diag);
    ctx->parts->diag.lost_seen = ctx->lost;
    return DEM_OK;
}

int dem_diag_before_step(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    if (!P || !P->diag.on) return DEM_OK;
    dem_diag_state *d = &P->diag;
    d->nw = 0;
    if (!ctx->have_domain) return DEM_OK;
    const dem_store *s = &ctx->p;
    const double dt = ctx->dt > 0 ? ctx->dt : 0;
    for (size_t i = 0; i < s->n; i++) {
        const double x[3] = {s->x[i], s->y[i], s->z[i]}, v[3] = {s->vx[i], s->vy[i], s->vz[i]};
        /* reach of the coming step: the drift is v dt after a half kick, so allow 3 |v| dt and
         * a 5 mm band (a squeezed sphere can gain much speed in the half kick) */
        const double reach = 3 * dt * sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.005;
        int near = 0;
        for (int k = 0; k < 3; k++)
            near |= x[k] - reach < ctx->dom_lo[k] || x[k] + reach > ctx->dom_hi[k];
        if (!near) continue;
        if (dem_parts_grow((void **)&d->w_id, &d->cap_w, d->nw + 1, sizeof *d->w_id) ||
            dem_parts_grow((void **)&d->w_xv, &d->cap_wxv, 6 * (d->nw + 1), sizeof *d->w_xv))
            return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics: watch list");
        d->w_id[d->nw] = s->id[i];
        memcpy(d->w_xv + 6 * d->nw, x, sizeof x);
        memcpy(d->w_xv + 6 * d->nw + 3, v, sizeof v);
        d->nw++;
    }
    return DEM_OK;
}

static int add_loss(dem_ctx *ctx, dem_diag_state *d, const dem_diag_loss *l)
{
    if (dem_parts_grow((void **)&d->loss, &d->cap_loss, d->nloss + 1, sizeof *d->loss))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics: loss list");
    d->loss[d->nloss++] = *l;
    return DEM_OK;
}

int dem_diag_after_step(dem_ctx *ctx)
{
    struct dem_parts *P = ctx->parts;
    if (!P || !P->diag.on) return DEM_OK;
    dem_diag_state *d = &P->diag;
    if (ctx->lost > d->lost_seen) {
        long found = 0;
        for (size_t w = 0; w < d->nw; w++) {
            const int64_t id = d->w_id[w];
            if (id >= 0 && (size_t)id < ctx->id_cap && ctx->idx_of_id[id] >= 0) continue;
            dem_diag_loss l = {.id = id, .t_s = ctx->t, .last_part = -1, .last_part_t_s = NAN};
            memcpy(l.pos_m, d->w_xv + 6 * w, sizeof l.pos_m);
            memcpy(l.vel_m_s, d->w_xv + 6 * w + 3, sizeof l.vel_m_s);
            if (id >= 0 && (size_t)id < d->cap_last) {
                l.last_part = d->last_part[id];
                l.last_part_t_s = d->last_t[id];
            }
            if (add_loss(ctx, d, &l)) return DEM_E_NOMEM;
            found++;
        }
        for (; found < ctx->lost - d->lost_seen; found++) { /* left faster than the estimate */
            dem_diag_loss l = {.id = -1, .t_s = ctx->t, .last_part = -1, .last_part_t_s = NAN};
            for (int k = 0; k < 3; k++) l.pos_m[k] = l.vel_m_s[k] = NAN;
            if (add_loss(ctx, d, &l)) return DEM_E_NOMEM;
        }
        d->lost_seen = ctx->lost;
    }
    /* the deepest sphere-sphere overlap, over the pairs in contact at this evaluation */
    const dem_store *s = &ctx->p;
    const dem_nlist *nl = &ctx->nl;
    double best = d->c.pair_overlap_R, Upair = 0;
    size_t bi = 0, bj = 0;
    int hit = 0;
    for (size_t i = 0; i < nl->n_listed && i < s->n; i++)
        for (size_t e = nl->start[i]; e < nl->start[i + 1]; e++) {
            if (!nl->touch[e]) continue;
            const size_t j = (size_t)nl->j[e];
            const double dx = s->x[j] - s->x[i], dy = s->y[j] - s->y[i], dz = s->z[j] - s->z[i];
            const double ov = s->r[i] + s->r[j] - sqrt(dx * dx + dy * dy + dz * dz);
            const double rm = s->r[i] < s->r[j] ? s->r[i] : s->r[j];
            if (ov > best * rm) best = ov / rm, bi = i, bj = j, hit = 1;
            if (ov > 0) {
                dem_hm_coef c;
                dem_hm_coef_of(&ctx->pair[s->mat[i] * DEM_MAX_MATERIALS + s->mat[j]], &c);
                Upair += dem_hm_elastic_energy(&c, s->r[i] * s->r[j] / (s->r[i] + s->r[j]), ov,
                                               nl->hist + e * DEM_HIST);
            }
        }
    d->c.pair_elastic_J = Upair;
    d->c.part_elastic_J = ctx->U_parts;
    d->c.part_elastic_max_J = 0;
    d->c.part_elastic_max_part = -1;
    for (int k = 0; k < P->n && k < d->cap_part_U; k++)
        if (d->part_U[k] > d->c.part_elastic_max_J)
            d->c.part_elastic_max_J = d->part_U[k], d->c.part_elastic_max_part = k;
    if (hit) {
        d->c.pair_overlap_R = best;
        d->c.pair_t_s = ctx->t;
        d->c.pair_id[0] = s->id[bi];
        d->c.pair_id[1] = s->id[bj];
        d->c.pair_pos_m[0] = 0.5 * (s->x[bi] + s->x[bj]);
        d->c.pair_pos_m[1] = 0.5 * (s->y[bi] + s->y[bj]);
        d->c.pair_pos_m[2] = 0.5 * (s->z[bi] + s->z[bj]);
    }
    /* ids handed out by inserters since: the last-touch table follows */
    if (size_last(ctx, d)) return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics: last-touch table");
    return DEM_OK;
}

int dem_diag_get_contacts(const dem_ctx *ctx, dem_diag_contacts *out)
{
    if (!ctx->parts) {
        memset(out, 0, sizeof *out);
        out->part = out->behind_first_part = -1;
        out->part_id = out->pair_id[0] = out->pair_id[1] = out->behind_first_id = -1;
        out->behind_first_t_s = NAN;
        return DEM_OK;
    }
    *out = ctx->parts->diag.c;
    return DEM_OK;
}

int dem_diag_get_losses(const dem_ctx *ctx, const dem_diag_loss **list, size_t *n)
{
    *list = ctx->parts ? ctx->parts->diag.loss : NULL;
    *n = ctx->parts ? ctx->parts->diag.nloss : 0;
    return DEM_OK;
}

/* Packed record: magic, lost_seen, the contacts struct, nloss losses, cap_last entries of the
 * last-touch table (part, time). Native byte order: a checkpoint is read by the build that
 * wrote it (the layout is checked, not converted). */
enum { DIAG_MAGIC = 0x64696167 }; /* "diag" */

typedef struct {
    uint32_t magic, size_contacts, size_loss, pad;
    int64_t lost_seen;
    uint64_t nloss, cap_last;
} diag_head;

int dem_diag_pack(const dem_ctx *ctx, void **buf, size_t *n)
{
    const dem_diag_state *d = ctx->parts && ctx->parts->diag.on ? &ctx->parts->diag : NULL;
    diag_head h = {DIAG_MAGIC, sizeof(dem_diag_contacts), sizeof(dem_diag_loss), 0,
                   d ? d->lost_seen : 0, d ? d->nloss : 0, d ? d->cap_last : 0};
    const size_t len = sizeof h + sizeof(dem_diag_contacts) + h.nloss * sizeof(dem_diag_loss) +
                       h.cap_last * (sizeof(int32_t) + sizeof(double));
    unsigned char *b = calloc(1, len);
    if (!b) return DEM_FAIL((dem_ctx *)ctx, DEM_E_NOMEM, "diagnostics: pack");
    unsigned char *p = b;
    memcpy(p, &h, sizeof h), p += sizeof h;
    if (d) {
        memcpy(p, &d->c, sizeof d->c);
        p += sizeof d->c;
        if (h.nloss) memcpy(p, d->loss, h.nloss * sizeof *d->loss), p += h.nloss * sizeof *d->loss;
        if (h.cap_last) {
            memcpy(p, d->last_part, h.cap_last * sizeof(int32_t)), p += h.cap_last * sizeof(int32_t);
            memcpy(p, d->last_t, h.cap_last * sizeof(double));
        }
    }
    *buf = b, *n = len;
    return DEM_OK;
}

int dem_diag_unpack(dem_ctx *ctx, const void *buf, size_t n)
{
    diag_head h;
    if (n < sizeof h) return DEM_FAIL(ctx, DEM_E_INPUT, "diagnostics record: %zu bytes", n);
    memcpy(&h, buf, sizeof h);
    const size_t want = sizeof h + sizeof(dem_diag_contacts) + h.nloss * sizeof(dem_diag_loss) +
                        h.cap_last * (sizeof(int32_t) + sizeof(double));
    if (h.magic != DIAG_MAGIC || h.size_contacts != sizeof(dem_diag_contacts) ||
        h.size_loss != sizeof(dem_diag_loss) || h.nloss > n || h.cap_last > n || want != n)
        return DEM_FAIL(ctx, DEM_E_INPUT, "diagnostics record: not one of this build "
                        "(%zu bytes, %llu losses, table of %llu)", n,
                        (unsigned long long)h.nloss, (unsigned long long)h.cap_last);
    if (!ctx->parts || !ctx->parts->diag.on) return DEM_OK; /* nothing to restore into */
    dem_diag_state *d = &ctx->parts->diag;
    const unsigned char *p = (const unsigned char *)buf + sizeof h;
    memcpy(&d->c, p, sizeof d->c), p += sizeof d->c;
    d->nloss = 0;
    if (h.nloss && dem_parts_grow((void **)&d->loss, &d->cap_loss, h.nloss, sizeof *d->loss))
        return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics: loss list");
    if (h.nloss) memcpy(d->loss, p, h.nloss * sizeof *d->loss), p += h.nloss * sizeof *d->loss;
    d->nloss = h.nloss;
    d->lost_seen = h.lost_seen;
    if (size_last(ctx, d)) return DEM_FAIL(ctx, DEM_E_NOMEM, "diagnostics: last-touch table");
    const size_t m = h.cap_last < d->cap_last ? h.cap_last : d->cap_last;
    memcpy(d->last_part, p, m * sizeof(int32_t));
    memcpy(d->last_t, p + h.cap_last * sizeof(int32_t), m * sizeof(double));
    d->nw = 0;
    return DEM_OK;
}
