/* elevsim drive <case.yaml>: a stand-alone drive-train run (no particles) - empty, or with the
 * analytic material load of drive/load.h. Writes HDF5 + CSV (measurement-format columns) + PNG
 * plots and prints a summary (docs/drive.md, case keys in docs/machine-format.md). */
#include "cmd.h"
#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <drive/drive.h>
#include <mdl/cfg.h>
#include <mdl/duty.h>
#include <mdl/machine.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
    drive_params p;
    double duration_s, dt_out_s, v0;
    double *sch_t, *sch_f;
    size_t sch_n;
    drive_analytic_load load;
    int loaded;
    char eff_name[16][64];
    char eff_key[64][64], eff_keyof[64][64];
    double eff_val[64];
    int n_eff, n_effp;
    char out_dir[1024], name[256];
    char machine[4096]; /* the recording's `# machine:` line: the name, or the file's path */
    mdl_duty_info duty;
    int h5, csv, plots;
} drive_case;

static int fail(mdl_ctx *m) { return fprintf(stderr, "elevsim drive: %s\n", mdl_ctx_errmsg(m)), 1; }

/* Read a drive case; returns 0 or prints the error (file:line: key) and returns 1. */
static int read_case(const char *path, drive_case *dc)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    mdl_cfg *cfg = NULL;
    int rc = 1;
    memset(dc, 0, sizeof *dc);
    if (mdl_cfg_open(m, path, &cfg)) goto out;
    mdl_node *root = mdl_cfg_root(cfg);
    const char *mach = NULL;
    char mpath[4096], wb[512];
    if (mdl_node_get_string(m, root, "machine", NULL, &mach) || mdl_machine_path_from(m, path, mach, mpath, sizeof mpath) ||
        mdl_machine_load(m, mpath, &dc->p))
        goto out;
    if (strchr(mach, '/') || strstr(mach, ".yaml")) {
        if (!realpath(mpath, dc->machine)) snprintf(dc->machine, sizeof dc->machine, "%s", mpath);
    } else {
        snprintf(dc->machine, sizeof dc->machine, "%s", mach);
    }
    { /* the machine file's effects (docs/machine-format.md), before the case's own */
        mdl_machine_effects me;
        if (mdl_machine_load_effects(m, mpath, &me)) goto out;
        for (int i = 0; i < me.n && dc->n_eff < 16; i++) {
            snprintf(dc->eff_name[dc->n_eff++], 64, "%s", me.type[i]->name);
            for (int k = 0; k < me.type[i]->n_params && dc->n_effp < 64; k++, dc->n_effp++) {
                snprintf(dc->eff_keyof[dc->n_effp], 64, "%s", me.type[i]->name);
                snprintf(dc->eff_key[dc->n_effp], 64, "%s", me.type[i]->params[k].key);
                dc->eff_val[dc->n_effp] = me.par[i][k];
            }
        }
    }
    mdl_node *ov = mdl_node_child(root, "overrides");
    for (size_t i = 0; ov && i < mdl_node_len(ov); i++) {
        const char *key;
        mdl_node *v = mdl_node_at(ov, i, &key);
        double x;
        if (mdl_node_as_double(m, v, key, &x) ||
            mdl_machine_override(m, &dc->p, key, x, mdl_node_where(v, wb, sizeof wb)))
            goto out;
    }
    mdl_node *run = mdl_node_child(root, "run");
    if (!run) {
        MDL_FAIL(m, MDL_E_INPUT, "%s: required section 'run' missing", mdl_node_where(root, wb, sizeof wb));
        goto out;
    }
    if (mdl_node_get_double(m, run, "duration_s", MDL_REQUIRED, 1e-6, 1e6, &dc->duration_s) ||
        mdl_node_get_double(m, run, "output_interval_s", 0.01, 1e-6, 1e3, &dc->dt_out_s) ||
        mdl_node_get_double(m, run, "initial_speed_m_s", 0, -100, 100, &dc->v0) ||
        mdl_node_check_known(m, run, "run"))
        goto out;
    mdl_node *sch = mdl_node_child(root, "schedule");
    if (sch) {
        dc->sch_n = mdl_node_len(sch);
        dc->sch_t = calloc(dc->sch_n + 1, sizeof(double));
        dc->sch_f = calloc(dc->sch_n + 1, sizeof(double));
        for (size_t i = 0; i < dc->sch_n; i++) {
            mdl_node *e = mdl_node_at(sch, i, NULL);
            if (mdl_node_get_kind(e) != MDL_NODE_SEQ || mdl_node_len(e) != 2) {
                MDL_FAIL(m, MDL_E_INPUT, "%s: schedule entry must be [time_s, frequency_Hz]",
                         mdl_node_where(e, wb, sizeof wb));
                goto out;
            }
            if (mdl_node_as_double(m, mdl_node_at(e, 0, NULL), "schedule time_s", &dc->sch_t[i]) ||
                mdl_node_as_double(m, mdl_node_at(e, 1, NULL), "schedule frequency_Hz", &dc->sch_f[i]))
                goto out;
        }
    }
    mdl_node *ld = mdl_node_child(root, "load");
    if (ld) {
        /* the capacity is reckoned at the start speed, else at the first set point's speed */
        const double f0 = dc->sch_n ? dc->sch_f[0] : dc->p.vfd_f_rated_Hz;
        const double v = dc->v0 > 0 ? dc->v0
                                    : mdl_duty_belt_speed(&dc->p, f0, mdl_duty_rated_slip(m, mpath));
        if (mdl_duty_read_load(m, ld, mpath, &dc->p, v, &dc->load, &dc->duty)) goto out;
        dc->loaded = 1;
    }
    mdl_node *ef = mdl_node_child(root, "effects");
    for (size_t i = 0; ef && i < mdl_node_len(ef) && dc->n_eff < 16; i++) {
        const char *name;
        mdl_node *e = mdl_node_at(ef, i, &name);
        const drive_effect_type *t = drive_effect_type_find(name);
        if (!t) {
            MDL_FAIL(m, MDL_E_INPUT, "%s: unknown effect '%s' (elevsim drive --list-effects)",
                     mdl_node_where(e, wb, sizeof wb), name);
            goto out;
        }
        snprintf(dc->eff_name[dc->n_eff++], 64, "%s", name);
        { /* the machine's defaults first (drum radius, bucket face), the case's keys after */
            double par[DRIVE_EFFECT_MAX_PARAMS];
            mdl_cfg *mc = NULL;
            if (!mdl_cfg_open(m, mpath, &mc)) {
                mdl_machine_effect_defaults(mdl_cfg_root(mc), t, par);
                for (int q = 0; q < t->n_params && dc->n_effp < 64; q++)
                    if (par[q] != t->params[q].def) {
                        snprintf(dc->eff_keyof[dc->n_effp], 64, "%s", name);
                        snprintf(dc->eff_key[dc->n_effp], 64, "%s", t->params[q].key);
                        dc->eff_val[dc->n_effp++] = par[q];
                    }
                mdl_cfg_close(&mc);
            }
        }
        for (size_t k = 0; mdl_node_get_kind(e) == MDL_NODE_MAP && k < mdl_node_len(e) && dc->n_effp < 64; k++) {
            const char *key;
            mdl_node *v = mdl_node_at(e, k, &key);
            int found = 0;
            for (int q = 0; q < t->n_params; q++) found |= !strcmp(t->params[q].key, key);
            if (!found) {
                MDL_FAIL(m, MDL_E_INPUT, "%s: effect %s has no parameter '%s'", mdl_node_where(v, wb, sizeof wb),
                         name, key);
                goto out;
            }
            if (mdl_node_as_double(m, v, key, &dc->eff_val[dc->n_effp])) goto out;
            snprintf(dc->eff_keyof[dc->n_effp], 64, "%s", name);
            snprintf(dc->eff_key[dc->n_effp++], 64, "%s", key);
        }
    }
    mdl_node *out = mdl_node_child(root, "output");
    const char *dir = "out", *nm = NULL;
    dc->h5 = dc->csv = dc->plots = 1;
    if (out && (mdl_node_get_string(m, out, "dir", "out", &dir) || mdl_node_get_string(m, out, "name", "", &nm) ||
                mdl_node_get_bool(m, out, "h5", 1, &dc->h5) || mdl_node_get_bool(m, out, "csv", 1, &dc->csv) ||
                mdl_node_get_bool(m, out, "plots", 1, &dc->plots) || mdl_node_check_known(m, out, "output")))
        goto out;
    /* a directory named in the case is relative to the case file, as every path in a case is;
     * the default `out` and -o/--out are relative to the working directory */
    const char *cs = strrchr(path, '/');
    if (out && mdl_node_child(out, "dir") && dir[0] != '/' && cs)
        snprintf(dc->out_dir, sizeof dc->out_dir, "%.*s/%s", (int)(cs - path), path, dir);
    else snprintf(dc->out_dir, sizeof dc->out_dir, "%s", dir);
    if (nm && *nm) snprintf(dc->name, sizeof dc->name, "%s", nm);
    else {
        const char *b = strrchr(path, '/');
        snprintf(dc->name, sizeof dc->name, "%s", b ? b + 1 : path);
        char *dot = strrchr(dc->name, '.');
        if (dot) *dot = 0;
    }
    if (mdl_node_check_known(m, root, "")) goto out;
    rc = 0;
