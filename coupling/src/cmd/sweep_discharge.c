/* `elevsim sweep discharge`: the book's single-bucket discharge test (ch. 8-10) over the speeds
 * of Table 8.1, coupled runs observed by cpl/discharge.h. Per speed (and gravity preset): start
 * and end angle, 10/50/90 % mass points, discharge time, regime from the flow and from the pole
 * method, eq 4.8, mass into the chute and back down the shafts. Writes
 *   <out>/discharge-sweep.csv, discharge-sweep.json, discharge-angles-<g>.png (with the
 *   pole-method boundaries), discharge-mass-<g>.png; per speed throw-<g>-<v>.csv (centre of
 *   mass and spread of the thrown spheres every look); with --field: per speed the speed field (CSV and HDF5,
 *   windows CSV) and PNG pictures of the head at the chosen angles; with --trace: per speed
 *   trace-<g>-<v>.csv, the bucket's motion and the bed's agitation every look (docs/analyses.md). */
#include "sweep_discharge.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <sys/stat.h>

#include <plplot/plplot.h>

#include <cpl/discharge.h>
#include <cpl/sim.h>
#include <dem/dem.h>
#include <dem/particle.h>
#include <drive/ctx.h>
#include <mdl/elevator.h>

#include "case_setup.h"
#include "plot.h"
#include "cmd.h"
#include "cmd_opts.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Table 8.1: converter frequency and measured belt speed */
static const double TAB_F[17] = {20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70, 75, 80, 85, 90, 95, 100};
static const double TAB_V[17] = {0.39, 0.49, 0.59, 0.69, 0.79, 0.89, 0.99, 1.09, 1.19,
                                 1.29, 1.38, 1.48, 1.58, 1.68, 1.78, 1.87, 1.97};

/* The book's observed regime at belt speed v (ch. 10): gravity 0.39-0.69, mixed 0.79,
 * centrifugal 0.89-1.97 m/s; between the measured speeds the boundary is put halfway. */
int sweep_discharge_book_regime(double v)
{
    return v < 0.74 ? CPL_REGIME_GRAVITY : v < 0.84 ? CPL_REGIME_MIXED : CPL_REGIME_CENTRIFUGAL;
}

typedef struct {
    double f, v, g;
    const char *gname;
    cpl_discharge_result r;
    double wall_s, cpu_s, sim_s;
    double drum_radius_m; /* the machine's (0 when replotted from a CSV) */
    int ok;
} point;

/* On stdout for --help, on stderr after a usage error. */
static void usage(FILE *f)
{
    fprintf(f,
            "usage: elevsim sweep discharge [--case FILE] [--speeds all|3|V,V,...] [--bucket K]\n"
            "         [--gravity earth|mars|moon|all|LIST] [-o|--out DIR] [--field]\n"
            "         [--images DEG,DEG,...] [--observe-every S] [--settle-s S]\n"
            "         [--exchange-every M] [--quiet] [--replot SWEEP.csv] [--trace]\n"
            "         [--help] [--version]\n"
            "  The single-bucket discharge test over the speeds of Table 8.1 (all 17, the 3 of\n"
            "  the default check 0.59/0.79/1.19, or a list of belt speeds from the table).\n"
            "  --settle-s: how long a pass waits after 250 deg for thrown particles to land\n"
            "  (default 0.5 s; longer under Mars or Moon gravity). --replot redraws the PNGs\n"
            "  of an earlier sweep from its CSV into --out. --trace writes trace-<g>-<v>.csv:\n"
            "  the bucket's pose and velocity, the drive's state and the bed's agitation\n"
            "  (kinetic energy relative to the bucket, highest sphere) at every look.\n");
}

static double gravity_of(const char *name)
{
    return !strcmp(name, "earth") ? DEM_GRAVITY_EARTH_M_S2 : !strcmp(name, "mars")
           ? DEM_GRAVITY_MARS_M_S2 : !strcmp(name, "moon") ? DEM_GRAVITY_MOON_M_S2 : NAN;
}

/* PNG of the head at one angle: particles coloured by in-plane speed, drum, bucket outline,
 * casing walls. Written to path.tmp and renamed. */
