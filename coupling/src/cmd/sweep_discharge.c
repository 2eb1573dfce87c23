/* `elevsim sweep discharge`: the book's single-bucket discharge test (ch. 8-10) over the speeds
 * of Table 8.1, run by cpl/discharge_sweep.h. Prints one row per speed (and gravity preset) and
 * writes <out>/discharge-sweep.csv and .json, discharge-angles-<g>.png (with the pole-method
 * and the book's regime boundaries), discharge-mass-<g>.png and, with --field, PNG pictures of
 * the head at the chosen angles (docs/analyses.md). */
#include "sweep_discharge.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sys/stat.h>

#include <plplot/plplot.h>

#include <cpl/plot.h>

#include <cpl/discharge_sweep.h>
#include <dem/ctx.h>

#include "plot.h"
#include "cmd.h"
#include "cmd_opts.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define SWEEP "elevsim sweep discharge"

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
            "  the default check, the table's check_speeds_m_s, or a list of its belt speeds).\n"
            "  --settle-s: how long a pass waits after 250 deg for thrown particles to land\n"
            "  (default 0.5 s; longer under Mars or Moon gravity). --replot redraws the PNGs\n"
            "  of an earlier sweep from its CSV into --out. --trace writes trace-<g>-<v>.csv:\n"
            "  the bucket's pose and velocity, the drive's state and the bed's agitation\n"
            "  (kinetic energy relative to the bucket, highest sphere) at every look.\n");
}

/* PNG of the head at one angle: particles coloured by in-plane speed, drum, bucket outline,
 * casing walls (a cpl/plot.h page: put in place when complete). */
static int head_png(const char *path, const cpl_discharge_image *im, const mdl_casing *c,
                    double r, double H, double vmax, const char *title)
{
    cpl_plot_page pg;
    if (cpl_plot_page_begin(&pg, path, 800, 700, 1, 1, NULL, 0)) return -1;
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
    return cpl_plot_page_end(&pg, NULL, 0) ? -1 : 0;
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
    cpl_plot_page pg;
    if (cpl_plot_page_begin(&pg, path, 1000, 700, 1, 1, NULL, 0)) return -1;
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
    return cpl_plot_page_end(&pg, NULL, 0) ? -1 : 0;
}

