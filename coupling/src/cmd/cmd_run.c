/* `elevsim run <case.yaml>`: a coupled run of the elevator (docs/coupled-run.md).
 *
 * Opens the coupled case (mdl/elevator.h), builds the drive train from its machine, couples
 * the two (cpl/sim.h), runs to the case's duration with a progress line (simulated time,
 * steps/s, particles, ETA), writes particle snapshots (dem/io.h) and geometry snapshots
 * (cpl/output.h) when the DEM case's output section asks for them, records the drive outputs at
 * every record interval, and ends with a summary (text on stdout, JSON in
 * <prefix>_summary.json), the time series <prefix>_series.csv and PNG plots of power, torque
 * and deflection over time (<prefix>_power.png, _torque.png, _deflection.png); the summary
 * printed on stdout is also written to <prefix>_summary.txt. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


#include <plplot.h>

#include <cpl/output.h>
#include <cpl/sim.h>
#include <cpl/wear_map.h>
#include <dem/diag.h>
#include <dem/dem.h>
#include <dem/io.h>
#include <dem/part.h>
#include <drive/ctx.h>
#include <mdl/elevator.h>

#include "case_setup.h"
#include "cmd.h"
#include "cmd_opts.h"

/* On stdout for --help, on stderr after a usage error. */
static void usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim run <case.yaml> [-o|--out PREFIX] [--duration-s S] [--frequency-Hz F]\n"
            "                   [--speed M_S] [--takeup-force-N N] [--threads N]\n"
            "                   [--exchange-every M] [--record-every S] [--settle-s S]\n"
            "                   [--save-restart FILE] [--restart FILE] [--prescribed M_S]\n"
            "                   [--sheet-flip] [--no-drum-loads] [--no-plots] [--quiet]\n"
            "                   [--help] [--version]\n"
            "  Runs the coupled case (DEM + drive train) and writes the summary (text and\n"
            "  <prefix>_summary.json), <prefix>_series.csv and PNG plots.\n"
            "  -o, --out PREFIX: output prefix (default: the case's output.prefix, else its name).\n"
            "  --duration-s S: machine time to run (default: the DEM case's run.duration_s).\n"
            "  --frequency-Hz F and --speed M_S override the case's drive.frequency_Hz and\n"
            "  drive.initial_speed_m_s (speed sweeps); --prescribed V runs the buckets on the\n"
            "  rigid path at V m/s without the drive (the DEM-alone reference).\n"
            "  --takeup-force-N N overrides the machine's take-up force (coupled take-up sweep).\n"
            "  --threads N: the DEM's OpenMP threads (default: the DEM case's run.threads).\n"
            "  --settle-s S lets the particles settle for S s with the machine parked (buckets\n"
            "  and drums at rest, drive not advanced) before the coupled run; --save-restart\n"
            "  writes the settled DEM state (dem/io.h restart) and --restart starts from such a\n"
            "  file (same DEM case); the run's clock, energy audit and counters start there.\n"
            "  --sheet-flip: mesh contacts follow the closest point to either side of a sheet\n"
            "  (dem_part_set_sheet_side(.., 0); for comparison only).\n"
            "  --no-drum-loads: the particles' torques on the drum parts are not fed to the\n"
            "  drive (for comparison only).\n"
            "  Older spellings --duration, --frequency, --takeup-force, --settle still work\n"
            "  for one release (with a warning). Conventions: docs/command-line.md.\n");
}

/* One record of the time series. */
typedef struct {
    double t, P, T_head, T_mat, T1, T2, F_takeup, u, w_feed, w_max, v, slip_margin;
    double F_fill, F_boot; /* filling resistance below z_ref: up leg, boot (see fill_drag) */
    double D_dem, U_el, resid; /* DEM dissipation and contact elastic energy since the start,
                                * audit residual [J] (where an account goes wrong, and when) */
} rec;

typedef struct {
    rec *r;
    size_t n, cap;
} series;

static int series_push(series *s, const rec *x)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 1024;
        rec *p = realloc(s->r, cap * sizeof *p);
        if (!p) return -1;
        s->r = p, s->cap = cap;
    }
    s->r[s->n++] = *x;
    return 0;
}

/* Bookkeeping of the particles for the summary: which reached the head, which fell back into
 * the boot afterwards (spill), and each bucket's content when it passes the reference height on
 * the up leg (filling factor). */
typedef struct {
    unsigned char *flag; /* by id: 1 reached the head, 2 counted as spilled */
    size_t cap;
    double spilled_kg;
    double *fill_kg;     /* per bucket pass: content mass */
    int *fill_k;
    double *fill_t;      /* per bucket pass: time [s] */
    size_t nfill, capfill;
    double *z_prev;      /* per bucket: attachment z at the previous look */
    double *J_prev;      /* per bucket: impulse (force 3, moment 3) at the previous look */
    double v1_mom, v1_mass; /* particles entering a bucket: sum m (-v_z), sum m (v_1) */
} tracker;

static int track_flags(tracker *tk, int64_t id)
{
    if ((size_t)id < tk->cap) return 0;
    size_t cap = tk->cap ? tk->cap : 4096;
    while (cap <= (size_t)id) cap *= 2;
    unsigned char *p = realloc(tk->flag, cap);
    if (!p) return -1;
    memset(p + tk->cap, 0, cap - tk->cap);
    tk->flag = p, tk->cap = cap;
    return 0;
}

/* Content of bucket k: particles whose centre is inside the bucket's cavity (bucket frame:
 * x outward within [rear wall, projection], |y| < width/2, z within [0, height]). */
static double bucket_content(dem_ctx *d, int part, const mdl_elevator_settings *S,
                             const dem_particle_view *v)
{
    double p[3], R[9];
    dem_part_get_pose(d, part, p, R);
    const double xr = S->cavity_rear_m, xp = S->cavity_reach_m;
    const double hw = S->cavity_half_width_m, hh = S->cavity_height_m;
    const double far2 = xp * xp + hw * hw + hh * hh; /* beyond the cavity's farthest corner */
    double m = 0;
    for (size_t i = 0; i < v->n; i++) {
        const double dx = v->x[i] - p[0], dy = v->y[i] - p[1], dz = v->z[i] - p[2];
        if (dx * dx + dy * dy + dz * dz > far2) continue;
        const double lx = R[0] * dx + R[3] * dy + R[6] * dz; /* R^T (x - p) */
        const double ly = R[1] * dx + R[4] * dy + R[7] * dz;
        const double lz = R[2] * dx + R[5] * dy + R[8] * dz;
        if (lx > xr && lx < xp && fabs(ly) < hw && lz > 0 && lz < hh) m += v->m[i];
    }
    return m;
}

