/* elevsim dem <case.yaml> [--duration-s S | --steps N] [--threads N] [--restart file
 * [--overwrite]] [-o PREFIX]: a DEM-only run.
 *
 * Loads the case (models/include/mdl/dem_case.h), initialises the solver, optionally resumes
 * from a restart file, steps to run.duration_s (or --duration-s, an end time on the DEM clock,
 * so that a restart continues to a new end; or N steps) with a progress line on stderr,
 * writes the outputs the case asks for at their intervals (dem/io.h) and prints a summary on
 * stdout. Any error prints the library's message (file:line: key: what) and exits 1; a usage
 * error exits 2. */
#include "cmd.h"
#include "cmd_opts.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <dem/dem.h>
#include <dem/clump.h>
#include <dem/insert.h>
#include <dem/io.h>
#include <dem/part.h>
#include <mdl/dem_case.h>
#include <mdl/dem_run.h>

/* On stdout for --help, on stderr after a usage error; returns 2. */
static int usage(FILE *f)
{
    fprintf(f, "usage: elevsim dem <case.yaml> [-o|--out PREFIX] [--duration-s S | --steps N]\n"
               "                   [--threads N] [--restart FILE [--overwrite]] [--help]\n"
               "                   [--version]\n"
               "  -o, --out P      write the case's outputs under prefix P instead of\n"
               "                   output.prefix (--output P: older spelling)\n"
               "  --duration-s S   run to DEM time S instead of run.duration_s; with --restart\n"
               "                   the run continues from the restart's time to S\n"
               "  --steps N        run N steps instead\n"
               "  --threads N      override run.threads\n"
               "  --restart F      resume from restart file F (written by a run of this case);\n"
               "                   the snapshots and logs under the prefix are continued with\n"
               "                   the uninterrupted run's times and numbering\n"
               "  --overwrite      with --restart: a finished run's series under the prefix may\n"
               "                   be cut back to the restart's time (else refused)\n");
    return 2;
}

/* Create the directories of an output prefix ("out/run" -> out/), as mkdir -p. */
static int mkdir_for(const char *prefix)
{
    char path[4096];
    snprintf(path, sizeof path, "%s", prefix);
    char *slash = strrchr(path, '/');
    if (!slash || slash == path) return 0;
    *slash = '\0';
    for (char *p = path + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(path, 0777) && errno != EEXIST) return -1;
        *p = '/';
    }
    if (mkdir(path, 0777) && errno != EEXIST) return -1;
    return 0;
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

/* Live clump bodies and their member spheres now (members: particles with a body index). */
static void clump_counts(const dem_ctx *d, long *bodies, long *members)
{
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    long m = 0, b = 0;
    for (size_t i = 0; v.clump && i < v.n; i++) m += v.clump[i] >= 0;
    dem_clump c;
    for (long k = 0; k < dem_clump_count(d); k++) b += dem_clump_get(d, k, &c) == 0;
    *bodies = b;
    *members = m;
}

static void fmt_eta(double s, char *buf, size_t len)
{
    if (!isfinite(s) || s < 0) snprintf(buf, len, "?");
    else if (s < 120) snprintf(buf, len, "%.0f s", s);
    else if (s < 7200) snprintf(buf, len, "%.1f min", s / 60);
    else snprintf(buf, len, "%.1f h", s / 3600);
}

typedef struct {
    const char *case_path, *restart, *prefix;
    long steps, threads;
    double end_s;
    int overwrite;
} opts;

/* A valued option (a = argv[*i], its value next): 0, 1 when a is not one, 2 after a message. */
static int parse_valued(char **argv, int *i, opts *o)
{
    const char *a = argv[*i];
    const int out = !strcmp(a, "-o") || !strcmp(a, "--out") || !strcmp(a, "--output");
    if (!strcmp(a, "--steps") || !strcmp(a, "--threads")) {
        const int st = !strcmp(a, "--steps");
        const long lo = st ? 0 : 1, hi = st ? 1000000000000L : 256;
        if (parse_long(argv[++*i], lo, hi, st ? &o->steps : &o->threads)) {
            fprintf(stderr, "elevsim dem: %s '%s': not a whole number in [%ld, %ld]\n", a,
                    argv[*i], lo, hi);
            return 2;
        }
    } else if (!strcmp(a, "--duration-s")) {
        char *end;
        errno = 0;
        o->end_s = strtod(argv[++*i], &end);
        if (end == argv[*i] || *end || errno || !isfinite(o->end_s) || o->end_s < 0) {
            fprintf(stderr, "elevsim dem: --duration-s '%s': not a time >= 0\n", argv[*i]);
            return 2;
        }
    } else if (!strcmp(a, "--restart")) {
        o->restart = argv[++*i];
    } else if (out) {
        if (!strcmp(a, "--output")) cmd_opt_deprecated("elevsim dem", "--output", "--out");
        o->prefix = argv[++*i];
    } else return 1;
    return 0;
}

/* The options into o; every refusal names the option and the text before the usage text.
 * 0; -1 after --help; 2 after a usage error. */