/* The sweep's PNGs, one pair per gravity preset present in pts. */
static void plots(const char *out, const mdl_table81 *tab, const cpl_dsweep_point *pts, int np)
{
    const char *gn[3];
    int ng = 0;
    for (int i = 0; i < np; i++) {
        int seen = 0;
        for (int j = 0; j < ng; j++) seen |= !strcmp(gn[j], pts[i].gravity);
        if (!seen && ng < 3) gn[ng++] = pts[i].gravity;
    }
    char path[4096];
    for (int gi = 0; gi < ng; gi++) {
        double v[34], a[6][34], mch[34], mret[34], eq[34];
        int n = 0;
        double rin = NAN, rout = NAN, rd = NAN, g = cpl_dsweep_gravity(gn[gi]);
        for (int i = 0; i < np; i++) {
            const cpl_dsweep_point *p = &pts[i];
            if (strcmp(p->gravity, gn[gi]) || !p->ok || n >= 34) continue;
            v[n] = p->v_m_s;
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
        /* the pole method's and the book's regime boundaries as belt speeds */
        const double vb[4] = {cpl_dsweep_pole_speed(g, rout, rd),
                              cpl_dsweep_pole_speed(g, rin, rd),
                              mdl_table81_regime_end(tab, MDL_REGIME_GRAVITY),
                              mdl_table81_regime_end(tab, MDL_REGIME_MIXED)};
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

typedef struct {
    cpl_dsweep_spec spec;
    const char *speeds, *gravity, *replot;
    int quiet;
} opts;

/* The options into o: 0, 1 after --help, 2 after a usage error (printed). */
static int parse_opts(int argc, char **argv, opts *o)
{
    cpl_dsweep_spec *sp = &o->spec;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *nx = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(a, "--case") && nx) sp->case_path = argv[++i];
        else if (!strcmp(a, "--speeds") && nx) o->speeds = argv[++i];
        else if (!strcmp(a, "--gravity") && nx) o->gravity = argv[++i];
        else if ((!strcmp(a, "--out") || !strcmp(a, "-o")) && nx) sp->out_dir = argv[++i];
        else if (!strcmp(a, "--bucket") && nx) bad = sweep_int(a, argv[++i], 0, 1e4, &sp->bucket);
        else if (!strcmp(a, "--field")) sp->field = 1;
        else if (!strcmp(a, "--replot") && nx) o->replot = argv[++i];
        else if (!strcmp(a, "--quiet")) o->quiet = 1;
        else if (!strcmp(a, "--trace")) sp->trace = 1;
        else if (!strcmp(a, "--images") && nx)
            bad = (sp->n_images = parse_list(argv[++i], sp->image_deg, CPL_DSWEEP_MAX_IMAGES)) < 0;
        else if (!strcmp(a, "--observe-every") && nx)
            bad = cmd_opt_number(SWEEP, a, argv[++i], 1e-9, 1e3, &sp->observe_every_s);
        else if (!strcmp(a, "--settle-s") && nx)
            bad = cmd_opt_number(SWEEP, a, argv[++i], 0, 1e3, &sp->settle_s);
        else if (!strcmp(a, "--exchange-every") && nx)
            bad = sweep_int(a, argv[++i], 1, 1e9, &sp->exchange_every);
        else if (!strcmp(a, "-h") || !strcmp(a, "--help")) return usage(stdout), 1;
        else bad = 1;
        if (bad) return usage(stderr), 2;
    }
    if (!(sp->observe_every_s > 0) || !(sp->settle_s >= 0)) return usage(stderr), 2;
    return 0;
}

/* The rows of Table 8.1 that --speeds names: all, the table's check rows or a list of the
 * table's belt speeds. The count, or -1 after a message. */
static int select_rows(const mdl_table81 *tab, const char *speeds, int *row)
{
    int ns = 0;
    if (!strcmp(speeds, "all"))
        for (ns = 0; ns < tab->n; ns++) row[ns] = ns;
    else if (!strcmp(speeds, "3")) {
        if (!tab->n_check)
            return fprintf(stderr, SWEEP ": --speeds 3: the table gives no check_speeds_m_s\n"), -1;
        for (ns = 0; ns < tab->n_check; ns++) row[ns] = tab->check_row[ns];
    } else {
        double v[MDL_TABLE81_MAX_ROWS];
        const int n = parse_list(speeds, v, tab->n);
        for (int k = 0; k < n; k++)
            if ((row[ns++] = mdl_table81_find_speed(tab, v[k], 0.005)) < 0) {
                fprintf(stderr, SWEEP ": --speeds %g: not a belt speed of Table 8.1 (%g ... %g "
                        "m/s)\n", v[k], tab->row[0].belt_speed_m_s,
                        tab->row[tab->n - 1].belt_speed_m_s);
                return -1;
            }
        if (n <= 0) return usage(stderr), -1;
    }
    return ns;
}

/* The gravity presets --gravity names (all, or a list of earth, mars, moon) into gn[3] (from
 * the copy buf). The count, or -1 after a message. */
static int select_gravity(const char *grav, char *buf, size_t len, const char *gn[3])
{
    int ng = 0;
    if (!strcmp(grav, "all")) {
        gn[0] = "earth", gn[1] = "mars", gn[2] = "moon";
        return 3;
    }
    snprintf(buf, len, "%s", grav);
    for (char *tok = strtok(buf, ","); tok && ng < 3; tok = strtok(NULL, ",")) {
        if (isnan(cpl_dsweep_gravity(tok))) {
            fprintf(stderr, SWEEP ": --gravity %s: known presets earth, mars, moon, all\n", tok);
            return -1;
        }
        gn[ng++] = tok;
    }
    return ng;
}

static void progress(void *user, const char *gravity, double v, double t, double tmax)
{
    (void)user;
    cmd_progress(10.0, "  %s %.2f m/s: t = %.3f s of <= %.2f s", gravity, v, t, tmax);
}

static void print_header(const cpl_dsweep_spec *sp, int ns, int ng)
{
    printf("single-bucket discharge (%s, bucket %d), %d speed(s) x %d gravity preset(s)\n",
           sp->case_path, sp->bucket, ns, ng);
    printf("  gravity      v   start     p1    p10    p50    p90    end  eq4.8  t_dis  front  flow"
           "         pole         book         r_s    chute   up+ret  retain  cpu\n"
           "            m/s     deg    deg    deg    deg    deg    deg    deg      s              "
           "                                       m       kg       kg      kg    s\n");
}

static void print_point(const cpl_dsweep_point *pt)
{
    const cpl_discharge_result *r = &pt->r;
    printf("  %-7s %6.2f %7.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.3f %6.2f  %-12s %-12s %-12s "
           "%6.3f %8.4f %8.4f %7.4f %5.0f\n", pt->gravity, pt->v_m_s, r->start_deg, r->p01_deg,
           r->p10_deg, r->p50_deg, r->p90_deg, r->end_deg, r->eq48_deg, r->discharge_time_s,
           r->front_fraction, cpl_discharge_regime_name(r->regime_flow),
           cpl_discharge_regime_name(r->regime_pole),
           pt->book_regime ? cpl_discharge_regime_name(pt->book_regime) : "-", r->r_s_m,
           r->chute_kg, r->up_shaft_kg + r->return_shaft_kg, r->retained_kg, pt->cpu_s);
    fflush(stdout);
}

/* The head PNGs of the point just run (with --field): in-plane speed up to 1.5 v + 1 m/s. */
static void head_pngs(const cpl_dsweep *sw, const char *out, const cpl_dsweep_point *pt)
{
    const cpl_discharge *ob = cpl_dsweep_last_observer(sw);
    mdl_casing cas;
    double r, H;
    cpl_dsweep_last_head(sw, &cas, &r, &H);
    const double vmax = 1.5 * pt->v_m_s + 1.0;
    for (int j = 0; ob && j < cpl_discharge_image_count(ob); j++) {
        cpl_discharge_image im;
        cpl_discharge_get_image(ob, j, &im);
        if (!im.taken) continue;
        char path[4096], title[160];
        snprintf(path, sizeof path, "%s/head-%s-%.2f-%03.0fdeg.png", out,
                 pt->gravity, pt->v_m_s, im.angle_deg);
        snprintf(title, sizeof title, "head at %.0f deg, belt %.2f m/s, %s gravity, t = %.3f s",
                 im.angle_deg, pt->v_m_s, pt->gravity, im.t_s);
        if (head_png(path, &im, &cas, r, H, vmax, title))
            fprintf(stderr, "%s: write failed\n", path);
    }
}

/* Every point, printed as it is done. 0, or 1 when a point failed. */
static int run_points(cpl_dsweep *sw, const cpl_dsweep_spec *sp, const int *row, int ns,
                      const char *const *gn, int ng, cpl_dsweep_point *pts)
{
    int rc = 0, np = 0;
    for (int gi = 0; gi < ng; gi++)
        for (int k = 0; k < ns; k++) {
            cpl_dsweep_point *pt = &pts[np++];
            const int st = cpl_dsweep_run(sw, row[k], gn[gi], pt);
            if (st) fprintf(stderr, st < 0 ? SWEEP ": %s\n" : "%s\n", cpl_dsweep_errmsg(sw));
            if (st < 0) rc = 1;
            if (pt->ok && sp->field) head_pngs(sw, sp->out_dir, pt);
            print_point(pt);
        }
    return rc;
}

/* The sweep's CSV, JSON and plots. 0, or 1 when a table was not written. */
static int write_sweep(cpl_dsweep *sw, const char *out, const cpl_dsweep_point *pts, int np)
{
    char path[4096];
    int rc = 0;
    const char *ext[2] = {"csv", "json"};
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/discharge-sweep.%s", out, ext[k]);
        const int st = k ? cpl_dsweep_write_json(sw, path, pts, np)
                         : cpl_dsweep_write_csv(sw, path, pts, np);
        if (st) rc = 1, fprintf(stderr, SWEEP ": %s\n", cpl_dsweep_errmsg(sw));
        else printf("  wrote %s\n", path);
    }
    plots(out, cpl_dsweep_table(sw), pts, np);
    return rc;
}

