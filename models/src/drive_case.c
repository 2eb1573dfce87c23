/* A stand-alone drive case: reading it, its drive train, its run and its figures
 * (mdl/drive_case.h; docs/machine-format.md, "Drive cases"). */
#include <mdl/drive_case.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mdl/cfg.h>
#include <mdl/machine.h>

/* One effect parameter, in the order drive_set_effect_param gets them. */
static void add_param(mdl_drive_case *dc, const char *effect, const char *key, double v)
{
    if (dc->n_params >= MDL_DRIVE_CASE_MAX_EFFECT_PARAMS) return;
    snprintf(dc->param_effect[dc->n_params], 64, "%s", effect);
    snprintf(dc->param_key[dc->n_params], 64, "%s", key);
    dc->param_value[dc->n_params++] = v;
}

/* The machine the case names (its path into mpath), the `# machine:` line of its recording
 * (a name as it is, a file as an absolute path) and the machine file's effects, which come
 * before the case's own. */
static int read_machine(mdl_ctx *m, mdl_node *root, const char *path, mdl_drive_case *dc,
                        char *mpath, size_t len)
{
    const char *mach = NULL;
    if (mdl_node_get_string(m, root, "machine", NULL, &mach) ||
        mdl_machine_path_from(m, path, mach, mpath, len) || mdl_machine_load(m, mpath, &dc->p))
        return MDL_E_INPUT;
    if (strchr(mach, '/') || strstr(mach, ".yaml")) {
        if (!realpath(mpath, dc->machine)) snprintf(dc->machine, sizeof dc->machine, "%s", mpath);
    } else {
        snprintf(dc->machine, sizeof dc->machine, "%s", mach);
    }
    mdl_machine_effects me;
    int rc = mdl_machine_load_effects(m, mpath, &me);
    for (int i = 0; !rc && i < me.n && dc->n_effects < MDL_DRIVE_CASE_MAX_EFFECTS; i++) {
        snprintf(dc->effect[dc->n_effects++], 64, "%s", me.type[i]->name);
        for (int k = 0; k < me.type[i]->n_params; k++)
            add_param(dc, me.type[i]->name, me.type[i]->params[k].key, me.par[i][k]);
    }
    return rc;
}

static int read_overrides(mdl_ctx *m, mdl_node *root, mdl_drive_case *dc)
{
    mdl_node *ov = mdl_node_child(root, "overrides");
    char wb[512];
    for (size_t i = 0; ov && i < mdl_node_len(ov); i++) {
        const char *key;
        mdl_node *v = mdl_node_at(ov, i, &key);
        double x;
        if (mdl_node_as_double(m, v, key, &x) ||
            mdl_machine_override(m, &dc->p, key, x, mdl_node_where(v, wb, sizeof wb)))
            return MDL_E_INPUT;
    }
    return MDL_OK;
}

static int read_run(mdl_ctx *m, mdl_node *root, mdl_drive_case *dc)
{
    char wb[512];
    mdl_node *run = mdl_node_child(root, "run");
    if (!run)
        return MDL_FAIL(m, MDL_E_INPUT, "%s: required section 'run' missing",
                        mdl_node_where(root, wb, sizeof wb));
    if (mdl_node_get_double(m, run, "duration_s", MDL_REQUIRED, 1e-6, 1e6, &dc->duration_s) ||
        mdl_node_get_double(m, run, "output_interval_s", 0.01, 1e-6, 1e3, &dc->dt_out_s) ||
        mdl_node_get_double(m, run, "initial_speed_m_s", 0, -100, 100, &dc->v0_m_s) ||
        mdl_node_check_known(m, run, "run"))
        return MDL_E_INPUT;
    return MDL_OK;
}

