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
#include <mdl/drive_case.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static int ch(const char *name) { return mdl_drive_record_channel(name); }

/* --list-effects: the drive's loss effects and their parameters. */
static int list_effects(void)
{
    for (const drive_effect_type *const *t = drive_effect_types(); *t; t++) {
        printf("%s: %s\n  reference: %s\n", (*t)->name, (*t)->summary, (*t)->reference);
        for (int k = 0; k < (*t)->n_params; k++)
            printf("  %-24s default %-8g range [%g, %g]  %s\n", (*t)->params[k].key,
                   (*t)->params[k].def, (*t)->params[k].min, (*t)->params[k].max,
                   (*t)->params[k].doc);
    }
    return 0;
}

/* The case path and -o into *case_path, *out: 0; -1 after --help; 2 after a usage error. */
static int parse_args(int argc, char **argv, const char **case_path, const char **out)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if ((!strcmp(a, "-o") || !strcmp(a, "--out")) && i + 1 < argc) *out = argv[++i];
        else if (!strcmp(a, "-h") || !strcmp(a, "--help") || a[0] == '-' || *case_path) {
            const int help = !strcmp(a, "-h") || !strcmp(a, "--help");
            fprintf(help ? stdout : stderr,
                    "usage: elevsim drive <case.yaml> [-o|--out DIR] [--help] [--version]\n"
                    "       elevsim drive --list-effects\n"
                    "  Stand-alone drive-train run (no particles) of a drive case; writes\n"
                    "  <name>.h5, <name>.csv and PNG plots into DIR (default: the case's\n"
                    "  output.dir). --list-effects prints the loss effects and their parameters.\n");
            return help ? -1 : 2;
        } else *case_path = a;
    }
    if (!*case_path) {
        fprintf(stderr, "elevsim drive: no case file given (elevsim drive --help)\n");
        return 2;
    }
    return 0;
}

typedef struct {
    const mdl_drive_case *dc;
    double w0;
} progress_state;

static void progress(void *user, double t, const drive_outputs *o)
{
    const progress_state *ps = user;
    const double wall = cmd_wall_s() - ps->w0;
    cmd_progress(2.0, "t = %.3f / %.3f s  f = %.1f Hz  P = %.1f W  drum %.2f min^-1  T1/T2 = "
                 "%.1f/%.1f N  (%.1fx real time)", t, ps->dc->duration_s, o->vfd_frequency_Hz,
                 o->power_W, o->head_speed_rad_s * 60 / (2 * M_PI), o->tension_tight_N,
                 o->tension_slack_N, wall > 0 ? t / wall : 0);
}

static void print_summary(const char *case_path, const mdl_drive_case *dc, drive_ctx *c,
                          const mdl_drive_summary *s, double wall)
{
    printf("elevsim drive %s: %.3f s simulated in %.2f s wall (%.1fx real time), %zu samples\n",
           case_path, drive_get_time(c), wall, drive_get_time(c) / wall, s->n);
    if (dc->loaded)
        printf("  load: %.4f kg per bucket (k_phi %.2f), filling drag %s\n",
               drive_load_bucket_mass(&dc->load), dc->load.filling_factor,
               dc->load.direct_flow ? "on (eq 4.11)" : "off");
    if (dc->loaded)
        printf("  duty: %.4g t/h%s at %.3f m/s%s%s (full buckets of %.4g L every %.4g m carry %.4g "
               "t/h; bulk density %g kg/m3)\n", dc->duty.mass_rate_t_h,
               dc->duty.from_capacity ? " (given)" : "", dc->duty.belt_speed_m_s,
               dc->duty.material[0] ? ", " : "", dc->duty.material, 1e3 * dc->load.bucket_volume_m3,
               dc->duty.pitch_m, dc->duty.max_t_h, dc->load.bulk_density_kg_m3);
    if (s->steady_loops > 0)
        printf("  steady window %.3f .. %.3f s: %d whole belt loop%s of %.3f s after the start\n",
               s->steady_t0_s, s->steady_t1_s, s->steady_loops, s->steady_loops > 1 ? "s" : "",
               s->loop_s);
    else
        printf("  steady window %.3f .. %.3f s after the start: shorter than one belt loop "
               "(%.3f s; run longer for loop means)\n", s->steady_t0_s, s->steady_t1_s, s->loop_s);
    printf("  electric power    mean %8.2f W    peak %8.2f W\n", s->power_mean_W, s->power_peak_W);
    printf("  head-shaft torque mean %8.3f N m  peak %8.3f N m\n", s->torque_mean_N_m,
           s->torque_peak_N_m);
    printf("  tight-side tension mean %7.2f N    peak %8.2f N\n", s->tight_mean_N, s->tight_peak_N);
    printf("  drum speed        mean %8.3f min^-1\n", s->head_speed_mean_rad_s * 60 / (2 * M_PI));
    if (s->steady_t0_s > 0)
        printf("  start (0 .. %.3f s): peak power %.2f W, peak head-shaft torque %.3f N m\n",
               s->steady_t0_s, s->start_power_peak_W, s->start_torque_peak_N_m);
    printf("  over the whole run:\n");
    printf("  take-up travel    %.5f .. %.5f m (positive down)\n", s->takeup_min_m,
           s->takeup_peak_m);
    printf("  up-leg deflection max %.3g m; slip margin min %.3f (0 = slipping)\n",
           s->deflection_max_m, s->slip_margin_min);
    printf("  energy: in %.3f J = stored %+.3f J + losses %.3f J, residual %.2e J\n",
           s->energy_in_J, s->stored_J, s->losses_J, s->energy_in_J - s->stored_J - s->losses_J);
}