static int head_png(const char *path, const cpl_discharge_image *im, const mdl_casing *c,
                    double r, double H, double vmax, const char *title)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp.png", path);
    plot_page_open(tmp, 800, 700);
    const double X = c->outer_x_m, xe = X + 0.04, zr = c->roof_z_m;
    plenv(-xe, xe, H - (X - 0.01), zr + 0.05, 1, 0);
    pllab("x [m]", "z [m]", title);
    PLFLT cx[73], cz[73];
    for (int i = 0; i <= 72; i++)
        cx[i] = r * cos(i * M_PI / 36), cz[i] = H + r * sin(i * M_PI / 36);
    plcol0(8);
    plline(73, cx, cz);
    /* the case's casing: up-side wall, down-side wall above the discharge opening, the
     * discharge chute from its lip, the hood roof */
    PLFLT wx[2] = {-X, -X}, wz[2] = {H - (X - 0.01), zr};
    plline(2, wx, wz);
    wx[0] = wx[1] = X;
    wz[0] = c->discharge_opening_z_m[1];
    plline(2, wx, wz);
    const double *lip = c->discharge_lip_m, ta = tan(c->discharge_angle_rad);
    PLFLT chx[2] = {lip[0], xe}, chz[2] = {lip[1], lip[1] - (xe - lip[0]) * ta};
    plline(2, chx, chz);
    PLFLT rx[2] = {-X, X}, rz[2] = {zr, zr};
    plline(2, rx, rz);
    PLFLT ox[5], oz[5];
    for (int q = 0; q < 5; q++) ox[q] = im->outline_m[2 * q], oz[q] = im->outline_m[2 * q + 1];
    plcol0(1);
    plline(5, ox, oz);
    /* cmap1: blue (slow) to red (fast) */
    PLFLT pos[2] = {0, 1}, rr[2] = {0, 1}, gg[2] = {0, 0}, bb[2] = {1, 0};
    plscmap1l(1, 2, pos, rr, gg, bb, NULL);
    for (size_t i = 0; i < im->n; i++) {
        const double x = im->x_m[i], z = im->z_m[i], sp = im->speed_m_s[i];
        if (x < -xe || x > xe || z < H - (X - 0.01) || z > zr + 0.05) continue;
        plcol1(fmin(1, fmax(0, sp / vmax)));
        PLFLT px = x, pz = z;
        plpoin(1, &px, &pz, 17);
    }
    plcol0(15);
    char lab[96];
    snprintf(lab, sizeof lab, "colour: in-plane speed 0 (blue) .. %.2f m/s (red)", vmax);
    plptex(-0.28, H + 0.27, 1, 0, 0, lab);
    plend1();
    if (rename(tmp, path)) {
        remove(tmp);
        return -1;
    }
    return 0;
}

/* Line plot with vertical marker lines (pole-method boundaries), atomic. */
typedef struct {
    const double *x, *y;
    int n;
    const char *label;
    int col, style; /* style: 0 line, 1 points, 2 both */
} curve;

static int lines_png(const char *path, const char *title, const char *xl, const char *yl,
                     const curve *c, int nc, const double *vx, const char *const *vlab, int nv)
{
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int k = 0; k < nc; k++)
        for (int i = 0; i < c[k].n; i++)
            if (isfinite(c[k].x[i]) && isfinite(c[k].y[i])) {
                x0 = fmin(x0, c[k].x[i]), x1 = fmax(x1, c[k].x[i]);
                y0 = fmin(y0, c[k].y[i]), y1 = fmax(y1, c[k].y[i]);
            }
    if (!(x1 >= x0)) return -1;
    if (x1 == x0) x0 -= 0.1, x1 += 0.1;
    const double dy = y1 > y0 ? y1 - y0 : fmax(fabs(y0), 1);
    y0 -= 0.08 * dy, y1 += 0.30 * dy;
    const double dx = x1 - x0;
    x0 -= 0.03 * dx, x1 += 0.03 * dx;
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp.png", path);
    plot_page_open(tmp, 1000, 700);
    plenv(x0, x1, y0, y1, 0, 2);
    pllab(xl, yl, title);
    for (int k = 0; k < nv; k++) {
        if (!(vx[k] > x0 && vx[k] < x1)) continue;
        PLFLT lx[2] = {vx[k], vx[k]}, ly[2] = {y0, y1};
        plcol0(8);
        pllsty(2);
        plline(2, lx, ly);
        pllsty(1);
        /* label along the line, from the bottom, so it never meets the legend */
        plptex(vx[k] - 0.006 * (x1 - x0), y0 + 0.03 * (y1 - y0), 0, 1, 0, vlab[k]);
    }
    for (int k = 0; k < nc; k++) {
        PLFLT *px = malloc((size_t)c[k].n * sizeof *px), *py = malloc((size_t)c[k].n * sizeof *py);
        int m = 0;
        for (int i = 0; px && py && i < c[k].n; i++)
            if (isfinite(c[k].x[i]) && isfinite(c[k].y[i])) px[m] = c[k].x[i], py[m++] = c[k].y[i];
        plcol0(c[k].col);
        if (m > 1 && c[k].style != 1) plline(m, px, py);
        if (m > 0 && c[k].style >= 1) plpoin(m, px, py, 17);
        plptex(x0 + 0.02 * (x1 - x0), y1 - (0.14 + 0.045 * k) * (y1 - y0), 1, 0, 0, c[k].label);
        free(px), free(py);
    }
    plend1();
    if (rename(tmp, path)) {
        remove(tmp);
        return -1;
    }
    return 0;
}

typedef struct {
    const char *case_path, *out;
    int bucket, field, exchange_every, quiet, trace;
    double observe_every, settle_s;
    int nimg;
    double img[32];
} opts;

/* --trace: one row per look of the bucket's motion as the drive reports it (what the DEM is
 * given), the drive's state, and the bed's agitation in the bucket's frame (cpl_bucket_rotation:
 * local z along the running direction, so "height" is above the bucket floor on the up leg):
 * kinetic energy of the spheres relative to the bucket's rigid motion, the highest sphere
 * centre, their mean height, and how many are more than a radius above the rim. Which spheres
 * count: all of the case's (the discharge case inserts only the fill). */