/* Filling resistance [N] over the last record interval dt: for every bucket whose attachment
 * point is below z_ref (boot wrap, the up leg up to z_ref and the lower down leg: where
 * buckets dig or are fed), the particles' power on the bucket against its motion,
 * -(F . v + M_y w) (mean F, M over the interval from the impulse difference), minus the power
 * of lifting the bucket's present content at the bucket's vertical speed, m g v_z, divided by
 * the belt speed: the force along the belt that filling costs beyond the content's weight (the
 * F_s of eq 4.11 for direct flow; the digging force for scooping), split into the up leg
 * (F_up: the fed buckets) and the boot wrap with the lower down leg (F_boot). Also books v_1: the
 * mass-weighted downward speed of particles at the record they are first seen inside the
 * cavity of an up-leg bucket (entry speed, flag bit 4). */
static void fill_drag(tracker *tk, cpl_sim *sim, const mdl_elevator_settings *S,
                      const dem_particle_view *v, double dt, double v_belt, double *F_up,
                      double *F_boot)
{
    *F_up = *F_boot = 0;
    dem_ctx *d = cpl_sim_get_dem(sim);
    drive_ctx *drv = cpl_sim_get_drive(sim);
    const double zref = S->fill_reference_z_m, g = S->gravity_m_s2;
    const int nb = drive_get_n_buckets(drv);
    double Pu = 0, Pb = 0;
    for (int k = 0; k < nb; k++) {
        double J[3], Hm[3], pos[3], vel[3], a, om;
        int part;
        if (cpl_sim_get_bucket_impulse(sim, k, J, Hm) || cpl_sim_get_bucket_part(sim, k, &part))
            return;
        double *jp = tk->J_prev + 6 * k, F[3], M[3];
        for (int q = 0; q < 3; q++) {
            F[q] = (J[q] - jp[q]) / dt, M[q] = (Hm[q] - jp[3 + q]) / dt;
            jp[q] = J[q], jp[3 + q] = Hm[q];
        }
        drive_get_bucket_pose(drv, k, pos, &a, vel, &om);
        if (pos[2] >= zref || dt <= 0) continue;
        double pp[3], R[9];
        const int up = pos[0] < 0 && pos[2] >= 0;
        dem_part_get_pose(d, part, pp, R);
        const double xr = S->cavity_rear_m, xp = S->cavity_reach_m;
        const double hw = S->cavity_half_width_m, hh = S->cavity_height_m;
        const double far2 = xp * xp + hw * hw + hh * hh;
        double m = 0;
        for (size_t i = 0; i < v->n; i++) {
            const double dx = v->x[i] - pp[0], dy = v->y[i] - pp[1], dz = v->z[i] - pp[2];
            if (dx * dx + dy * dy + dz * dz > far2) continue;
            const double lx = R[0] * dx + R[3] * dy + R[6] * dz;
            const double ly = R[1] * dx + R[4] * dy + R[7] * dz;
            const double lz = R[2] * dx + R[5] * dy + R[8] * dz;
            if (!(lx > xr && lx < xp && fabs(ly) < hw && lz > 0 && lz < hh)) continue;
            m += v->m[i];
            unsigned char *f = (size_t)v->id[i] < tk->cap ? &tk->flag[v->id[i]] : NULL;
            if (f && !(*f & 4) && up) {
                *f |= 4;
                tk->v1_mom += v->m[i] * -v->vz[i];
                tk->v1_mass += v->m[i];
            }
        }
        const double Pk = -(F[0] * vel[0] + F[1] * vel[1] + F[2] * vel[2] + M[1] * om) -
                          m * g * vel[2];
        if (up) Pu += Pk; /* up leg: the fed buckets */
        else Pb += Pk;                           /* boot wrap and lower down leg: digging */
    }
    if (fabs(v_belt) > 1e-9) *F_up = Pu / fabs(v_belt), *F_boot = Pb / fabs(v_belt);
}

static void track(tracker *tk, cpl_sim *sim, const mdl_elevator_settings *S, double H, double r)
{
    dem_ctx *d = cpl_sim_get_dem(sim);
    drive_ctx *drv = cpl_sim_get_drive(sim);
    dem_particle_view v;
    dem_particle_get_view(d, &v);
    for (size_t i = 0; i < v.n; i++) {
        if (track_flags(tk, v.id[i])) return;
        unsigned char *f = &tk->flag[v.id[i]];
        const unsigned char st = *f & 3, in = *f & 4; /* bit 4: entered a bucket (fill_drag) */
        /* at the head: within 1.2 r of the head axis height; back in the boot: as low */
        if (st == 0 && v.z[i] > H - 1.2 * r) *f = 1 | in;
        else if (st == 1 && v.z[i] < 1.2 * r && v.x[i] > -S->discharge_x_m) {
            *f = 2 | in;
            tk->spilled_kg += v.m[i];
        }
    }
    /* filling: a bucket crossing z_ref (above the feed) upward on the up leg */
    const double zref = S->fill_reference_z_m;
    const int nb = drive_get_n_buckets(drv);
    for (int k = 0; k < nb; k++) {
        double pos[3];
        drive_get_bucket_pose(drv, k, pos, NULL, NULL, NULL);
        const double z0 = tk->z_prev[k];
        tk->z_prev[k] = pos[2];
        if (!(pos[0] < 0 && z0 < zref && pos[2] >= zref)) continue;
        int part;
        if (cpl_sim_get_bucket_part(sim, k, &part)) continue;
        if (tk->nfill == tk->capfill) {
            size_t cap = tk->capfill ? 2 * tk->capfill : 64;
            double *a = realloc(tk->fill_kg, cap * sizeof *a);
            if (a) tk->fill_kg = a;
            int *b = realloc(tk->fill_k, cap * sizeof *b);
            if (b) tk->fill_k = b;
            double *c = realloc(tk->fill_t, cap * sizeof *c);
            if (c) tk->fill_t = c;
            if (!a || !b || !c) return;
            tk->capfill = cap;
        }
        tk->fill_t[tk->nfill] = cpl_sim_get_time(sim);
        tk->fill_kg[tk->nfill] = bucket_content(d, part, S, &v);
        tk->fill_k[tk->nfill++] = k;
    }
}

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The boot bed at the start of the run: the height of its surface (95th percentile of the
 * centres below the boot drum axis within |x| < half, the casing's flat floor between the
 * slopes) and how
 * deep the buckets' sweep (radius r_sweep about the boot axis, its lowest point at -r_sweep)
 * reaches into it; the mass inside the swept annulus (r_belt .. r_sweep below the axis), what
 * the buckets can scoop in one turn at most. */