/* The HDF5 and CSV recordings the case asks for: 0, or 1 after a message. */
static int write_records(const char *case_path, const mdl_drive_case *dc, const drive_record *rec)
{
    int wrc = 0;
    char path[2048], err[512], hdr[512];
    if (dc->h5) {
        snprintf(path, sizeof path, "%s/%s.h5", dc->out_dir, dc->name);
        if (drive_record_write_h5(rec, path, err, sizeof err))
            wrc = fprintf(stderr, "elevsim drive: %s\n", err);
        else printf("  wrote %s\n", path);
    }
    if (dc->csv) {
        mdl_drive_case_csv_header(dc, case_path, hdr, sizeof hdr);
        snprintf(path, sizeof path, "%s/%s.csv", dc->out_dir, dc->name);
        if (drive_record_write_csv(rec, path, dc->machine, hdr, err, sizeof err))
            wrc = fprintf(stderr, "elevsim drive: %s\n", err);
        else printf("  wrote %s\n", path);
    }
    return wrc ? 1 : 0;
}

static void plot_one(const mdl_drive_case *dc, const char *suffix, const char *title,
                     const char *xl, const char *yl, const plot_series *s, int ns)
{
    char path[2048], err[512];
    snprintf(path, sizeof path, "%s/%s_%s.png", dc->out_dir, dc->name, suffix);
    if (plot_png(path, title, xl, yl, s, ns, err, sizeof err)) fprintf(stderr, "%s\n", err);
    else printf("  wrote %s\n", path);
}

/* The tension along the loop at the end of the run, by path position from the head-drum top
 * for a clean line. */
static void plot_tension(const mdl_drive_case *dc, const drive_record *rec, size_t n)
{
    const int N = dc->p.n_nodes;
    double *sx = malloc(N * sizeof *sx), *ty = malloc(N * sizeof *ty);
    const double *S = drive_record_tension_s(rec, n - 1), *T = drive_record_tension(rec, n - 1);
    int i0 = 0;
    for (int i = 1; i < N; i++)
        if (S[i] < S[i0]) i0 = i;
    for (int i = 0; sx && ty && i < N; i++) sx[i] = S[(i0 + i) % N], ty[i] = T[(i0 + i) % N];
    plot_series s2 = {sx, ty, (size_t)N, NULL, 0};
    if (sx && ty)
        plot_one(dc, "tension", "belt tension along the loop (end of run; s from the head-drum "
                 "top)", "s [m]", "tension [N]", &s2, 1);
    free(sx), free(ty);
}

static void plots(const mdl_drive_case *dc, const drive_record *rec)
{
    const size_t n = drive_record_len(rec);
    const double *t = drive_record_channel(rec, ch("time_s"));
    plot_series s1 = {t, drive_record_channel(rec, ch("power_W")), n, NULL, 0};
    plot_one(dc, "power", "electric input power", "time [s]", "power [W]", &s1, 1);
    plot_tension(dc, rec, n);
    char probe[64];
    if (isnan(dc->p.deflection_probe_z_m))
        snprintf(probe, sizeof probe, "at z = %.3g m (mid-leg)", 0.5 * dc->p.head_height_m);
    else snprintf(probe, sizeof probe, "at z = %.3g m", dc->p.deflection_probe_z_m);
    plot_series s3[2] = {{t, drive_record_channel(rec, ch("deflection_feed_m")), n, probe, 0},
                         {t, drive_record_channel(rec, ch("deflection_max_m")), n,
                          "max over the up leg", 0}};
    plot_one(dc, "deflection", "up-leg transverse deflection", "time [s]", "deflection [m]", s3, 2);
}

/* Run the case on its drive train and report: 0, or 1 after a message. */
static int run_case(mdl_ctx *m, const char *case_path, const mdl_drive_case *dc)
{
    drive_ctx *c = NULL;
    drive_record *rec = NULL;
    if (mdl_drive_case_create_drive(m, dc, &c)) {
        fprintf(stderr, "elevsim drive: %s: %s\n", case_path, mdl_ctx_errmsg(m));
        return 1;
    }
    drive_record_create(c, &rec);
    drive_record_sample(rec, c);
    progress_state ps = {dc, cmd_wall_s()};
    int rc = mdl_drive_case_run(m, dc, c, rec, progress, &ps);
    if (rc) fprintf(stderr, "\nelevsim drive: %s: %s\n", case_path, mdl_ctx_errmsg(m));
    const double wall = cmd_wall_s() - ps.w0;
    fprintf(stderr, "\n");
    mdl_drive_summary s;
    mdl_drive_summarize(rec, c, &s);
    print_summary(case_path, dc, c, &s, wall);
    mkdir(dc->out_dir, 0777);
    const int wrc = write_records(case_path, dc, rec);
    if (dc->plots && s.n > 1) plots(dc, rec);
    drive_record_free(&rec);
    drive_ctx_free(&c);
    return rc || wrc ? 1 : 0;
}

int cmd_drive(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "--list-effects")) return list_effects();
    const char *case_path = NULL, *out = NULL;
    const int prc = parse_args(argc, argv, &case_path, &out);
    if (prc) return prc < 0 ? 0 : prc;
    mdl_ctx *m = NULL;
    if (mdl_ctx_create(&m)) return 1;
    mdl_drive_case dc;
    int rc = mdl_drive_case_read(m, case_path, &dc);
    if (rc) fprintf(stderr, "elevsim drive: %s\n", mdl_ctx_errmsg(m));
    if (!rc && out) snprintf(dc.out_dir, sizeof dc.out_dir, "%s", out);
    if (!rc) rc = run_case(m, case_path, &dc);
    mdl_drive_case_free(&dc);
    mdl_ctx_free(&m);
    return rc ? 1 : 0;
}