static void trace_row(FILE *f, const dem_ctx *d, drive_ctx *drv, const cpl_sim *sim, int k,
                      double rim_m)
{
    double p[3], v[3], a, om;
    drive_outputs o;
    if (drive_get_bucket_pose(drv, k, p, &a, v, &om) || drive_get_outputs(drv, &o)) return;
    double R[9];
    cpl_bucket_rotation(a, R);
    dem_particle_view pv;
    dem_particle_get_view(d, &pv);
    double ke = 0, top = -INFINITY, zsum = 0;
    long above = 0, away = 0;
    for (size_t i = 0; i < pv.n; i++) {
        const double dx[3] = {pv.x[i] - p[0], pv.y[i] - p[1], pv.z[i] - p[2]};
        /* rigid velocity of the bucket at the sphere: v + omega e_y x dx */
        const double vr[3] = {pv.vx[i] - v[0] - om * dx[2], pv.vy[i] - v[1],
                              pv.vz[i] - v[2] + om * dx[0]};
        const double m = pv.m[i];
        ke += 0.5 * m * (vr[0] * vr[0] + vr[1] * vr[1] + vr[2] * vr[2]);
        const double lz = R[2] * dx[0] + R[5] * dx[1] + R[8] * dx[2]; /* (R^T dx)_z */
        top = fmax(top, lz), zsum += lz;
        if (lz > rim_m + pv.r[i]) above++;
        if (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] > 0.15 * 0.15) away++;
    }
    /* the largest DEM load on any other bucket (a sphere lost from the fill, struck elsewhere) */
    double fmax_ = 0;
    int kmax = -1;
    for (int j = 0; j < drive_get_n_buckets(drv); j++) {
        double F[3], M[3];
        if (j == k || cpl_sim_get_bucket_load(sim, j, F, M)) continue;
        const double fn = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
        if (fn > fmax_) fmax_ = fn, kmax = j;
    }
    fprintf(f, "%.6f,%.6g,%.6g,%.6g,%.6g,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%ld,%ld,%.6g,%d\n",
            o.time_s, p[0], p[2], v[0], v[2], a * 180 / M_PI, om, o.belt_speed_m_s,
            o.head_speed_rad_s, o.motor_torque_N_m, o.tension_tight_N, o.takeup_travel_m,
            o.deflection_max_m, ke, top, pv.n ? zsum / (double)pv.n : NAN, above, away, fmax_, kmax);
}

