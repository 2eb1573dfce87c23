/* Table 8.1 of the book as a data file (mdl/table81.h). */
#include <mdl/table81.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <mdl/cfg.h>
#include <mdl/data.h>

/* The regime names of the file's `regime:` key, indexed by MDL_REGIME_*. */
static const char *const regime_names[] = {NULL, "gravity", "mixed", "centrifugal"};

static int read_regime(mdl_ctx *ctx, mdl_node *e, int *out)
{
    const char *name = NULL;
    char wb[512];
    int rc = mdl_node_get_string(ctx, e, "regime", NULL, &name);
    if (rc) return rc;
    for (int k = MDL_REGIME_GRAVITY; k <= MDL_REGIME_CENTRIFUGAL; k++)
        if (!strcmp(name, regime_names[k])) return *out = k, MDL_OK;
    return MDL_FAIL(ctx, MDL_E_INPUT, "%s: regime '%s': one of gravity, mixed, centrifugal",
                    mdl_node_where(mdl_node_child(e, "regime"), wb, sizeof wb), name);
}

static int read_row(mdl_ctx *ctx, mdl_node *e, const mdl_table81_row *prev, mdl_table81_row *r)
{
    char wb[512];
    int rc = mdl_node_get_double(ctx, e, "frequency_Hz", MDL_REQUIRED, 1, 1e3, &r->frequency_Hz);
    if (!rc) rc = mdl_node_get_double(ctx, e, "drum_speed_rpm", MDL_REQUIRED, 0, 1e4,
                                      &r->drum_speed_rpm);
    if (!rc) rc = mdl_node_get_double(ctx, e, "belt_speed_m_s", MDL_REQUIRED, 0, 100,
                                      &r->belt_speed_m_s);
    if (!rc) rc = read_regime(ctx, e, &r->regime);
    if (!rc) rc = mdl_node_check_known(ctx, e, "rows");
    if (!rc && prev && !(r->belt_speed_m_s > prev->belt_speed_m_s))
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s: belt_speed_m_s %g: the rows go by rising speed",
                      mdl_node_where(e, wb, sizeof wb), r->belt_speed_m_s);
    return rc;
}

/* check_speeds_m_s: [v, ...], each a row's belt speed */
static int read_check(mdl_ctx *ctx, mdl_node *cs, mdl_table81 *t)
{
    char wb[512];
    if (!cs) return MDL_OK;
    if (mdl_node_get_kind(cs) != MDL_NODE_SEQ || mdl_node_len(cs) > MDL_TABLE81_MAX_ROWS)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: check_speeds_m_s: a list of belt speeds wanted",
                        mdl_node_where(cs, wb, sizeof wb));
    for (size_t i = 0; i < mdl_node_len(cs); i++) {
        mdl_node *e = mdl_node_at(cs, i, NULL);
        double v;
        int rc = mdl_node_as_double(ctx, e, "check_speeds_m_s", &v);
        if (rc) return rc;
        const int r = mdl_table81_find_speed(t, v, 0.005);
        if (r < 0)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s: check_speeds_m_s: %g m/s is not a belt speed "
                            "of the table's rows", mdl_node_where(e, wb, sizeof wb), v);
        t->check_row[t->n_check++] = r;
    }
    return MDL_OK;
}

int mdl_table81_load(mdl_ctx *ctx, const char *path, mdl_table81 *out)
{
    char def[4096], wb[512];
    if (!path) {
        snprintf(def, sizeof def, "%s/table-8.1.yaml", mdl_data_dir());
        path = def;
    }
    mdl_cfg *cfg = NULL;
    int rc = mdl_cfg_open(ctx, path, &cfg);
    if (rc) return rc;
    mdl_node *root = mdl_cfg_root(cfg), *rows = mdl_node_child(root, "rows");
    const char *tag = NULL;
    memset(out, 0, sizeof *out);
    rc = mdl_node_get_string(ctx, root, "table", NULL, &tag);
    if (!rc && strcmp(tag, "8.1"))
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s: table '%s': this reader reads table 8.1",
                      mdl_node_where(mdl_node_child(root, "table"), wb, sizeof wb), tag);
    if (!rc && (!rows || mdl_node_get_kind(rows) != MDL_NODE_SEQ || !mdl_node_len(rows) ||
        mdl_node_len(rows) > MDL_TABLE81_MAX_ROWS))
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s: rows: a list of 1 .. %d rows wanted",
                      mdl_node_where(rows ? rows : root, wb, sizeof wb), MDL_TABLE81_MAX_ROWS);
    for (size_t i = 0; !rc && i < mdl_node_len(rows); i++, out->n++)
        rc = read_row(ctx, mdl_node_at(rows, i, NULL), i ? &out->row[i - 1] : NULL,
                      &out->row[i]);
    if (!rc) rc = read_check(ctx, mdl_node_child(root, "check_speeds_m_s"), out);
    if (!rc) rc = mdl_node_check_known(ctx, root, "");
    mdl_cfg_close(&cfg);
    return rc;
}

int mdl_table81_find_speed(const mdl_table81 *t, double v_m_s, double tol_m_s)
{
    for (int i = 0; i < t->n; i++)
        if (fabs(t->row[i].belt_speed_m_s - v_m_s) <= tol_m_s) return i;
    return -1;
}

int mdl_table81_regime(const mdl_table81 *t, double v_m_s)
{
    for (int i = 0; i + 1 < t->n; i++)
        if (v_m_s < 0.5 * (t->row[i].belt_speed_m_s + t->row[i + 1].belt_speed_m_s))
            return t->row[i].regime;
    return t->n ? t->row[t->n - 1].regime : 0;
}

double mdl_table81_regime_end(const mdl_table81 *t, int regime)
{
    for (int i = 0; i + 1 < t->n; i++)
        if (t->row[i].regime == regime && t->row[i + 1].regime != regime)
            return 0.5 * (t->row[i].belt_speed_m_s + t->row[i + 1].belt_speed_m_s);
    return NAN;
}
