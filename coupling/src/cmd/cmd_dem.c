/* elevsim dem <case.yaml> [--duration-s S | --steps N] [--threads N] [--restart file]
 * [-o PREFIX]: a DEM-only run.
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

/* On stdout for --help, on stderr after a usage error; returns 2. */
static int usage(FILE *f)
{
    fprintf(f, "usage: elevsim dem <case.yaml> [-o|--out PREFIX] [--duration-s S | --steps N]\n"
               "                   [--threads N] [--restart FILE] [--help] [--version]\n"
               "  -o, --out P      write the case's outputs under prefix P instead of\n"
               "                   output.prefix (--output P: older spelling)\n"
               "  --duration-s S   run to DEM time S instead of run.duration_s; with --restart\n"
               "                   the run continues from the restart's time to S\n"
               "  --steps N        run N steps instead\n"
               "  --threads N      override run.threads\n"
               "  --restart F      resume from restart file F (written by a run of this case)\n");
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

/* Output writers and their schedules (simulated time of the next write). */
typedef struct {
    dem_io_snap *snap;
    dem_io_partlog *parts;
    dem_io_statelog *state;
    char restart_path[4096];
    double next_snap, next_restart, next_parts, next_state;
} outputs;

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

static int open_outputs(dem_ctx *d, const mdl_dem_run *R, outputs *o)
{
    const double t = dem_ctx_get_time(d);
    o->next_snap = o->next_restart = o->next_parts = o->next_state = INFINITY;
    if (!R->output_prefix) return 0;
    const char *ext = R->log_csv ? "csv" : "h5";
    const int fmt = R->log_csv ? DEM_IO_CSV : DEM_IO_HDF5;
    char path[4096];
    int rc;
    if (R->snapshot_every_s > 0) {
        if ((rc = dem_io_snap_open(d, R->output_prefix, &o->snap))) return rc;
        o->next_snap = t;
    }
    if (R->restart_every_s > 0) {
        snprintf(o->restart_path, sizeof o->restart_path, "%s_restart.h5", R->output_prefix);
        o->next_restart = t + R->restart_every_s;
    }
    if (R->part_loads_every_s > 0 && dem_part_count(d) > 0) {
        snprintf(path, sizeof path, "%s_part_loads.%s", R->output_prefix, ext);
        if ((rc = dem_io_partlog_open(d, path, fmt, dem_part_count(d), &o->parts))) return rc;
        o->next_parts = t;
    }
    if (R->n_log_particles > 0) {
        snprintf(path, sizeof path, "%s_particles.%s", R->output_prefix, ext);
        if ((rc = dem_io_statelog_open(d, path, fmt, R->n_log_particles, R->log_particles,
                                       &o->state)))
            return rc;
        o->next_state = t;
    }
    return 0;
}

/* Write whatever is due at the current time (half a step of slack: t is a sum of dt). */
static int write_due(dem_ctx *d, const mdl_dem_run *R, outputs *o)
{
    const double t = dem_ctx_get_time(d), eps = 0.5 * dem_ctx_get_dt(d);
    int rc;
    if (o->snap && t >= o->next_snap - eps) {
        /* no snapshot of an empty box: ParaView's readers fail on a grid without points */
        if (dem_particle_count(d) > 0 && (rc = dem_io_snap_write(o->snap))) return rc;
        while (o->next_snap <= t + eps) o->next_snap += R->snapshot_every_s;
    }
    if (o->parts && t >= o->next_parts - eps) {
        if ((rc = dem_io_partlog_append_parts(o->parts))) return rc;
        while (o->next_parts <= t + eps) o->next_parts += R->part_loads_every_s;
    }
    if (o->state && t >= o->next_state - eps) {
        if ((rc = dem_io_statelog_append(o->state))) return rc;
        while (o->next_state <= t + eps) o->next_state += R->log_every_s;
    }
    if (o->restart_path[0] && t >= o->next_restart - eps) {
        if ((rc = dem_io_restart_write(d, o->restart_path))) return rc;
        while (o->next_restart <= t + eps) o->next_restart += R->restart_every_s;
    }
    return 0;
}

static int close_outputs(outputs *o)
{
    int rc = 0, r;
    dem_io_snap_close(&o->snap);
    if ((r = dem_io_partlog_close(&o->parts))) rc = r;
    if ((r = dem_io_statelog_close(&o->state))) rc = r;
    return rc;
}

int cmd_dem(int argc, char **argv)
{
    const char *case_path = NULL, *restart = NULL, *prefix = NULL;
    long steps = -1, threads = 0;
    double end_s = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--steps") && i + 1 < argc) {
            if (parse_long(argv[++i], 0, 1000000000000L, &steps)) return usage(stderr);
        } else if (!strcmp(a, "--duration-s") && i + 1 < argc) {
            char *end;
            errno = 0;
            end_s = strtod(argv[++i], &end);
            if (end == argv[i] || *end || errno || !isfinite(end_s) || end_s < 0) {
                fprintf(stderr, "elevsim dem: --duration-s '%s': not a time >= 0\n", argv[i]);
                return 2;
            }
        } else if (!strcmp(a, "--threads") && i + 1 < argc) {
            if (parse_long(argv[++i], 1, 256, &threads)) return usage(stderr);
        } else if (!strcmp(a, "--restart") && i + 1 < argc) {
            restart = argv[++i];
        } else if ((!strcmp(a, "-o") || !strcmp(a, "--out") || !strcmp(a, "--output")) &&
                   i + 1 < argc) {
            if (!strcmp(a, "--output")) cmd_opt_deprecated("elevsim dem", "--output", "--out");
            prefix = argv[++i];
        } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        } else if (a[0] == '-' || case_path) {
            return usage(stderr);
        } else {
            case_path = a;
        }
    }
    if (!case_path) return usage(stderr);

    mdl_ctx *m = NULL;
    mdl_dem_case *c = NULL;
    outputs o;
    memset(&o, 0, sizeof o);
    int status = 1, rc;
    if (mdl_ctx_create(&m)) {
        fprintf(stderr, "elevsim dem: out of memory\n");
        return 1;
    }
    if ((rc = mdl_dem_case_open(m, case_path, &c))) {
        fprintf(stderr, "elevsim dem: %s\n", mdl_ctx_errmsg(m));
        goto done;
    }
    dem_ctx *d = mdl_dem_case_get_ctx(c);
    mdl_dem_run run = *mdl_dem_case_get_run(c);
    const mdl_dem_run *R = &run;
    if (prefix) run.output_prefix = prefix;
    if (end_s >= 0) run.duration_s = end_s;
    if (run.output_prefix && mkdir_for(run.output_prefix)) {
        fprintf(stderr, "elevsim dem: cannot create the directory of output prefix %s: %s\n",
                run.output_prefix, strerror(errno));
        goto done;
    }
    if (threads > 0 && dem_ctx_set_threads(d, (int)threads)) {
        fprintf(stderr, "elevsim dem: --threads: %s\n", dem_ctx_errmsg(d));
        goto done;
    }
    if ((rc = mdl_dem_case_init(m, c))) {
        fprintf(stderr, "elevsim dem: %s\n", mdl_ctx_errmsg(m));
        goto done;
    }
    if (restart && (rc = dem_io_restart_read(d, restart))) {
        fprintf(stderr, "elevsim dem: --restart %s: %s\n", restart, dem_ctx_errmsg(d));
        goto done;
    }
    for (int i = 0; i < dem_insert_count(d); i++) {
        dem_insert_stats st;
        dem_insert_get_stats(d, i, &st);
        if (st.done && st.failed)
            fprintf(stderr, "elevsim dem: warning: %s: insert[%d] placed %ld of %ld particles "
                    "(no room for %ld)\n", case_path, i, st.placed, st.placed + st.failed,
                    st.failed);
    }
    const double dt = dem_ctx_get_dt(d), t0 = dem_ctx_get_time(d);
    long total = steps >= 0 ? steps : (long)ceil((R->duration_s - t0) / dt - 1e-9);
    if (total < 0) total = 0;
    if ((rc = open_outputs(d, R, &o)) || (rc = write_due(d, R, &o))) {
        fprintf(stderr, "elevsim dem: output: %s\n", dem_ctx_errmsg(d));
        goto done;
    }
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
    fprintf(stderr, "elevsim dem: %s: %zu particles%s, %d parts, %d inserters, dt = %.4g s "
            "(%.3g of the Rayleigh step), %ld steps\n", case_path, dem_particle_count(d), cl,
            dem_part_count(d), dem_insert_count(d), dt, dt / dem_ctx_get_rayleigh_dt(d), total);
    const double w0 = cmd_wall_s();
    long done_steps = 0;
    while (done_steps < total) {
        /* chunks end at the next output time, and are short enough for a lively progress line */
        const double t = dem_ctx_get_time(d);
        double next = fmin(fmin(o.next_snap, o.next_restart), fmin(o.next_parts, o.next_state));
        long chunk = 200;
        if (isfinite(next)) {
            long to = (long)ceil((next - t) / dt - 0.5);
            if (to >= 1 && to < chunk) chunk = to;
        }
        if (chunk > total - done_steps) chunk = total - done_steps;
        if ((rc = dem_ctx_step(d, chunk))) {
            fprintf(stderr, "\nelevsim dem: %s: step %lld, t = %g s: %s\n", case_path,
                    (long long)dem_ctx_get_step(d), dem_ctx_get_time(d), dem_ctx_errmsg(d));
            goto done;
        }
        done_steps += chunk;
        if ((rc = write_due(d, R, &o))) {
            fprintf(stderr, "\nelevsim dem: output: %s\n", dem_ctx_errmsg(d));
            goto done;
        }
        const double wall = cmd_wall_s() - w0, rate = wall > 0 ? done_steps / wall : 0;
        char eta[32];
        fmt_eta(rate > 0 ? (total - done_steps) / rate : NAN, eta, sizeof eta);
        cl[0] = '\0';
        if (dem_clump_type_count(d)) {
            clump_counts(d, &nbody, &nmember);
            snprintf(cl, sizeof cl, " (%ld bodies)", nbody);
        }
        cmd_progress(R->progress_every_s, "t = %.4f s of %.4f s | %.3g steps/s | %zu particles%s "
                     "| %ld contacts | ETA %s", dem_ctx_get_time(d), t0 + total * dt, rate,
                     dem_particle_count(d), cl, dem_ctx_get_contacts(d), eta);
    }
    if (isatty(2)) fputc('\n', stderr);
    if (o.restart_path[0] && (rc = dem_io_restart_write(d, o.restart_path))) {
        fprintf(stderr, "elevsim dem: restart: %s\n", dem_ctx_errmsg(d));
        goto done;
    }
    if ((rc = close_outputs(&o))) {
        fprintf(stderr, "elevsim dem: output: %s\n", dem_ctx_errmsg(d));
        goto done;
    }
    const double wall = cmd_wall_s() - w0;
    dem_energy e;
    dem_ctx_get_energy(d, &e);
    double lost_kg;
    long lost = dem_ctx_get_lost(d, &lost_kg);
    printf("case           %s\n", case_path);
    printf("time_s         %.6g (%lld steps of %.4g s)\n", dem_ctx_get_time(d),
           (long long)dem_ctx_get_step(d), dt);
    printf("wall_s         %.3g (%.3g steps/s, %.3g particle-steps/s)\n", wall,
           wall > 0 ? done_steps / wall : 0.0,
           wall > 0 ? (double)done_steps * (double)dem_particle_count(d) / wall : 0.0);
    printf("particles      %zu (lost %ld, %.4g kg)\n", dem_particle_count(d), lost, lost_kg);
    if (dem_clump_type_count(d)) {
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
    status = 0;
done:
    close_outputs(&o);
    mdl_dem_case_close(&c);
    mdl_ctx_free(&m);
    return status;
}