/* One coupled run of the discharge case at (f, v) under gravity g. */
static int run_point(const opts *op, point *pt)
{
    mdl_ctx *m = NULL;
    if (mdl_ctx_create(&m)) return 1;
    mdl_elevator_case *ec = NULL;
    cpl_sim *sim = NULL;
    cpl_discharge *ob = NULL;
    drive_ctx *drv = NULL;
    int rc = 0;
    const clock_t c0 = clock();
    const double w0 = cmd_wall_s();
    if (mdl_elevator_case_open(m, op->case_path, &ec)) {
        fprintf(stderr, "elevsim sweep discharge: %s\n", mdl_ctx_errmsg(m));
        mdl_ctx_free(&m);
        return 1;
    }
    const mdl_elevator_settings *S = mdl_elevator_case_get_settings(ec);
    drive_params P = *mdl_elevator_case_get_machine(ec);
    P.gravity_m_s2 = pt->g; /* the drive train feels the same gravity (belt, buckets, take-up) */
    /* the bucket tilts with the belt's chord over its back plate (a rigid plate bolted to the
     * belt), not with the span's slope at one point: that slope is piecewise constant on the
     * drive's span grid and jumped at every grid point, shaking the bed at 1.87 m/s
     * (docs/analyses.md, Discharge, "1.87 m/s") */
    P.bucket_height_m = S->bucket.height_m;
    dem_ctx *d = mdl_elevator_case_get_dem(ec);
    const double t0[1] = {0}, f0[1] = {pt->f};
    if (!S->parametric_bucket) {
        fprintf(stderr, "elevsim sweep discharge: %s: needs the parametric bucket\n",
                op->case_path);
        rc = 1;
    }
    if (!rc && (dem_ctx_set_gravity_preset(d, pt->gname) || drive_ctx_create(&P, &drv) ||
                drive_set_schedule(drv, 1, t0, f0) || drive_set_initial_speed(drv, pt->v))) {
        fprintf(stderr, "elevsim sweep discharge: %s %s\n", dem_ctx_errmsg(d),
                drv ? drive_ctx_errmsg(drv) : "");
        drive_ctx_free(&drv);
        rc = 1;
    }
    if (!rc) {
        cpl_settings cs = cmd_case_cpl_settings(S);
        cs.prescribed_speed_m_s = 0; /* the bucket rides on the belt of the drive */
        if (op->exchange_every > 0) cs.exchange_every = op->exchange_every;
        if (cpl_sim_create(d, drv, &cs, &sim) || cpl_sim_init(sim)) {
            fprintf(stderr, "elevsim sweep discharge: %s\n", cpl_sim_errmsg(sim));
            rc = 1;
        }
    }
    cpl_discharge_geom g;
    if (!rc) {
        /* the fill rides with the belt from the start (the case inserts it at one speed) */
        dem_particle_view pv;
        dem_particle_get_view(d, &pv);
        int64_t *ids = malloc((pv.n + 1) * sizeof *ids);
        const size_t n = pv.n;
        for (size_t i = 0; ids && i < n; i++) ids[i] = pv.id[i];
        const double vz[3] = {0, 0, pt->v}, w0v[3] = {0, 0, 0};
        for (size_t i = 0; ids && i < n; i++) dem_particle_set_velocity(d, ids[i], vz, w0v);
        free(ids);
        rc = cpl_discharge_geom_default(&S->bucket, &S->casing_dims, P.drum_radius_m, P.head_height_m, pt->g, &g) ||
             cpl_discharge_create(&g, &ob) || cpl_discharge_set_buckets(ob, 1, &op->bucket) ||
             cpl_discharge_set_angles(ob, -5, 250, op->settle_s);
        if (!rc && op->field) {
            cpl_discharge_field_spec fs = cpl_discharge_field_default(P.drum_radius_m,
                                                                      P.head_height_m);
            fs.bucket = op->bucket;
            rc = cpl_discharge_set_field(ob, &fs) ||
                 cpl_discharge_set_image_angles(ob, op->nimg, op->img);
        }
        if (rc) fprintf(stderr, "elevsim sweep discharge: observer: %s\n", cpl_discharge_errmsg(ob));
    }
    /* time limit: the bucket's path from its start to 250 deg past the wrap entry, + 1 s */
    double tmax = 0;
    if (!rc) {
        double p[3];
        drive_get_bucket_pose(drv, op->bucket, p, NULL, NULL, NULL);
        const double s0 = cpl_path_locate(P.drum_radius_m, P.head_height_m, p);
        const double s1 = P.head_height_m + P.drum_radius_m * 250 * M_PI / 180;
        tmax = (s1 - s0) / pt->v + op->settle_s + 1.0;
    }
    FILE *tr = NULL;
    char trpath[4096], trtmp[4200];
    if (!rc && op->trace) {
        snprintf(trpath, sizeof trpath, "%s/trace-%s-%.2f.csv", op->out, pt->gname, pt->v);
        snprintf(trtmp, sizeof trtmp, "%s.tmp", trpath);
        if ((tr = fopen(trtmp, "w")))
            fprintf(tr, "time_s,bucket_x_m,bucket_z_m,bucket_vx_m_s,bucket_vz_m_s,"
                        "bucket_angle_deg,bucket_omega_rad_s,belt_speed_m_s,head_speed_rad_s,"
                        "motor_torque_N_m,tension_tight_N,takeup_travel_m,deflection_max_m,"
                        "bed_rel_kinetic_J,bed_top_m,bed_mean_height_m,n_above_rim,n_away,"
                        "other_load_max_N,other_load_bucket\n");
    }
    while (!rc) {
        if (tr) trace_row(tr, d, drv, sim, op->bucket, S->bucket.height_m);
        const double t = cpl_sim_get_time(sim) + op->observe_every;
        if (cpl_sim_advance_to(sim, t)) {
            fprintf(stderr, "elevsim sweep discharge: t = %g s: %s\n", t, cpl_sim_errmsg(sim));
            rc = 1;
            break;
        }
        if (cpl_discharge_observe(ob, sim)) {
            fprintf(stderr, "elevsim sweep discharge: %s\n", cpl_discharge_errmsg(ob));
            rc = 1;
            break;
        }
        if (cpl_discharge_done(ob) || cpl_sim_get_time(sim) > tmax) break;
        if (!op->quiet)
            cmd_progress(10.0, "  %s %.2f m/s: t = %.3f s of <= %.2f s", pt->gname, pt->v,
                         cpl_sim_get_time(sim), tmax);
    }
    if (tr && (fclose(tr) || rename(trtmp, trpath))) fprintf(stderr, "%s: write failed\n", trpath);
    pt->ok = !rc && cpl_discharge_count(ob) > 0 &&
             !cpl_discharge_get_result(ob, 0, &pt->r) && pt->r.mass_kg > 0;
    if (!rc && !pt->ok) fprintf(stderr, "elevsim sweep discharge: %.2f m/s: bucket %d took no "
                                "content over the head\n", pt->v, op->bucket);
    if (pt->ok) { /* the throw: centre of mass and spread of the thrown spheres, every look */
        const cpl_discharge_sample *sm;
        size_t ns = 0;
        char path[4096], tmp[4200];
        cpl_discharge_get_trajectory(ob, 0, &sm, &ns);
        snprintf(path, sizeof path, "%s/throw-%s-%.2f.csv", op->out, pt->gname, pt->v);
        snprintf(tmp, sizeof tmp, "%s.tmp", path);
        FILE *f = fopen(tmp, "w");
        if (f) {
            fprintf(f, "time_s,angle_deg,flying_kg,x_m,z_m,vx_m_s,vz_m_s,spread_m,in_bucket_kg,"
                       "bucket_x_m,bucket_z_m\n");
            for (size_t i = 0; i < ns; i++)
                fprintf(f, "%.6f,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", sm[i].t_s,
                        sm[i].angle_deg, sm[i].flying_kg, sm[i].x_m, sm[i].z_m, sm[i].vx_m_s,
                        sm[i].vz_m_s, sm[i].spread_m, sm[i].in_bucket_kg, sm[i].bucket_x_m,
                        sm[i].bucket_z_m);
            if (fclose(f) || rename(tmp, path)) fprintf(stderr, "%s: write failed\n", path);
        }
    }
    if (pt->ok && op->field) {
        char path[4096], pw[4096];
        snprintf(path, sizeof path, "%s/field-%s-%.2f.csv", op->out, pt->gname, pt->v);
        snprintf(pw, sizeof pw, "%s/field-windows-%s-%.2f.csv", op->out, pt->gname, pt->v);
        if (cpl_discharge_write_field_csv(ob, path, pw)) fprintf(stderr, "%s\n", cpl_discharge_errmsg(ob));
        snprintf(path, sizeof path, "%s/field-%s-%.2f.h5", op->out, pt->gname, pt->v);
        if (cpl_discharge_write_field_h5(ob, path)) fprintf(stderr, "%s: write failed\n", path);
        const double vmax = 1.5 * pt->v + 1.0;
        for (int j = 0; j < cpl_discharge_image_count(ob); j++) {
            cpl_discharge_image im;
            cpl_discharge_get_image(ob, j, &im);
            if (!im.taken) continue;
            char title[160];
            snprintf(path, sizeof path, "%s/head-%s-%.2f-%03.0fdeg.png", op->out, pt->gname, pt->v,
                     im.angle_deg);
            snprintf(title, sizeof title, "head at %.0f deg, belt %.2f m/s, %s gravity, t = %.3f s",
                     im.angle_deg, pt->v, pt->gname, im.t_s);
            if (head_png(path, &im, &S->casing_dims, P.drum_radius_m, P.head_height_m, vmax,
                         title))
                fprintf(stderr, "%s: write failed\n", path);
        }
    }
    pt->sim_s = sim ? cpl_sim_get_time(sim) : 0;
    pt->drum_radius_m = P.drum_radius_m;
    pt->wall_s = cmd_wall_s() - w0;
    pt->cpu_s = (double)(clock() - c0) / CLOCKS_PER_SEC;
    cpl_discharge_free(&ob);
    cpl_sim_free(&sim);
    mdl_elevator_case_close(&ec);
    mdl_ctx_free(&m);
    return rc;
}