/* --replot: the plots of an earlier sweep's CSV. */
static int replot(cpl_dsweep *sw, const char *csv, const char *out)
{
    cpl_dsweep_point *pts = NULL;
    int np = 0;
    if (cpl_dsweep_read_csv(sw, csv, &pts, &np)) {
        fprintf(stderr, SWEEP ": %s\n", cpl_dsweep_errmsg(sw));
        free(pts);
        return 1;
    }
    mkdir(out, 0777);
    plots(out, cpl_dsweep_table(sw), pts, np);
    free(pts);
    return 0;
}

/* The speeds and presets of the options, run and written. */
static int sweep(cpl_dsweep *sw, const opts *o)
{
    int row[MDL_TABLE81_MAX_ROWS];
    const char *gn[3];
    char gbuf[64];
    const int ns = select_rows(cpl_dsweep_table(sw), o->speeds, row);
    const int ng = ns < 0 ? -1 : select_gravity(o->gravity, gbuf, sizeof gbuf, gn);
    if (ns < 0 || ng < 0) return 2;
    mkdir("out", 0777);
    mkdir(o->spec.out_dir, 0777);
    cpl_dsweep_point *pts = calloc((size_t)(ns * ng) + 1, sizeof *pts);
    if (!pts) return 1;
    const double wall0 = cmd_wall_s();
    print_header(&o->spec, ns, ng);
    int rc = run_points(sw, &o->spec, row, ns, gn, ng, pts);
    rc |= write_sweep(sw, o->spec.out_dir, pts, ns * ng);
    printf("discharge sweep done in %.1f s wall\n", cmd_wall_s() - wall0);
    free(pts);
    return rc;
}

int sweep_discharge(int argc, char **argv)
{
    opts o = {.speeds = "all", .gravity = "earth"};
    cpl_dsweep_spec_default(&o.spec);
    const int prc = parse_opts(argc, argv, &o);
    if (prc) return prc == 1 ? 0 : 2;
    if (!o.quiet) o.spec.progress = progress;
    cpl_dsweep *sw = NULL;
    if (cpl_dsweep_create(&o.spec, &sw)) {
        fprintf(stderr, SWEEP ": %s\n", sw ? cpl_dsweep_errmsg(sw) : "out of memory");
        cpl_dsweep_free(&sw);
        return 1;
    }
    const int rc = o.replot ? replot(sw, o.replot, o.spec.out_dir) : sweep(sw, &o);
    cpl_dsweep_free(&sw);
    return rc;
}