static void bed_stats(const dem_particle_view *v, double r_belt, double r_sweep, double half,
                      double *top_z, double *depth, double *swept_kg, double *boot_kg)
{
    double *z = malloc((v->n + 1) * sizeof *z);
    size_t n = 0;
    *swept_kg = *boot_kg = 0;
    for (size_t i = 0; i < v->n; i++) {
        if (v->z[i] >= 0) continue;
        *boot_kg += v->m[i];
        const double d = hypot(v->x[i], v->z[i]);
        if (d > r_belt && d < r_sweep) *swept_kg += v->m[i];
        if (z && fabs(v->x[i]) < half) z[n++] = v->z[i];
    }
    *top_z = NAN;
    if (n) {
        qsort(z, n, sizeof *z, cmp_dbl);
        *top_z = z[(size_t)(0.95 * (n - 1))];
    }
    *depth = *top_z + r_sweep;
    free(z);
}

/* One PNG plot of up to two series against time. */
static void plot(const char *path, const char *title, const char *ylab, const series *s,
                 size_t off1, const char *l1, size_t off2, const char *l2)
{
    if (s->n < 2) return;
    PLFLT *x = malloc(s->n * sizeof *x), *y1 = malloc(s->n * sizeof *y1);
    PLFLT *y2 = malloc(s->n * sizeof *y2);
    if (!x || !y1 || !y2) {
        free(x), free(y1), free(y2);
        return;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < s->n; i++) {
        const char *b = (const char *)&s->r[i];
        x[i] = s->r[i].t;
        y1[i] = *(const double *)(b + off1);
        y2[i] = off2 ? *(const double *)(b + off2) : y1[i];
        lo = fmin(lo, fmin(y1[i], y2[i]));
        hi = fmax(hi, fmax(y1[i], y2[i]));
    }
    if (!(hi > lo)) hi = lo + 1;
    const double pad = 0.05 * (hi - lo);
    plsdev("pngcairo");
    plsfnam(path);
    plscolbg(255, 255, 255);
    plinit();
    plscol0(15, 0, 0, 0); /* colour 15 (white by default) as the black of axes and labels */
    plcol0(15);
    plenv(x[0], x[s->n - 1], lo - pad, hi + pad, 0, 0);
    pllab("time [s]", ylab, title);
    plcol0(1);
    plline((PLINT)s->n, x, y1);
    plptex(x[0] + 0.02 * (x[s->n - 1] - x[0]), hi - pad, 1, 0, 0, l1);
    if (off2) {
        plcol0(9);
        plline((PLINT)s->n, x, y2);
        plptex(x[0] + 0.02 * (x[s->n - 1] - x[0]), hi - 2.5 * pad, 1, 0, 0, l2);
    }
    plend1();
    free(x), free(y1), free(y2);
}

/* Name of DEM part `part` of the coupled case (casing part, drum, bucket k). */
static const char *part_label(const mdl_elevator_settings *S, const cpl_sim *sim, int nb,
                              int part, char *buf, size_t n)
{
    if (part < 0) return "none";
    if (S->casing_first_part >= 0 && part >= S->casing_first_part &&
        part < S->casing_first_part + MDL_CASING_N)
        return mdl_casing_part_name(part - S->casing_first_part);
    if (S->drum_first_part >= 0 && part == S->drum_first_part + MDL_DRUM_BOOT) return "boot drum";
    if (S->drum_first_part >= 0 && part == S->drum_first_part + MDL_DRUM_HEAD) return "head drum";
    int lf = -1, ln = 0;
    cpl_sim_get_leg_parts(sim, &lf, &ln);
    if (lf >= 0 && part >= lf && part < lf + 2 * ln) {
        const int j = part - lf, leg = j / ln, g = j % ln;
        snprintf(buf, n, "%s-leg belt %d of %d", leg ? "down" : "up", g + 1, ln);
        return buf;
    }
    for (int k = 0; k < nb; k++) {
        int p = -1;
        if (!cpl_sim_get_bucket_part(sim, k, &p) && p == part) {
            snprintf(buf, n, "bucket %d", k);
            return buf;
        }
        if (!cpl_sim_get_bucket_backing_part(sim, k, &p) && p == part) {
            snprintf(buf, n, "belt under bucket %d", k);
            return buf;
        }
    }
    snprintf(buf, n, "part %d", part);
    return buf;
}

/* Print the particles lost since *shown (stderr, as they happen). */
static void report_losses(const mdl_elevator_settings *S, const cpl_sim *sim, int nb,
                          dem_ctx *d, double t_off, size_t *shown)
{
    const dem_diag_loss *L;
    size_t n;
    dem_diag_get_losses(d, &L, &n);
    for (; *shown < n; (*shown)++) {
        const dem_diag_loss *l = L + *shown;
        char b[64];
        fprintf(stderr, "\nelevsim run: particle %lld left the domain at t = %.5f s from "
                "(%.4f, %.4f, %.4f) m at (%.3f, %.3f, %.3f) m/s; last touched %s at t = %.5f s\n",
                (long long)l->id, l->t_s - t_off, l->pos_m[0], l->pos_m[1], l->pos_m[2],
                l->vel_m_s[0], l->vel_m_s[1], l->vel_m_s[2],
                part_label(S, sim, nb, l->last_part, b, sizeof b), l->last_part_t_s - t_off);
    }
}

/* `elevsim run`'s own options (cmd_opts.h gives the shared ones) */
enum { OPT_RECORD_EVERY = CMD_OPT_OWN, OPT_TAKEUP_FORCE, OPT_SHEET_FLIP, OPT_NO_DRUM_LOADS };
static const cmd_opt_spec run_opts[] = {
    {{"record-every", required_argument, NULL, OPT_RECORD_EVERY}, 1e-9, 1e3, NULL},
    {{"takeup-force-N", required_argument, NULL, OPT_TAKEUP_FORCE}, 1e-9, 1e7, NULL},
    {{"takeup-force", required_argument, NULL, OPT_TAKEUP_FORCE}, 1e-9, 1e7, "takeup-force-N"},
    {{"sheet-flip", no_argument, NULL, OPT_SHEET_FLIP}, 0, 0, NULL},
    {{"no-drum-loads", no_argument, NULL, OPT_NO_DRUM_LOADS}, 0, 0, NULL},
};

typedef struct {
    double record_every, takeup;
    int sheet_flip, no_drum_loads;
} run_own;