/* The sweep's PNGs, one pair per gravity preset present in pts. */
static void plots(const char *out, const point *pts, int np)
{
    const char *gn[3];
    int ng = 0;
    for (int i = 0; i < np; i++) {
        int seen = 0;
        for (int j = 0; j < ng; j++) seen |= !strcmp(gn[j], pts[i].gname);
        if (!seen && ng < 3) gn[ng++] = pts[i].gname;
    }
    char path[4096];
    for (int gi = 0; gi < ng; gi++) {
        double v[34], a[6][34], mch[34], mret[34], eq[34];
        int n = 0;
        double rin = NAN, rout = NAN, rd = NAN, g = gravity_of(gn[gi]);
        for (int i = 0; i < np; i++) {
            const point *p = &pts[i];
            if (strcmp(p->gname, gn[gi]) || !p->ok || n >= 34) continue;
            v[n] = p->v;
            a[0][n] = p->r.start_deg, a[1][n] = p->r.p10_deg, a[2][n] = p->r.p90_deg;
            a[3][n] = p->r.end_deg;
            eq[n] = p->r.eq48_deg;
            mch[n] = p->r.chute_kg;
            mret[n] = p->r.up_shaft_kg + p->r.return_shaft_kg + p->r.retained_kg;
            rin = p->r.r_inner_m, rout = p->r.r_outer_m;
            rd = p->drum_radius_m > 0 ? p->drum_radius_m : NAN;
            n++;
        }
        if (!n) continue;
        /* pole-method boundaries as belt speeds: omega = sqrt(g / r_edge), v = omega r_drum */
        const double vb[4] = {rd * sqrt(g / rout), rd * sqrt(g / rin), 0.74, 0.84};
        const char *vl[4] = {"pole: l_p = r_outer", "pole: l_p = r_inner", "book: gravity|mixed",
                             "book: mixed|centrifugal"};
        const curve c[5] = {{v, a[0], n, "first particle out", 1, 2},
                            {v, a[1], n, "10 % of the mass out", 9, 2},
                            {v, a[2], n, "90 % out", 3, 2},
                            {v, a[3], n, "last particle out", 8, 2},
                            {v, eq, n, "eq 4.8 (run's r_s)", 13, 2}};
        char title[160];
        snprintf(title, sizeof title, "discharge angle vs belt speed (%s gravity; 90 deg = top)",
                 gn[gi]);
        snprintf(path, sizeof path, "%s/discharge-angles-%s.png", out, gn[gi]);
        /* without the machine's drum (replotted from a CSV) the pole lines are left out */
        const int k0 = isfinite(rd) ? 0 : 2, nl = (g == DEM_GRAVITY_EARTH_M_S2 ? 4 : 2) - k0;
        if (!lines_png(path, title, "belt speed [m/s]", "bucket rotation past the wrap entry [deg]",
                       c, 5, vb + k0, vl + k0, nl))
            printf("  wrote %s\n", path);
        const curve cm[2] = {{v, mch, n, "into the discharge chute", 1, 2},
                             {v, mret, n, "returned (up/return shaft, kept in the bucket)", 9, 2}};
        snprintf(title, sizeof title, "transported and returned mass vs belt speed (%s gravity)",
                 gn[gi]);
        snprintf(path, sizeof path, "%s/discharge-mass-%s.png", out, gn[gi]);
        if (!lines_png(path, title, "belt speed [m/s]", "mass [kg]", cm, 2, vb + k0, vl + k0, nl))
            printf("  wrote %s\n", path);
    }
}