static int read_schedule(mdl_ctx *m, mdl_node *root, mdl_drive_case *dc)
{
    char wb[512];
    mdl_node *sch = mdl_node_child(root, "schedule");
    if (!sch) return MDL_OK;
    dc->sch_n = mdl_node_len(sch);
    dc->sch_t = calloc(dc->sch_n + 1, sizeof(double));
    dc->sch_f = calloc(dc->sch_n + 1, sizeof(double));
    if (!dc->sch_t || !dc->sch_f) return MDL_FAIL(m, MDL_E_NOMEM, "schedule: out of memory");
    for (size_t i = 0; i < dc->sch_n; i++) {
        mdl_node *e = mdl_node_at(sch, i, NULL);
        if (mdl_node_get_kind(e) != MDL_NODE_SEQ || mdl_node_len(e) != 2)
            return MDL_FAIL(m, MDL_E_INPUT, "%s: schedule entry must be [time_s, frequency_Hz]",
                            mdl_node_where(e, wb, sizeof wb));
        if (mdl_node_as_double(m, mdl_node_at(e, 0, NULL), "schedule time_s", &dc->sch_t[i]) ||
            mdl_node_as_double(m, mdl_node_at(e, 1, NULL), "schedule frequency_Hz",
                               &dc->sch_f[i]))
            return MDL_E_INPUT;
    }
    return MDL_OK;
}

/* The load; its capacity is reckoned at the start speed, else at the first set point's. */
static int read_load(mdl_ctx *m, mdl_node *root, const char *mpath, mdl_drive_case *dc)
{
    mdl_node *ld = mdl_node_child(root, "load");
    if (!ld) return MDL_OK;
    const double f0 = dc->sch_n ? dc->sch_f[0] : dc->p.vfd_f_rated_Hz;
    const double v = dc->v0_m_s > 0 ? dc->v0_m_s
                                    : mdl_duty_belt_speed(&dc->p, f0, mdl_duty_rated_slip(m, mpath));
    if (mdl_duty_read_load(m, ld, mpath, &dc->p, v, &dc->load, &dc->duty)) return MDL_E_INPUT;
    dc->loaded = 1;
    return MDL_OK;
}

/* One effect of the case's `effects:`: the type's defaults (the machine's geometry, drum radius
 * and bucket face, reaches the effect through the drive's parameters), the case's keys after. */
static int read_effect(mdl_ctx *m, mdl_node *e, const char *name, mdl_drive_case *dc)
{
    char wb[512];
    const drive_effect_type *t = drive_effect_type_find(name);
    if (!t)
        return MDL_FAIL(m, MDL_E_INPUT, "%s: unknown effect '%s' (elevsim drive --list-effects)",
                        mdl_node_where(e, wb, sizeof wb), name);
    snprintf(dc->effect[dc->n_effects++], 64, "%s", name);
    for (size_t k = 0; mdl_node_get_kind(e) == MDL_NODE_MAP && k < mdl_node_len(e) &&
                       dc->n_params < MDL_DRIVE_CASE_MAX_EFFECT_PARAMS; k++) {
        const char *key;
        mdl_node *v = mdl_node_at(e, k, &key);
        int found = 0;
        double x;
        for (int q = 0; q < t->n_params; q++) found |= !strcmp(t->params[q].key, key);
        if (!found)
            return MDL_FAIL(m, MDL_E_INPUT, "%s: effect %s has no parameter '%s'",
                            mdl_node_where(v, wb, sizeof wb), name, key);
        if (mdl_node_as_double(m, v, key, &x)) return MDL_E_INPUT;
        add_param(dc, name, key, x);
    }
    return MDL_OK;
}

static int read_effects(mdl_ctx *m, mdl_node *root, mdl_drive_case *dc)
{
    mdl_node *ef = mdl_node_child(root, "effects");
    for (size_t i = 0; ef && i < mdl_node_len(ef) && dc->n_effects < MDL_DRIVE_CASE_MAX_EFFECTS;
         i++) {
        const char *name;
        mdl_node *e = mdl_node_at(ef, i, &name);
        if (read_effect(m, e, name, dc)) return MDL_E_INPUT;
    }
    return MDL_OK;
}