out:
    if (rc) fail(m);
    mdl_cfg_close(&cfg);
    mdl_ctx_free(&m);
    return rc;
}

static void mean_peak(const double *x, size_t n, double *mean, double *peak)
{
    double s = 0, pk = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        s += x[i];
        if (x[i] > pk) pk = x[i];
    }
    *mean = n ? s / n : 0;
    *peak = pk;
}

static int ch(const char *name)
{
    for (int c = 0; c < drive_record_n_channels(); c++)
        if (!strcmp(drive_record_channel_name(c), name)) return c;
    return -1;
}

int cmd_drive(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "--list-effects")) {
        for (const drive_effect_type *const *t = drive_effect_types(); *t; t++) {
            printf("%s: %s\n  reference: %s\n", (*t)->name, (*t)->summary, (*t)->reference);
            for (int k = 0; k < (*t)->n_params; k++)
                printf("  %-24s default %-8g range [%g, %g]  %s\n", (*t)->params[k].key, (*t)->params[k].def,
                       (*t)->params[k].min, (*t)->params[k].max, (*t)->params[k].doc);
        }
        return 0;
    }
    const char *case_path = NULL, *out = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((!strcmp(a, "-o") || !strcmp(a, "--out")) && i + 1 < argc) out = argv[++i];
        else if (!strcmp(a, "-h") || !strcmp(a, "--help") || a[0] == '-' || case_path) {
            const int help = !strcmp(a, "-h") || !strcmp(a, "--help");
            fprintf(help ? stdout : stderr,
                    "usage: elevsim drive <case.yaml> [-o|--out DIR] [--help] [--version]\n"
                    "       elevsim drive --list-effects\n"
                    "  Stand-alone drive-train run (no particles) of a drive case; writes\n"
                    "  <name>.h5, <name>.csv and PNG plots into DIR (default: the case's\n"
                    "  output.dir). --list-effects prints the loss effects and their parameters.\n");
            return help ? 0 : 2;
        } else case_path = a;
    }
    if (!case_path) {
        fprintf(stderr, "elevsim drive: no case file given (elevsim drive --help)\n");
        return 2;
    }
    drive_case dc;
    if (read_case(case_path, &dc)) return 1;
    if (out) snprintf(dc.out_dir, sizeof dc.out_dir, "%s", out);
    drive_ctx *c = NULL;
    int rc = drive_ctx_create(&dc.p, &c);
    if (!rc && dc.v0 != 0) rc = drive_set_initial_speed(c, dc.v0);
    if (!rc) rc = drive_ctx_init(c);
    if (!rc && dc.sch_n) rc = drive_set_schedule(c, dc.sch_n, dc.sch_t, dc.sch_f);
    for (int i = 0; !rc && i < dc.n_eff; i++) rc = drive_set_effect(c, dc.eff_name[i], 1);
    for (int i = 0; !rc && i < dc.n_effp; i++) rc = drive_set_effect_param(c, dc.eff_keyof[i], dc.eff_key[i], dc.eff_val[i]);
    if (rc) {
        fprintf(stderr, "elevsim drive: %s: %s\n", case_path, c ? drive_ctx_errmsg(c) : "out of memory");
        drive_ctx_free(&c);
        return 1;
    }
    drive_record *rec = NULL;
    drive_record_create(c, &rec);
    drive_record_sample(rec, c);
    double w0 = cmd_wall_s();
    size_t nsteps = (size_t)ceil(dc.duration_s / dc.dt_out_s - 1e-9);
    for (size_t k = 1; k <= nsteps; k++) {
        double t = fmin(k * dc.dt_out_s, dc.duration_s);
        if (dc.loaded) drive_load_apply(c, &dc.load);
        rc = drive_advance_to(c, t);
        if (rc) {
            fprintf(stderr, "\nelevsim drive: %s: %s\n", case_path, drive_ctx_errmsg(c));
            break;
        }
        drive_record_sample(rec, c);
        drive_outputs o;
        drive_get_outputs(c, &o);
        double wall = cmd_wall_s() - w0;
        cmd_progress(2.0, "t = %.3f / %.3f s  f = %.1f Hz  P = %.1f W  drum %.2f min^-1  T1/T2 = %.1f/%.1f N  (%.1fx real time)",
                     t, dc.duration_s, o.vfd_frequency_Hz, o.power_W, o.head_speed_rad_s * 60 / (2 * M_PI),
                     o.tension_tight_N, o.tension_slack_N, wall > 0 ? t / wall : 0);
    }
    double wall = cmd_wall_s() - w0;
    fprintf(stderr, "\n");
    size_t n = drive_record_len(rec);
    double pm, pp, tm, tp, t1m, t1p, um, up, nm, np, dm, dp;
    mean_peak(drive_record_channel(rec, ch("power_W")), n, &pm, &pp);
    mean_peak(drive_record_channel(rec, ch("head_shaft_torque_N_m")), n, &tm, &tp);
    mean_peak(drive_record_channel(rec, ch("tension_tight_N")), n, &t1m, &t1p);
    mean_peak(drive_record_channel(rec, ch("takeup_travel_m")), n, &um, &up);
    mean_peak(drive_record_channel(rec, ch("head_speed_rad_s")), n, &nm, &np);
    const double *defl = drive_record_channel(rec, ch("deflection_max_m"));
    const double *marg = drive_record_channel(rec, ch("slip_margin"));
    double dmax = 0, mmin = INFINITY, umin = INFINITY;
    const double *uu = drive_record_channel(rec, ch("takeup_travel_m"));
    for (size_t i = 0; i < n; i++) {
        if (fabs(defl[i]) > fabs(dmax)) dmax = defl[i];
        if (marg[i] < mmin) mmin = marg[i];
        if (uu[i] < umin) umin = uu[i];
    }
    (void)dm, (void)dp;
    drive_energy e;
    drive_get_energy(c, &e);
    double stored = e.kinetic_J + e.potential_J + e.elastic_J - e.stored_initial_J;
    double diss = e.motor_loss_J + e.gear_loss_J + e.belt_damping_J + e.slip_J + e.effects_J + e.stop_J;
    printf("elevsim drive %s: %.3f s simulated in %.2f s wall (%.1fx real time), %zu samples\n", case_path,
           drive_get_time(c), wall, drive_get_time(c) / wall, n);
    if (dc.loaded)
        printf("  load: %.4f kg per bucket (k_phi %.2f), filling drag %s\n", drive_load_bucket_mass(&dc.load),
               dc.load.filling_factor, dc.load.direct_flow ? "on (eq 4.11)" : "off");
    if (dc.loaded)
        printf("  duty: %.4g t/h%s at %.3f m/s%s%s (full buckets of %.4g L every %.4g m carry %.4g "
               "t/h; bulk density %g kg/m3)\n", dc.duty.mass_rate_t_h,
               dc.duty.from_capacity ? " (given)" : "", dc.duty.belt_speed_m_s,
               dc.duty.material[0] ? ", " : "", dc.duty.material, 1e3 * dc.load.bucket_volume_m3,
               dc.duty.pitch_m, dc.duty.max_t_h, dc.load.bulk_density_kg_m3);
    printf("  electric power    mean %8.2f W    peak %8.2f W\n", pm, pp);
    printf("  head-shaft torque mean %8.3f N m  peak %8.3f N m\n", tm, tp);
    printf("  tight-side tension mean %7.2f N    peak %8.2f N\n", t1m, t1p);
    printf("  drum speed        mean %8.3f min^-1\n", nm * 60 / (2 * M_PI));
    printf("  take-up travel    %.5f .. %.5f m (positive down)\n", umin, up);
    printf("  up-leg deflection max %.3g m; slip margin min %.3f (0 = slipping)\n", dmax, mmin);
    printf("  energy: in %.3f J = stored %+.3f J + losses %.3f J, residual %.2e J\n", e.electric_J + e.external_J,
           stored, diss, e.electric_J + e.external_J - stored - diss);
    int wrc = 0;
    char path[2048], err[512];
    mkdir(dc.out_dir, 0777);
    if (dc.h5) {
        snprintf(path, sizeof path, "%s/%s.h5", dc.out_dir, dc.name);
        if (drive_record_write_h5(rec, path, err, sizeof err)) wrc = fprintf(stderr, "elevsim drive: %s\n", err);
        else printf("  wrote %s\n", path);
    }
    if (dc.csv) {
        char hdr[512];
        snprintf(hdr, sizeof hdr, "# filling: %s\n# takeup_force_N: %g\n# note: elevsim drive %s\n",
                 dc.loaded ? (dc.load.direct_flow ? "direct-flow" : "none") : "none", dc.p.takeup_force_N, case_path);
        snprintf(path, sizeof path, "%s/%s.csv", dc.out_dir, dc.name);
        if (drive_record_write_csv(rec, path, dc.machine, hdr, err, sizeof err)) wrc = fprintf(stderr, "elevsim drive: %s\n", err);
        else printf("  wrote %s\n", path);
    }
    if (dc.plots && n > 1) {
        const double *t = drive_record_channel(rec, ch("time_s"));
        plot_series s1 = {t, drive_record_channel(rec, ch("power_W")), n, NULL, 0};
        snprintf(path, sizeof path, "%s/%s_power.png", dc.out_dir, dc.name);
        if (plot_png(path, "electric input power", "time [s]", "power [W]", &s1, 1, err, sizeof err)) fprintf(stderr, "%s\n", err);
        else printf("  wrote %s\n", path);
        int N = dc.p.n_nodes;
        double *sx = malloc(N * sizeof *sx), *ty = malloc(N * sizeof *ty);
        const double *S = drive_record_tension_s(rec, n - 1), *T = drive_record_tension(rec, n - 1);
        /* sort by path position for a clean line */
        int i0 = 0;
        for (int i = 1; i < N; i++)
            if (S[i] < S[i0]) i0 = i;
        for (int i = 0; i < N; i++) {
            sx[i] = S[(i0 + i) % N];
            ty[i] = T[(i0 + i) % N];
        }
        plot_series s2 = {sx, ty, (size_t)N, NULL, 0};
        snprintf(path, sizeof path, "%s/%s_tension.png", dc.out_dir, dc.name);
        if (plot_png(path, "belt tension along the loop (end of run; s from the head-drum top)", "s [m]",
                     "tension [N]", &s2, 1, err, sizeof err)) fprintf(stderr, "%s\n", err);
        else printf("  wrote %s\n", path);
        char probe[64];
        if (isnan(dc.p.deflection_probe_z_m))
            snprintf(probe, sizeof probe, "at z = %.3g m (mid-leg)", 0.5 * dc.p.head_height_m);
        else
            snprintf(probe, sizeof probe, "at z = %.3g m", dc.p.deflection_probe_z_m);
        plot_series s3[2] = {{t, drive_record_channel(rec, ch("deflection_feed_m")), n, probe, 0},
                             {t, defl, n, "max over the up leg", 0}};
        snprintf(path, sizeof path, "%s/%s_deflection.png", dc.out_dir, dc.name);
        if (plot_png(path, "up-leg transverse deflection", "time [s]", "deflection [m]", s3, 2, err, sizeof err))
            fprintf(stderr, "%s\n", err);
        else printf("  wrote %s\n", path);
        free(sx);
        free(ty);
    }
    drive_record_free(&rec);
    drive_ctx_free(&c);
    free(dc.sch_t);
    free(dc.sch_f);
    return rc || wrc ? 1 : 0;
}