/* --replot: the points of a sweep CSV written earlier (the columns the plots need). */
static int read_csv(const char *path, point **out, int *np, char (**names)[16])
{
    FILE *f = fopen(path, "r");
    if (!f) return fprintf(stderr, "elevsim sweep discharge: %s: cannot open\n", path), 1;
    static const char *want[] = {"gravity", "gravity_m_s2", "frequency_Hz", "belt_speed_m_s",
                                 "start_deg", "p10_deg", "p90_deg", "end_deg", "eq48_deg",
                                 "chute_kg", "up_shaft_kg", "return_shaft_kg", "retained_kg",
                                 "r_inner_m", "r_outer_m"};
    enum { NW = sizeof want / sizeof *want };
    int at[NW];
    char line[8192];
    if (!fgets(line, sizeof line, f)) return fclose(f), 1;
    for (int w = 0; w < NW; w++) {
        at[w] = -1;
        int c = 0;
        for (char *t = strtok(line, ",\n"); t; t = strtok(NULL, ",\n"), c++)
            if (!strcmp(t, want[w])) at[w] = c;
        if (at[w] < 0) {
            fprintf(stderr, "elevsim sweep discharge: %s:1: no column %s\n", path, want[w]);
            return fclose(f), 1;
        }
        rewind(f);
        if (!fgets(line, sizeof line, f)) return fclose(f), 1;
    }
    point *pts = calloc(64, sizeof *pts);
    char (*nm)[16] = calloc(64, sizeof *nm);
    int n = 0;
    while (pts && nm && n < 64 && fgets(line, sizeof line, f)) {
        char *fld[64];
        int nf = 0;
        for (char *q = line; nf < 64; nf++) {
            fld[nf] = q;
            q = strchr(q, ',');
            if (!q) { nf++; break; }
            *q++ = 0;
        }
        double x[NW];
        for (int w = 1; w < NW; w++) x[w] = at[w] < nf ? strtod(fld[at[w]], NULL) : NAN;
        point *p = &pts[n];
        snprintf(nm[n], sizeof nm[n], "%s", fld[at[0]]);
        p->gname = nm[n], p->g = x[1], p->f = x[2], p->v = x[3], p->ok = 1;
        p->r.start_deg = x[4], p->r.p10_deg = x[5], p->r.p90_deg = x[6], p->r.end_deg = x[7];
        p->r.eq48_deg = x[8], p->r.chute_kg = x[9], p->r.up_shaft_kg = x[10];
        p->r.return_shaft_kg = x[11], p->r.retained_kg = x[12], p->r.r_inner_m = x[13];
        p->r.r_outer_m = x[14];
        n++;
    }
    fclose(f);
    *out = pts, *np = n, *names = nm;
    return pts && nm ? 0 : 1;
}

static int parse_list(const char *s, double *x, int nmax)
{
    int n = 0;
    char *end;
    while (*s && n < nmax) {
        x[n++] = strtod(s, &end);
        if (end == s) return -1;
        s = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return -1;
    }
    return n;
}


#define SWEEP "elevsim sweep discharge"

/* A whole number option value in [lo, hi] (cmd_opt_number, then integral). */
static int sweep_int(const char *opt, const char *text, double lo, double hi, int *out)
{
    double v;
    if (cmd_opt_number(SWEEP, opt, text, lo, hi, &v)) return -1;
    if (v != floor(v)) {
        fprintf(stderr, "%s: %s %s: not a whole number\n", SWEEP, opt, text);
        return -1;
    }
    *out = (int)v;
    return 0;
}