static int parse_opts(int argc, char **argv, opts *o)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const int val = !strcmp(a, "-o") || !strcmp(a, "--out") || !strcmp(a, "--output") ||
                        !strcmp(a, "--steps") || !strcmp(a, "--threads") ||
                        !strcmp(a, "--restart") || !strcmp(a, "--duration-s");
        if (val && i + 1 >= argc) {
            fprintf(stderr, "elevsim dem: option '%s' needs a value\n", a);
            return usage(stderr);
        }
        const int rc = val ? parse_valued(argv, &i, o) : 1;
        if (rc == 2) return usage(stderr);
        if (rc == 0) continue;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) return usage(stdout), -1;
        if (!strcmp(a, "--overwrite")) {
            o->overwrite = 1;
            continue;
        }
        if (a[0] == '-') {
            fprintf(stderr, "elevsim dem: unknown option '%s'\n", a);
            return usage(stderr);
        }
        if (o->case_path) {
            fprintf(stderr, "elevsim dem: one case file, not '%s' too\n", a);
            return usage(stderr);
        }
        o->case_path = a;
    }
    if (!o->case_path) {
        fprintf(stderr, "elevsim dem: no case file given\n");
        return usage(stderr);
    }
    return 0;
}

/* The case opened and started as the options say: threads, the restart, the output
 * directory (only once the case, its start and the restart are accepted: a refusal leaves
 * nothing behind). 0, or 1 after a message. */
static int open_case(mdl_ctx *m, const opts *o, mdl_dem_case **c, mdl_dem_run *run)
{
    if (mdl_dem_case_open(m, o->case_path, c))
        return fprintf(stderr, "elevsim dem: %s\n", mdl_ctx_errmsg(m)), 1;
    dem_ctx *d = mdl_dem_case_get_ctx(*c);
    *run = *mdl_dem_case_get_run(*c);
    if (o->prefix) run->output_prefix = o->prefix;
    run->resume = o->restart != NULL; /* the series on disk continued (mdl/dem_case.h) */
    run->overwrite = o->overwrite;
    if (o->end_s >= 0) run->duration_s = o->end_s;
    if (o->threads > 0 && dem_ctx_set_threads(d, (int)o->threads))
        return fprintf(stderr, "elevsim dem: --threads: %s\n", dem_ctx_errmsg(d)), 1;
    if (mdl_dem_case_init(m, *c)) return fprintf(stderr, "elevsim dem: %s\n", mdl_ctx_errmsg(m)), 1;
    if (o->restart && dem_io_restart_read(d, o->restart))
        return fprintf(stderr, "elevsim dem: --restart %s: %s\n", o->restart, dem_ctx_errmsg(d)), 1;
    if (run->output_prefix && mkdir_for(run->output_prefix))
        return fprintf(stderr, "elevsim dem: cannot create the directory of output prefix %s: "
                       "%s\n", run->output_prefix, strerror(errno)), 1;
    for (int i = 0; i < dem_insert_count(d); i++) {
        dem_insert_stats st;
        dem_insert_get_stats(d, i, &st);
        if (st.done && st.failed)
            fprintf(stderr, "elevsim dem: warning: %s: insert[%d] placed %ld of %ld particles "
                    "(no room for %ld)\n", o->case_path, i, st.placed, st.placed + st.failed,
                    st.failed);
    }
    return 0;
}

/* The start line on stderr: particles (and clumps), parts, inserters, the step. */
static void print_start(const char *case_path, dem_ctx *d, long total)
{
    long nbody, nmember;
    clump_counts(d, &nbody, &nmember);
    char cl[128] = "";
    if (dem_clump_type_count(d)) {
        int nci = 0;
        dem_clump_insert_stats cs;
        while (!dem_clump_insert_get_stats(d, nci, &cs)) nci++;
        snprintf(cl, sizeof cl, " (%ld clump bodies of %ld member spheres, %zu free spheres; "
                 "%d clump inserters)", nbody, nmember, dem_particle_count(d) - (size_t)nmember,
                 nci);
    }
    const double dt = dem_ctx_get_dt(d);
    fprintf(stderr, "elevsim dem: %s: %zu particles%s, %d parts, %d inserters, dt = %.4g s "
            "(%.3g of the Rayleigh step), %ld steps\n", case_path, dem_particle_count(d), cl,
            dem_part_count(d), dem_insert_count(d), dt, dt / dem_ctx_get_rayleigh_dt(d), total);
}

static void progress(dem_ctx *d, const mdl_dem_runner *r, const mdl_dem_run *R, double t0,
                     double w0)
{
    const long done = mdl_dem_runner_done(r), total = mdl_dem_runner_total(r);
    const double wall = cmd_wall_s() - w0, rate = wall > 0 ? done / wall : 0;
    char eta[32], cl[128] = "";
    fmt_eta(rate > 0 ? (total - done) / rate : NAN, eta, sizeof eta);
    if (dem_clump_type_count(d)) {
        long nbody, nmember;
        clump_counts(d, &nbody, &nmember);
        snprintf(cl, sizeof cl, " (%ld bodies)", nbody);
    }
    cmd_progress(R->progress_every_s, "t = %.4f s of %.4f s | %.3g steps/s | %zu particles%s "
                 "| %ld contacts | ETA %s", dem_ctx_get_time(d), t0 + total * dem_ctx_get_dt(d),
                 rate, dem_particle_count(d), cl, dem_ctx_get_contacts(d), eta);
}