static int run_opt(void *user, int code, double v, const char *text, int argc, char **argv,
                   int *next)
{
    (void)text, (void)argc, (void)argv, (void)next;
    run_own *r = user;
    if (code == OPT_RECORD_EVERY) r->record_every = v;
    else if (code == OPT_TAKEUP_FORCE) r->takeup = v;
    else if (code == OPT_SHEET_FLIP) r->sheet_flip = 1;
    else if (code == OPT_NO_DRUM_LOADS) r->no_drum_loads = 1;
    return 0;
}

int cmd_run(int argc, char **argv)
{
    cmd_coupled_opts o;
    run_own own = {.record_every = 1e-3};
    const int prc = cmd_coupled_parse("elevsim run", argc, argv, run_opts,
                                      (int)(sizeof run_opts / sizeof *run_opts), run_opt, &own, &o);
    if (prc) {
        usage(prc == 1 ? stdout : stderr);
        return prc == 1 ? 0 : 2;
    }
    const char *case_path = o.case_path;
    const double record_every = own.record_every;
    const int plots = o.plots, quiet = o.quiet;
    cmd_coupled c;
    if (cmd_coupled_open("elevsim run", &o, own.takeup, own.no_drum_loads, &c)) return 1;
    const mdl_elevator_settings *S = c.S;
    const drive_params *P = &c.P;
    const double duration = c.duration_s, f_Hz = c.f_Hz;
    const char *prefix = c.prefix;
    drive_ctx *drv = c.drv;
    const cpl_settings cs = c.cs;
    dem_ctx *d = c.d;
    cpl_sim *sim = c.sim;
    int rc = 0;
    for (int k = 0; own.sheet_flip && k < dem_part_count(d); k++) { /* the contact before the fix */
        int shape = -1;
        if (!dem_part_get_shape(d, k, &shape) && shape == DEM_PART_TRIMESH)
            dem_part_set_sheet_side(d, k, 0);
    }
    if (cmd_case_bed("elevsim run", case_path, sim, o.restart_in, o.settle_s, o.restart_out, quiet))
        rc = 1;
    dem_io_snap *snap = NULL;
    cpl_geom_out *geo = NULL;
    const double snap_every = S->run->snapshot_every_s;
    if (!rc && snap_every > 0 && (dem_io_snap_open(d, prefix, &snap) ||
                           cpl_geom_open(sim, prefix, 160, &geo))) {
        fprintf(stderr, "elevsim run: output %s: %s\n", prefix, dem_ctx_errmsg(d));
        rc = 1;
    }
    if (snap && cmd_write_paraview_state("elevsim run", d, prefix)) rc = 1;
    const double dt = dem_ctx_get_dt(d), H = P->head_height_m, r = P->drum_radius_m;
    const int nb = drive_get_n_buckets(drv);
    if (!quiet)
        fprintf(stderr, "elevsim run %s: %zu particles, %d buckets, dt = %.3g s, exchange every "
                "%d steps, %.3f s at %.1f Hz%s\n", S->name, dem_particle_count(d), nb, dt,
                cs.exchange_every, duration, f_Hz,
                S->G_scale != 1 ? " (particle stiffness scaled, see summary)" : "");
    double bed_top = NAN, bed_depth = NAN, bed_swept = 0, bed_kg = 0;
    const double r_sweep = hypot(r + S->cavity_reach_m, S->cavity_height_m);
    if (!rc) {
        dem_particle_view pv;
        dem_particle_get_view(d, &pv);
        bed_stats(&pv, r, r_sweep, S->boot_half_m, &bed_top, &bed_depth, &bed_swept, &bed_kg);
    }
    series ser = {0};
    tracker tk = {0};
    tk.z_prev = calloc((size_t)nb, sizeof *tk.z_prev);
    tk.J_prev = calloc(6 * (size_t)nb, sizeof *tk.J_prev);
    if (!tk.z_prev || !tk.J_prev) rc = 1;
    for (int k = 0; k < nb && tk.z_prev; k++) {
        double pos[3];
        drive_get_bucket_pose(drv, k, pos, NULL, NULL, NULL);
        tk.z_prev[k] = pos[2];
    }
    size_t losses_shown = 0;
    dem_energy de0;
    dem_ctx_get_energy(d, &de0); /* elastic energy held in the contacts at the start */
    /* the diagnostics run on the DEM's clock, which a restart or settling starts late */
    const double t_off = dem_ctx_get_time(d) - cpl_sim_get_time(sim);
    double bw_prev = 0, next_snap = 0, t = cpl_sim_get_time(sim);
    const double wall0 = cmd_wall_s();
    const int64_t step0 = dem_ctx_get_step(d);
    while (!rc && t < duration - 0.5 * dt) {
        if (snap && t >= next_snap - 0.5 * dt) {
            /* particles and machine together, from the first particle on: ParaView's readers
             * fail on a grid without points, and the two series keep the same times */
            const int any = dem_particle_count(d) > 0;
            if ((any && (dem_io_snap_write(snap) || cpl_geom_write(geo))) ||
                ((S->wear_buckets || S->wear_casing) && dem_io_wear_write(d, prefix))) {
                fprintf(stderr, "elevsim run: snapshot: %s %s\n", dem_ctx_errmsg(d),
                        cpl_geom_errmsg(geo));
                rc = 1;
                break;
            }
            next_snap = cmd_next_due(0, snap_every, t, 0.5 * dt);
        }
        double t1 = fmin(duration, t + record_every);
        if (cpl_sim_advance_to(sim, t1)) {
            fprintf(stderr, "\nelevsim run: t = %.6f s: %s\n", t, cpl_sim_errmsg(sim));
            rc = 1;
            break;
        }
        const double tn = cpl_sim_get_time(sim);
        if (tn <= t) { /* the interval does not fit: one more exchange */
            if (cpl_sim_advance_to(sim, t + cs.exchange_every * dt)) {
                rc = 1;
                break;
            }
        }
        const double tprev = t;
        t = cpl_sim_get_time(sim);
        drive_outputs o;
        drive_get_outputs(drv, &o);
        cpl_energy e;
        cpl_sim_get_energy(sim, &e);
        double wf = 0;
        drive_get_deflection(drv, 0, S->feed_height_m, &wf);
        /* head-shaft torque due to the material: the buckets' power on the particles over the
         * record interval, referred to the head drum speed */
        const double Pm = (e.bucket_work_J - bw_prev) / (t - tprev);
        bw_prev = e.bucket_work_J;
        rec x = {t, o.power_W, o.head_shaft_torque_N_m,
                 fabs(o.head_speed_rad_s) > 1e-9 ? Pm / o.head_speed_rad_s : 0, o.tension_tight_N,
                 o.tension_slack_N, o.takeup_force_N, o.takeup_travel_m, wf, o.deflection_max_m,
                 o.belt_speed_m_s, o.slip_margin, 0, 0, e.dissipated_dem_J, 0, e.residual_J};
        {
            dem_energy du;
            dem_ctx_get_energy(d, &du);
            x.U_el = du.elastic_J;
        }
        if (cs.prescribed_speed_m_s > 0) x.v = cs.prescribed_speed_m_s;
        track(&tk, sim, S, H, r);
        {
            dem_particle_view pv;
            dem_particle_get_view(d, &pv);
            fill_drag(&tk, sim, S, &pv, t - tprev, x.v, &x.F_fill, &x.F_boot);
        }
        if (series_push(&ser, &x)) {
            rc = 1;
            break;
        }
        const double wall = cmd_wall_s() - wall0;
        const double sps = (double)(dem_ctx_get_step(d) - step0) / fmax(wall, 1e-9);
        const double eta = wall / fmax(t, 1e-12) * (duration - t);
        if (!quiet) {
            dem_diag_contacts dc;
            dem_diag_get_contacts(d, &dc);
            report_losses(S, sim, nb, d, t_off, &losses_shown);
            char pl[64];
            cmd_progress(10.0, "t = %.4f s of %.3f s | %.3g steps/s | %zu particles, %ld lost | "
                         "P = %.1f W | audit %.3g J | overlap/R max %.3f part (%s, t = %.4f s), "
                         "%.3f pair | ETA %.0f s", t, duration, sps, dem_particle_count(d),
                         dem_ctx_get_lost(d, NULL), o.power_W, e.residual_J, dc.part_overlap_R,
                         part_label(S, sim, nb, dc.part, pl, sizeof pl), dc.part_t_s - t_off,
                         dc.pair_overlap_R, eta);
        }
    }
    if (!quiet) fprintf(stderr, "\n");
    if (!rc && snap && dem_particle_count(d) > 0 &&
        (dem_io_snap_write(snap) || cpl_geom_write(geo)))
        rc = 1;
    if (!rc && ser.n == 0) {
        fprintf(stderr, "elevsim run: %s: nothing simulated (t = %.6g s, duration %.6g s)\n",
                S->name, t, duration);
        rc = 1;
    }
    /* A failed run prints and writes no summary (text or JSON): its numbers would describe a
     * run that did not happen (and hold inf where nothing was recorded). */
    if (rc) goto out;
    const double wall = cmd_wall_s() - wall0;

    /* summary */
    cpl_energy e;
    cpl_sim_get_energy(sim, &e);
    cpl_timing tm;
    cpl_sim_get_timing(sim, &tm);
    double Pmean = 0, Ppk = -INFINITY, Tmean = 0, Tpk = -INFINITY, Tm = 0, Tmin = INFINITY,
           Tmax = -INFINITY, umin = INFINITY, umax = -INFINITY, wfmax = 0, wmax = 0, vmean = 0,
           smin = INFINITY, Ffill = 0, Fboot = 0;
    /* means over the second half (the first is start-up and filling) */
    size_t i0 = ser.n / 2, nh = ser.n - i0;
    for (size_t i = 0; i < ser.n; i++) {
        const rec *q = &ser.r[i];
        if (i >= i0) {
            Pmean += q->P / nh, Tmean += q->T_head / nh, Tm += q->T_mat / nh, vmean += q->v / nh;
            Ffill += q->F_fill / nh, Fboot += q->F_boot / nh;
        }
        Ppk = fmax(Ppk, q->P), Tpk = fmax(Tpk, q->T_head);
        Tmin = fmin(Tmin, fmin(q->T1, q->T2)), Tmax = fmax(Tmax, fmax(q->T1, q->T2));
        umin = fmin(umin, q->u), umax = fmax(umax, q->u);
        if (fabs(q->w_feed) > fabs(wfmax)) wfmax = q->w_feed;
        if (fabs(q->w_max) > fabs(wmax)) wmax = q->w_max;
        smin = fmin(smin, q->slip_margin);
    }
    double lost_kg = 0;
    long lost = dem_ctx_get_lost(d, &lost_kg);
    const double Qh = t > 0 ? lost_kg / t * 3.6 : 0; /* t/h */
    const double rho_bulk = S->bulk_density_kg_m3; /* of the fed material (the case's) */
    double kphi = 0;
    size_t nk = 0;
    /* over the passes of the second half, as the other means (the first passes come before the
     * feed reaches the buckets, or while a bed is still being dug into) */
    for (size_t i = 0; i < tk.nfill; i++)
        if (S->bucket_cavity_m3 > 0 && tk.fill_t[i] >= 0.5 * t)
            kphi += tk.fill_kg[i] / (rho_bulk * S->bucket_cavity_m3), nk++;
    if (nk) kphi /= nk;
    /* eq 4.11 with the run's own content and entry speed: F_s = m_b (v_1 + v) v / t_k, where
     * m_b = V_k k_phi rho_v is the mean content per bucket pass (measured at z_ref, no packing
     * assumption) and v_1 the mass-weighted entry speed of the particles into the buckets */
    double mb = 0;
    size_t nmb = 0;
    for (size_t i = 0; i < tk.nfill; i++)
        if (tk.fill_t[i] >= 0.5 * t) mb += tk.fill_kg[i], nmb++;
    if (nmb) mb /= nmb;
    const double v1 = tk.v1_mass > 0 ? tk.v1_mom / tk.v1_mass : 0;
    const double tkp = (2 * H + 2 * M_PI * r) / nb;
    const double F411 = mb * (v1 + fabs(vmean)) * fabs(vmean) / tkp;
    const double hours = wall / 3600;
    /* the summary: on stdout and in <prefix>_summary.txt (the same text) */
    char *sum_text = NULL;
    size_t sum_len = 0;
    FILE *sum = open_memstream(&sum_text, &sum_len);
    if (!sum) sum = stdout;
    fprintf(sum, "== elevsim run %s: %.4f s simulated in %.1f s wall (%.3g simulated s per wall hour)\n",
           S->name, t, wall, hours > 0 ? t / hours : 0);
    if (S->G_scale != 1)
        fprintf(sum, "   particle shear modulus scaled by %g for the time step (stated in the case)\n",
               S->G_scale);
    fprintf(sum, "   %zu particles now, %ld discharged (%.4f kg), %.4f kg spilled back to the boot\n",
           dem_particle_count(d), lost, lost_kg, tk.spilled_kg);
    if (bed_kg > 0)
        fprintf(sum, "   boot bed at the start: %.3f kg below the boot axis, surface z = %.4f m; the "
               "buckets' sweep (radius %.4f m) reaches %.1f mm into it; %.3f kg inside the swept "
               "annulus\n", bed_kg, bed_top, r_sweep, 1e3 * bed_depth, bed_swept);
    fprintf(sum, "   electric power: mean %.2f W (second half), peak %.2f W\n", Pmean, Ppk);
    fprintf(sum, "   head-shaft torque: mean %.3f N m, peak %.3f N m; due to the material %.4f N m\n",
           Tmean, Tpk, Tm);
    fprintf(sum, "   belt tension range %.1f .. %.1f N; take-up travel %.3g .. %.3g mm; min slip "
           "margin %.3f\n", Tmin, Tmax, 1e3 * umin, 1e3 * umax, smin);
    fprintf(sum, "   up-leg deflection: max %.3g mm, at feed height %.2f m %.3g mm\n", 1e3 * wmax,
           S->feed_height_m, 1e3 * wfmax);
    fprintf(sum, "   belt speed %.4f m/s; throughput Q_h %.4g t/h; mean filling factor k_phi %.3f over "
           "%zu bucket passes of the second half (bulk density %.0f kg/m3 assumed)\n", vmean, Qh, kphi, nk,
           rho_bulk);
    if (S->capacity_t_h > 0)
        fprintf(sum, "   duty: fed %.4g t/h; full buckets carry %.4g t/h at %.3g m/s (filling factor of "
               "the feed %.3f)\n", S->feed_t_h, S->capacity_t_h, S->duty_speed_m_s,
               S->feed_t_h / S->capacity_t_h);
    fprintf(sum, "   filling resistance (mean, second half): up leg below z = %.2f m %.4g N, boot and "
           "lower down leg %.4g N; eq 4.11 with the run's content %.4g kg per bucket and entry "
           "speed v_1 = %.3g m/s: %.4g N\n",
           S->fill_reference_z_m, Ffill, Fboot, mb, v1, F411);
    fprintf(sum, "   energy audit [J]: electric in %.6g + inserted %.4g%s = "
           "d(stored drive) %.6g + "
           "d(stored particles) %.4g + dissipated drive %.6g + dissipated DEM %.4g + carried out "
           "%.4g; residual %.3g J (%.3g %%); exchange error %.3g J of bucket work %.4g J, drum "
           "work %.4g J and belt-leg work %.4g J (%s; after the exchange's energy correction, "
           "whose work was %.3g J)\n",
           e.electric_in_J, e.inserted_J, e.drum_work_is_input ? " + drum and leg work" : "",
           e.d_stored_drive_J,
           e.d_stored_particles_J, e.dissipated_drive_J, e.dissipated_dem_J, e.carried_out_J,
           e.residual_J, 100 * e.relative, e.exchange_J, e.bucket_work_J, e.drum_work_J,
           e.leg_work_J,
           e.drum_work_is_input ? "drum and leg loads not fed to the drive: an input"
                                : "drum and leg loads fed to the drive",
           e.exchange_correction_J);
    fprintf(sum, "   drive losses [J]: motor %.5g, gear %.5g, belt damping %.5g, belt-drum slip %.5g, "
           "effects %.5g, take-up stop %.5g\n",
           e.drive_loss.motor_J, e.drive_loss.gear_J, e.drive_loss.belt_damping_J,
           e.drive_loss.slip_J, e.drive_loss.effects_J, e.drive_loss.stop_J);
    dem_diag_contacts dc;
    dem_diag_get_contacts(d, &dc);
    dem_energy de1;
    dem_ctx_get_energy(d, &de1);
    char lb0[64];
    fprintf(sum, "   elastic energy held in the contacts: %.4g J at the start, %.4g J at the end (part of "
           "d(stored particles)): sphere-sphere %.4g J, sphere-part %.4g J, most on %s (%.4g J)\n",
           de0.elastic_J, de1.elastic_J, dc.pair_elastic_J, dc.part_elastic_J,
           part_label(S, sim, nb, dc.part_elastic_max_part, lb0, sizeof lb0),
           dc.part_elastic_max_J);
    const dem_diag_loss *L = NULL;
    size_t nL = 0;
    dem_diag_get_losses(d, &L, &nL);
    char lb[64];
    fprintf(sum, "   deepest contacts: sphere-part overlap %.4f R (%s, sphere %lld, t = %.5f s, at "
           "(%.4f, %.4f, %.4f) m); sphere-sphere %.4f R (spheres %lld, %lld, t = %.5f s, at "
           "(%.4f, %.4f, %.4f) m); contact-steps with a centre behind a sheet %ld\n",
           dc.part_overlap_R, part_label(S, sim, nb, dc.part, lb, sizeof lb),
           (long long)dc.part_id, dc.part_t_s - t_off, dc.part_pos_m[0], dc.part_pos_m[1],
           dc.part_pos_m[2], dc.pair_overlap_R, (long long)dc.pair_id[0],
           (long long)dc.pair_id[1], dc.pair_t_s - t_off, dc.pair_pos_m[0], dc.pair_pos_m[1],
           dc.pair_pos_m[2], dc.behind_steps);
    if (dc.behind_steps > 0)
        fprintf(sum, "   first centre behind a sheet: sphere %lld on %s at t = %.5f s, (%.4f, %.4f, "
               "%.4f) m\n", (long long)dc.behind_first_id,
               part_label(S, sim, nb, dc.behind_first_part, lb, sizeof lb),
               dc.behind_first_t_s - t_off,
               dc.behind_first_pos_m[0], dc.behind_first_pos_m[1], dc.behind_first_pos_m[2]);
    for (size_t k = 0; k < nL; k++)
        fprintf(sum, "   lost: particle %lld at t = %.5f s from (%.4f, %.4f, %.4f) m at (%.3f, %.3f, "
               "%.3f) m/s, last touched %s at t = %.5f s\n", (long long)L[k].id,
               L[k].t_s - t_off, L[k].pos_m[0], L[k].pos_m[1], L[k].pos_m[2], L[k].vel_m_s[0],
               L[k].vel_m_s[1], L[k].vel_m_s[2],
               part_label(S, sim, nb, L[k].last_part, lb, sizeof lb), L[k].last_part_t_s - t_off);
    fprintf(sum, "   wall time: DEM %.1f s, drive %.1f s, exchange %.2f s (%ld exchanges, %ld DEM steps, "
           "%ld neighbour-list builds)\n", tm.dem_s, tm.drive_s, tm.exchange_s, tm.n_exchanges,
           tm.n_dem_steps, dem_ctx_get_rebuilds(d));
    fprintf(sum, "   CPU time: DEM %.1f s, drive %.1f s, exchange %.2f s: coupling cost (drive + "
           "exchange) / DEM = %.1f %%\n", tm.dem_cpu_s, tm.drive_cpu_s, tm.exchange_cpu_s,
           tm.dem_cpu_s > 0 ? 100 * (tm.drive_cpu_s + tm.exchange_cpu_s) / tm.dem_cpu_s : 0);
    fprintf(sum, "   CPU time of the whole loop %.2f s (measured; the split above is estimated from "
           "sampled intervals)%s\n", tm.total_cpu_s,
           tm.dem_settle_cpu_s > 0 ? "; settling not included" : "");
    if (sum != stdout) {
        fclose(sum);
        fputs(sum_text, stdout);
    }
    char path[2200], name_js[2048];
    snprintf(path, sizeof path, "%s_summary.txt", prefix);
    if (!sum_text) {
        fprintf(stderr, "elevsim run: %s: out of memory\n", path);
        rc = 1;
    } else if (cmd_write_atomic("elevsim run", d, path, sum_text, sum_len, 0)) {
        rc = 1;
    }
    free(sum_text);
    snprintf(path, sizeof path, "%s_summary.json", prefix);
    char *jbuf = NULL;
    size_t jlen = 0;
    FILE *js = open_memstream(&jbuf, &jlen);
    if (js) {
        fprintf(js, "{\n  \"case\": \"%s\",\n  \"simulated_s\": %.9g,\n  \"wall_s\": %.6g,\n"
                "  \"simulated_s_per_wall_hour\": %.6g,\n  \"G_scale\": %g,\n"
                "  \"exchange_every\": %d,\n  \"dt_s\": %.6g,\n"
                "  \"particles\": %zu,\n  \"discharged\": %ld,\n  \"discharged_kg\": %.6g,\n"
                "  \"spilled_back_kg\": %.6g,\n  \"power_mean_W\": %.6g,\n  \"power_peak_W\": %.6g,\n"
                "  \"head_torque_mean_N_m\": %.6g,\n  \"head_torque_peak_N_m\": %.6g,\n"
                "  \"head_torque_material_N_m\": %.6g,\n  \"tension_min_N\": %.6g,\n"
                "  \"tension_max_N\": %.6g,\n  \"takeup_travel_min_m\": %.6g,\n"
                "  \"takeup_travel_max_m\": %.6g,\n  \"slip_margin_min\": %.6g,\n"
                "  \"deflection_max_m\": %.6g,\n  \"deflection_feed_m\": %.6g,\n"
                "  \"feed_height_m\": %.6g,\n  \"belt_speed_m_s\": %.6g,\n"
                "  \"throughput_t_h\": %.6g,\n  \"filling_factor_mean\": %.6g,\n"
                "  \"fill_resistance_N\": %.6g,\n  \"boot_resistance_N\": %.6g,\n"
                "  \"content_per_bucket_kg\": %.6g,\n"
                "  \"entry_speed_v1_m_s\": %.6g,\n  \"eq_4_11_drag_N\": %.6g,\n"
                "  \"bucket_pitch_m\": %.6g,\n  \"settle_s\": %.6g,\n"
                "  \"bed_kg\": %.6g,\n  \"bed_surface_z_m\": %.6g,\n  \"dig_depth_m\": %.6g,\n"
                "  \"bed_swept_kg\": %.6g,\n"
                "  \"feed_t_h\": %.6g,\n  \"capacity_t_h\": %.6g,\n  \"bulk_density_kg_m3\": %.6g,\n"
                "  \"filling_factor\": [",
                cmd_json_escape(S->name, name_js, sizeof name_js), t, wall,
                hours > 0 ? t / hours : 0, S->G_scale, cs.exchange_every, dt,
                dem_particle_count(d), lost, lost_kg, tk.spilled_kg, Pmean, Ppk, Tmean, Tpk, Tm,
                Tmin, Tmax, umin, umax, smin, wmax, wfmax, S->feed_height_m, vmean, Qh, kphi,
                Ffill, Fboot, mb, v1, F411, tkp, o.restart_in ? -1.0 : o.settle_s, bed_kg,
                bed_kg > 0 ? bed_top : 0, bed_kg > 0 ? bed_depth : 0, bed_swept, S->feed_t_h,
                S->capacity_t_h, rho_bulk);
        for (size_t i = 0; i < tk.nfill; i++)
            fprintf(js, "%s{\"bucket\": %d, \"time_s\": %.6g, \"mass_kg\": %.6g, \"k_phi\": %.6g}",
                    i ? ", " : "", tk.fill_k[i], tk.fill_t[i], tk.fill_kg[i],
                    S->bucket_cavity_m3 > 0 ? tk.fill_kg[i] / (rho_bulk * S->bucket_cavity_m3) : 0);
        fprintf(js, "],\n  \"energy_J\": {\"electric_in\": %.9g, \"inserted\": %.9g, "
                "\"drum_work\": %.9g, \"leg_work\": %.9g, "
                "\"d_stored_drive\": %.9g, \"d_stored_particles\": %.9g, \"dissipated_drive\": "
                "%.9g, \"dissipated_dem\": %.9g, \"carried_out\": %.9g, \"bucket_work\": %.9g, "
                "\"load_work\": %.9g, \"exchange\": %.9g, \"residual\": %.9g, \"relative\": "
                "%.6g, \"exchange_correction\": %.9g, \"drum_work_is_input\": %s},\n",
                e.electric_in_J, e.inserted_J, e.drum_work_J, e.leg_work_J, e.d_stored_drive_J,
                e.d_stored_particles_J, e.dissipated_drive_J, e.dissipated_dem_J, e.carried_out_J,
                e.bucket_work_J,
                e.load_work_J, e.exchange_J, e.residual_J, e.relative, e.exchange_correction_J,
                e.drum_work_is_input ? "true" : "false");
        fprintf(js, "  \"drive_loss_J\": {\"motor\": %.9g, \"gear\": %.9g, "
                "\"belt_damping\": %.9g, \"slip\": %.9g, \"effects\": %.9g, "
                "\"stop\": %.9g},\n",
                e.drive_loss.motor_J, e.drive_loss.gear_J, e.drive_loss.belt_damping_J,
                e.drive_loss.slip_J, e.drive_loss.effects_J, e.drive_loss.stop_J);
        fprintf(js, "  \"deepest_part_contact\": {\"overlap_R\": %.6g, \"part\": \"%s\", "
                "\"sphere\": %lld, \"time_s\": %.9g, \"point_m\": [%.6g, %.6g, %.6g]},\n"
                "  \"deepest_pair_contact\": {\"overlap_R\": %.6g, \"spheres\": [%lld, %lld], "
                "\"time_s\": %.9g, \"point_m\": [%.6g, %.6g, %.6g]},\n"
                "  \"behind_sheet_contact_steps\": %ld,\n"
                "  \"contact_elastic_J\": {\"start\": %.9g, \"end\": %.9g, \"pair\": %.9g, "
                "\"part\": %.9g, \"most_on\": \"%s\", \"most_on_J\": %.9g},\n"
                "  \"lost_particles\": [",
                dc.part_overlap_R, part_label(S, sim, nb, dc.part, lb, sizeof lb),
                (long long)dc.part_id, dc.part_t_s - t_off, dc.part_pos_m[0], dc.part_pos_m[1],
                dc.part_pos_m[2], dc.pair_overlap_R, (long long)dc.pair_id[0],
                (long long)dc.pair_id[1], dc.pair_t_s - t_off, dc.pair_pos_m[0], dc.pair_pos_m[1],
                dc.pair_pos_m[2], dc.behind_steps, de0.elastic_J, de1.elastic_J,
                dc.pair_elastic_J, dc.part_elastic_J,
                part_label(S, sim, nb, dc.part_elastic_max_part, lb0, sizeof lb0),
                dc.part_elastic_max_J);
        for (size_t k = 0; k < nL; k++) { /* a particle that left unwatched: id -1, zeros */
            double xv[6];
            for (int q = 0; q < 3; q++) {
                xv[q] = isfinite(L[k].pos_m[q]) ? L[k].pos_m[q] : 0.0;
                xv[3 + q] = isfinite(L[k].vel_m_s[q]) ? L[k].vel_m_s[q] : 0.0;
            }
            fprintf(js, "%s\n    {\"id\": %lld, \"time_s\": %.9g, \"position_m\": [%.6g, %.6g, "
                    "%.6g], \"velocity_m_s\": [%.6g, %.6g, %.6g], \"last_part\": \"%s\", "
                    "\"last_part_time_s\": %.9g}", k ? "," : "", (long long)L[k].id,
                    L[k].t_s - t_off,
                    xv[0], xv[1], xv[2], xv[3], xv[4], xv[5],
                    part_label(S, sim, nb, L[k].last_part, lb, sizeof lb),
                    isfinite(L[k].last_part_t_s) ? L[k].last_part_t_s - t_off : -1.0);
        }
        fprintf(js, "],\n  \"wall_s_split\": {\"dem\": %.6g, \"drive\": %.6g, \"exchange\": "
                "%.6g},\n  \"cpu_s_split\": {\"dem\": %.6g, \"drive\": %.6g, \"exchange\": "
                "%.6g},\n  \"cpu_s_loop\": %.6g,\n  \"wall_s_loop\": %.6g\n}\n",
                tm.dem_s, tm.drive_s,
                tm.exchange_s, tm.dem_cpu_s, tm.drive_cpu_s, tm.exchange_cpu_s, tm.total_cpu_s,
                tm.total_s);
        if (fclose(js) || cmd_write_atomic("elevsim run", d, path, jbuf, jlen, 1)) rc = 1;
    } else {
        fprintf(stderr, "elevsim run: %s: out of memory\n", path);
        rc = 1;
    }
    free(jbuf);
    snprintf(path, sizeof path, "%s_series.csv", prefix);
    char *cbuf = NULL;
    size_t clen = 0;
    FILE *cv = open_memstream(&cbuf, &clen);
    if (!cv) {
        fprintf(stderr, "elevsim run: %s: out of memory\n", path);
        rc = 1;
    } else {
        fprintf(cv, "time_s,power_W,head_torque_N_m,material_torque_N_m,tension_tight_N,"
                    "tension_slack_N,takeup_force_N,takeup_travel_m,deflection_feed_m,"
                    "deflection_max_m,belt_speed_m_s,slip_margin,fill_resistance_N,"
                    "boot_resistance_N,dissipated_dem_J,contact_elastic_J,audit_residual_J\n");
        for (size_t i = 0; i < ser.n; i++) {
            const rec *q = &ser.r[i];
            fprintf(cv, "%.9g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                        "%.6g,%.6g,%.6g\n",
                    q->t, q->P, q->T_head, q->T_mat, q->T1, q->T2, q->F_takeup, q->u, q->w_feed,
                    q->w_max, q->v, q->slip_margin, q->F_fill, q->F_boot, q->D_dem, q->U_el,
                    q->resid);
        }
        if (fclose(cv) || cmd_write_atomic("elevsim run", d, path, cbuf, clen, 0)) rc = 1;
    }
    free(cbuf);
    if (plots && ser.n > 1) {
        snprintf(path, sizeof path, "%s_power.png", prefix);
        plot(path, "electric input power", "P [W]", &ser, offsetof(rec, P), "P", 0, NULL);
        snprintf(path, sizeof path, "%s_torque.png", prefix);
        plot(path, "head-shaft torque", "T [N m]", &ser, offsetof(rec, T_head), "total",
             offsetof(rec, T_mat), "material");
        snprintf(path, sizeof path, "%s_deflection.png", prefix);
        plot(path, "up-leg deflection", "w [m]", &ser, offsetof(rec, w_max), "max",
             offsetof(rec, w_feed), "at feed height");
    }
    { /* wear: the account at the end and the bucket wear map (cpl/wear_map.h) */
        char we[512];
        if (cpl_wear_run_output(sim, S->wear_buckets, S->bucket_vert, S->bucket_nv,
                                S->bucket_tri, S->bucket_nt, prefix, plots, NULL, we,
                                sizeof we)) {
            fprintf(stderr, "elevsim run: %s\n", we);
            rc = 1;
        } else if (S->wear_buckets || S->wear_casing)
            printf("   wear: %s_wear.h5/.xdmf%s%s\n", prefix,
                   S->wear_buckets ? ", _wear_regions.csv/.json, _wear_triangles.csv" : "",
                   S->wear_buckets && plots ? ", _wear_map.png" : "");
    }
    printf("   outputs: %s_summary.txt, %s_summary.json, %s_series.csv%s%s\n", prefix, prefix, prefix,
           plots ? ", _power/_torque/_deflection.png" : "",
           snap ? ", particle and geometry snapshots (.xdmf), ParaView state _paraview.py" : "");
out:
    free(ser.r);
    free(tk.flag), free(tk.fill_kg), free(tk.fill_k), free(tk.fill_t);
    free(tk.z_prev), free(tk.J_prev);
    dem_io_snap_close(&snap);
    cpl_geom_close(&geo);
    cmd_coupled_close(&c);
    return rc ? 1 : 0;
}