int sweep_discharge(int argc, char **argv)
{
    opts op = {.case_path = "examples/validation-discharge.yaml", .out = "out/discharge",
               .bucket = 12, .observe_every = 1e-3, .settle_s = 0.5, .nimg = 4, .img = {60, 90, 120, 150}};
    const char *speeds = "all", *grav = "earth", *replot = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *nx = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--case") && nx) op.case_path = argv[++i];
        else if (!strcmp(a, "--speeds") && nx) speeds = argv[++i];
        else if (!strcmp(a, "--gravity") && nx) grav = argv[++i];
        else if ((!strcmp(a, "--out") || !strcmp(a, "-o")) && nx) op.out = argv[++i];
        else if (!strcmp(a, "--bucket") && nx) {
            if (sweep_int(a, argv[++i], 0, 1e4, &op.bucket)) return usage(stderr), 2;
        }
        else if (!strcmp(a, "--field")) op.field = 1;
        else if (!strcmp(a, "--replot") && nx) replot = argv[++i];
        else if (!strcmp(a, "--quiet")) op.quiet = 1;
        else if (!strcmp(a, "--trace")) op.trace = 1;
        else if (!strcmp(a, "--images") && nx) {
            op.nimg = parse_list(argv[++i], op.img, 32);
            if (op.nimg < 0) return usage(stderr), 2;
        } else if (!strcmp(a, "--observe-every") && nx) {
            if (cmd_opt_number(SWEEP, a, argv[++i], 1e-9, 1e3, &op.observe_every))
                return usage(stderr), 2;
        } else if (!strcmp(a, "--settle-s") && nx) {
            if (cmd_opt_number(SWEEP, a, argv[++i], 0, 1e3, &op.settle_s)) return usage(stderr), 2;
        } else if (!strcmp(a, "--exchange-every") && nx) {
            if (sweep_int(a, argv[++i], 1, 1e9, &op.exchange_every)) return usage(stderr), 2;
        }
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) return usage(stdout), 0;
        else return usage(stderr), 2;
    }
    if (!(op.observe_every > 0) || !(op.settle_s >= 0)) return usage(stderr), 2;
    if (replot) { /* plots only, from an earlier sweep's CSV */
        point *pts = NULL;
        char(*nm)[16] = NULL;
        int np = 0, rc = read_csv(replot, &pts, &np, &nm);
        mkdir(op.out, 0777);
        if (!rc) plots(op.out, pts, np);
        free(pts), free(nm);
        return rc;
    }
    int idx[17], ns = 0;
    if (!strcmp(speeds, "all"))
        for (ns = 0; ns < 17; ns++) idx[ns] = ns;
    else if (!strcmp(speeds, "3")) idx[0] = 2, idx[1] = 4, idx[2] = 8, ns = 3;
    else {
        double v[17];
        const int n = parse_list(speeds, v, 17);
        for (int k = 0; k < n; k++) {
            int j = 0;
            while (j < 17 && fabs(TAB_V[j] - v[k]) > 0.005) j++;
            if (j == 17) {
                fprintf(stderr, "elevsim sweep discharge: --speeds %g: not a belt speed of Table "
                        "8.1 (0.39 ... 1.97 m/s)\n", v[k]);
                return 2;
            }
            idx[ns++] = j;
        }
        if (n <= 0) return usage(stderr), 2;
    }
    const char *gn[3];
    int ng = 0;
    if (!strcmp(grav, "all")) gn[0] = "earth", gn[1] = "mars", gn[2] = "moon", ng = 3;
    else {
        static char buf[64];
        snprintf(buf, sizeof buf, "%s", grav);
        for (char *tok = strtok(buf, ","); tok && ng < 3; tok = strtok(NULL, ",")) {
            if (isnan(gravity_of(tok))) {
                fprintf(stderr, "elevsim sweep discharge: --gravity %s: known presets earth, "
                        "mars, moon, all\n", tok);
                return 2;
            }
            gn[ng++] = tok;
        }
    }
    mkdir("out", 0777);
    mkdir(op.out, 0777);
    point *pts = calloc((size_t)(ns * ng), sizeof *pts);
    if (!pts) return 1;
    int rc = 0, np = 0;
    const double wall0 = cmd_wall_s();
    printf("single-bucket discharge (%s, bucket %d), %d speed(s) x %d gravity preset(s)\n",
           op.case_path, op.bucket, ns, ng);
    printf("  gravity      v   start     p1    p10    p50    p90    end  eq4.8  t_dis  front  flow         "
           "pole         book         r_s    chute   up+ret  retain  cpu\n"
           "            m/s     deg    deg    deg    deg    deg    deg    deg      s                     "
           "                                m       kg       kg      kg    s\n");
    for (int gi = 0; gi < ng; gi++)
        for (int k = 0; k < ns; k++) {
            point *pt = &pts[np++];
            pt->f = TAB_F[idx[k]], pt->v = TAB_V[idx[k]], pt->gname = gn[gi];
            pt->g = gravity_of(gn[gi]);
            if (run_point(&op, pt)) rc = 1;
            const cpl_discharge_result *r = &pt->r;
            printf("  %-7s %6.2f %7.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.3f %6.2f  %-12s %-12s %-12s "
                   "%6.3f %8.4f %8.4f %7.4f %5.0f\n", pt->gname, pt->v, r->start_deg, r->p01_deg, r->p10_deg,
                   r->p50_deg, r->p90_deg, r->end_deg, r->eq48_deg, r->discharge_time_s,
                   r->front_fraction, cpl_discharge_regime_name(r->regime_flow),
                   cpl_discharge_regime_name(r->regime_pole),
                   pt->g == DEM_GRAVITY_EARTH_M_S2
                       ? cpl_discharge_regime_name(sweep_discharge_book_regime(pt->v)) : "-",
                   r->r_s_m, r->chute_kg, r->up_shaft_kg + r->return_shaft_kg, r->retained_kg,
                   pt->cpu_s);
            fflush(stdout);
        }
    /* CSV + JSON */
    char path[4096], tmp[4200];
    snprintf(path, sizeof path, "%s/discharge-sweep.csv", op.out);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    if (f) {
        fprintf(f, "gravity,gravity_m_s2,frequency_Hz,belt_speed_m_s,mass_kg,r_s_m,omega_rad_s,"
                   "content_speed_m_s,start_deg,p10_deg,p50_deg,p90_deg,end_deg,eq48_deg,"
                   "start_s,end_s,discharge_time_s,front_fraction,regime_flow,regime_pole,"
                   "regime_book,pole_m,r_inner_m,r_outer_m,chute_kg,up_shaft_kg,"
                   "return_shaft_kg,retained_kg,undecided_kg,spread_max_m,sim_s,wall_s,cpu_s,p01_deg\n");
        for (int i = 0; i < np; i++) {
            const point *p = &pts[i];
            const cpl_discharge_result *r = &p->r;
            fprintf(f, "%s,%.6g,%g,%g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                       "%.6g,%.6g,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                       "%.4g,%.4g,%.6g\n",
                    p->gname, p->g, p->f, p->v, r->mass_kg, r->r_s_m, r->omega_rad_s,
                    r->content_speed_m_s, r->start_deg, r->p10_deg, r->p50_deg, r->p90_deg,
                    r->end_deg, r->eq48_deg, r->start_s, r->end_s, r->discharge_time_s,
                    r->front_fraction, cpl_discharge_regime_name(r->regime_flow),
                    cpl_discharge_regime_name(r->regime_pole),
                    p->g == DEM_GRAVITY_EARTH_M_S2
                        ? cpl_discharge_regime_name(sweep_discharge_book_regime(p->v)) : "",
                    r->pole_m, r->r_inner_m, r->r_outer_m, r->chute_kg, r->up_shaft_kg,
                    r->return_shaft_kg, r->retained_kg, r->undecided_kg, r->spread_max_m,
                    p->sim_s, p->wall_s, p->cpu_s, r->p01_deg);
        }
        if (fclose(f) || rename(tmp, path)) rc = 1;
        else printf("  wrote %s\n", path);
    }
    snprintf(path, sizeof path, "%s/discharge-sweep.json", op.out);
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    if ((f = fopen(tmp, "w"))) {
        char case_js[8192];
        fprintf(f, "{\n  \"case\": \"%s\",\n  \"bucket\": %d,\n  \"points\": [",
                cmd_json_escape(op.case_path, case_js, sizeof case_js), op.bucket);
        for (int i = 0; i < np; i++) {
            const point *p = &pts[i];
            const cpl_discharge_result *r = &p->r;
            /* JSON has no NaN: a value not reached (an angle, eq 4.8 below the mixed speed) is
             * written as null */
            char jb[11][32];
            const double jv[11] = {r->omega_rad_s, r->start_deg, r->p10_deg, r->p50_deg,
                                   r->p90_deg, r->end_deg, r->eq48_deg, r->discharge_time_s,
                                   r->front_fraction, r->pole_m, r->p01_deg};
            for (int q = 0; q < 11; q++) {
                if (isfinite(jv[q])) snprintf(jb[q], sizeof jb[q], "%.6g", jv[q]);
                else snprintf(jb[q], sizeof jb[q], "null");
            }
            fprintf(f, "%s\n    {\"gravity\": \"%s\", \"gravity_m_s2\": %.6g, \"frequency_Hz\": %g, "
                       "\"belt_speed_m_s\": %g, \"mass_kg\": %.6g, \"r_s_m\": %.6g, "
                       "\"omega_rad_s\": %s, \"start_deg\": %s, \"p10_deg\": %s, "
                       "\"p50_deg\": %s, \"p90_deg\": %s, \"end_deg\": %s, "
                       "\"eq48_deg\": %s, \"discharge_time_s\": %s, \"front_fraction\": %s, "
                       "\"regime_flow\": \"%s\", \"regime_pole\": \"%s\", \"pole_m\": %s, "
                       "\"chute_kg\": %.6g, \"up_shaft_kg\": %.6g, \"return_shaft_kg\": %.6g, "
                       "\"retained_kg\": %.6g, \"undecided_kg\": %.6g, \"cpu_s\": %.4g, "
                       "\"p01_deg\": %s}",
                    i ? "," : "", p->gname, p->g, p->f, p->v, r->mass_kg, r->r_s_m, jb[0], jb[1],
                    jb[2], jb[3], jb[4], jb[5], jb[6], jb[7], jb[8],
                    cpl_discharge_regime_name(r->regime_flow),
                    cpl_discharge_regime_name(r->regime_pole), jb[9], r->chute_kg,
                    r->up_shaft_kg, r->return_shaft_kg, r->retained_kg, r->undecided_kg, p->cpu_s,
                    jb[10]);
        }
        fprintf(f, "\n  ]\n}\n");
        if (fclose(f) || rename(tmp, path)) rc = 1;
        else printf("  wrote %s\n", path);
    }
    plots(op.out, pts, np);
    printf("discharge sweep done in %.1f s wall\n", cmd_wall_s() - wall0);
    free(pts);
    return rc;
}