static void print_clumps(dem_ctx *d)
{
    long nbody, nmember;
    clump_counts(d, &nbody, &nmember);
    printf("clumps         %ld bodies (%ld added, %ld removed), %ld member spheres, %zu free "
           "spheres\n", nbody, dem_clump_count(d), dem_clump_count(d) - nbody, nmember,
           dem_particle_count(d) - (size_t)nmember);
    for (int i = 0;; i++) {
        dem_clump_insert_stats st;
        if (dem_clump_insert_get_stats(d, i, &st)) break;
        printf("clump_insert[%d] placed %ld (%.4g kg), failed %ld%s\n", i, st.placed,
               st.mass_kg, st.failed, st.done ? ", done" : "");
    }
}

/* The summary on stdout (warnings on stderr). */
static void print_summary(const char *case_path, dem_ctx *d, const mdl_dem_run *R, long done,
                          double wall)
{
    dem_energy e;
    dem_ctx_get_energy(d, &e);
    double lost_kg;
    long lost = dem_ctx_get_lost(d, &lost_kg);
    printf("case           %s\n", case_path);
    printf("time_s         %.6g (%lld steps of %.4g s)\n", dem_ctx_get_time(d),
           (long long)dem_ctx_get_step(d), dem_ctx_get_dt(d));
    printf("wall_s         %.3g (%.3g steps/s, %.3g particle-steps/s)\n", wall,
           wall > 0 ? done / wall : 0.0,
           wall > 0 ? (double)done * (double)dem_particle_count(d) / wall : 0.0);
    printf("particles      %zu (lost %ld, %.4g kg)\n", dem_particle_count(d), lost, lost_kg);
    if (dem_clump_type_count(d)) print_clumps(d);
    printf("contacts       %ld\n", dem_ctx_get_contacts(d));
    printf("energy_J       kinetic %.6g, rotational %.6g, potential %.6g, dissipated %.6g\n",
           e.kinetic_J, e.rotational_J, e.potential_J, e.dissipated_J);
    for (int i = 0; i < dem_insert_count(d); i++) {
        dem_insert_stats st;
        dem_insert_get_stats(d, i, &st);
        printf("insert[%d]      placed %ld (%.4g kg), failed %ld%s\n", i, st.placed, st.mass_kg,
               st.failed, st.done ? ", done" : "");
    }
    if (dem_insert_get_warnings(d))
        fprintf(stderr, "elevsim dem: warning: %ld particle placements failed (see insert[] "
                "above)\n", dem_insert_get_warnings(d));
    if (R->output_prefix) printf("output         %s*\n", R->output_prefix);
}

/* Run the opened case to its end and report: 0, or 1 after a message. */
static int run_case(mdl_ctx *m, const opts *o, dem_ctx *d, const mdl_dem_run *R)
{
    mdl_dem_runner *r = NULL;
    const double t0 = dem_ctx_get_time(d);
    if (mdl_dem_runner_create(m, d, R, o->steps, o->case_path, &r))
        return fprintf(stderr, "elevsim dem: %s\n", mdl_ctx_errmsg(m)), 1;
    print_start(o->case_path, d, mdl_dem_runner_total(r));
    int rc = mdl_dem_runner_watch(r);
    if (rc) fprintf(stderr, "elevsim dem: %s\n", mdl_ctx_errmsg(m));
    const double w0 = cmd_wall_s();
    while (!rc && mdl_dem_runner_done(r) < mdl_dem_runner_total(r)) {
        if ((rc = mdl_dem_runner_advance(r))) fprintf(stderr, "\nelevsim dem: %s\n", mdl_ctx_errmsg(m));
        else progress(d, r, R, t0, w0);
    }
    if (!rc && isatty(2)) fputc('\n', stderr);
    if (!rc && (rc = mdl_dem_runner_finish(r))) fprintf(stderr, "elevsim dem: %s\n", mdl_ctx_errmsg(m));
    if (!rc) print_summary(o->case_path, d, R, mdl_dem_runner_done(r), cmd_wall_s() - w0);
    mdl_dem_runner_free(&r);
    return rc ? 1 : 0;
}

int cmd_dem(int argc, char **argv)
{
    opts o = {.steps = -1, .end_s = -1};
    const int prc = parse_opts(argc, argv, &o);
    if (prc) return prc < 0 ? 0 : prc;
    mdl_ctx *m = NULL;
    mdl_dem_case *c = NULL;
    mdl_dem_run run;
    if (mdl_ctx_create(&m)) {
        fprintf(stderr, "elevsim dem: out of memory\n");
        return 1;
    }
    int status = open_case(m, &o, &c, &run);
    if (!status) status = run_case(m, &o, mdl_dem_case_get_ctx(c), &run);
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    return status;
}