/* The outputs. A directory named in the case is relative to the case file, as every path in a
 * case is; the default `out` is relative to the working directory. The name defaults to the
 * case file's without directory and extension. */
static int read_output(mdl_ctx *m, mdl_node *root, const char *path, mdl_drive_case *dc)
{
    mdl_node *out = mdl_node_child(root, "output");
    const char *dir = "out", *nm = NULL;
    dc->h5 = dc->csv = dc->plots = 1;
    if (out && (mdl_node_get_string(m, out, "dir", "out", &dir) ||
                mdl_node_get_string(m, out, "name", "", &nm) ||
                mdl_node_get_bool(m, out, "h5", 1, &dc->h5) ||
                mdl_node_get_bool(m, out, "csv", 1, &dc->csv) ||
                mdl_node_get_bool(m, out, "plots", 1, &dc->plots) ||
                mdl_node_check_known(m, out, "output")))
        return MDL_E_INPUT;
    const char *cs = strrchr(path, '/');
    if (out && mdl_node_child(out, "dir") && dir[0] != '/' && cs)
        snprintf(dc->out_dir, sizeof dc->out_dir, "%.*s/%s", (int)(cs - path), path, dir);
    else snprintf(dc->out_dir, sizeof dc->out_dir, "%s", dir);
    if (nm && *nm) snprintf(dc->name, sizeof dc->name, "%s", nm);
    else {
        snprintf(dc->name, sizeof dc->name, "%s", cs ? cs + 1 : path);
        char *dot = strrchr(dc->name, '.');
        if (dot) *dot = 0;
    }
    return MDL_OK;
}

int mdl_drive_case_read(mdl_ctx *m, const char *path, mdl_drive_case *dc)
{
    mdl_cfg *cfg = NULL;
    char mpath[4096];
    memset(dc, 0, sizeof *dc);
    int rc = mdl_cfg_open(m, path, &cfg);
    if (rc) return rc;
    mdl_node *root = mdl_cfg_root(cfg);
    if (read_machine(m, root, path, dc, mpath, sizeof mpath) || read_overrides(m, root, dc) ||
        read_run(m, root, dc) || read_schedule(m, root, dc) ||
        read_load(m, root, mpath, dc) || read_effects(m, root, dc) ||
        read_output(m, root, path, dc))
        rc = MDL_E_INPUT;
    mdl_node_know(root, "design"); /* elevsim design's section (cpl/design.h) */
    if (!rc && mdl_node_check_known(m, root, ""))
        rc = MDL_E_INPUT;
    mdl_cfg_close(&cfg);
    if (rc) mdl_drive_case_free(dc);
    return rc;
}

void mdl_drive_case_free(mdl_drive_case *dc)
{
    free(dc->sch_t), free(dc->sch_f);
    dc->sch_t = dc->sch_f = NULL;
    dc->sch_n = 0;
}

int mdl_drive_case_create_drive(mdl_ctx *m, const mdl_drive_case *dc, drive_ctx **out)
{
    drive_ctx *c = NULL;
    int rc = drive_ctx_create(&dc->p, &c);
    if (!rc && dc->v0_m_s != 0) rc = drive_set_initial_speed(c, dc->v0_m_s);
    if (!rc) rc = drive_ctx_init(c);
    if (!rc && dc->sch_n) rc = drive_set_schedule(c, dc->sch_n, dc->sch_t, dc->sch_f);
    for (int i = 0; !rc && i < dc->n_effects; i++) rc = drive_set_effect(c, dc->effect[i], 1);
    for (int i = 0; !rc && i < dc->n_params; i++)
        rc = drive_set_effect_param(c, dc->param_effect[i], dc->param_key[i], dc->param_value[i]);
    if (rc) {
        rc = MDL_FAIL(m, MDL_E_INPUT, "%s", c ? drive_ctx_errmsg(c) : "out of memory");
        drive_ctx_free(&c);
        return rc;
    }
    *out = c;
    return MDL_OK;
}
