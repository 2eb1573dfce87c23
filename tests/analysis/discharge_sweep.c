/* Validation (long): `elevsim sweep discharge` over the 17 speeds of Table 8.1 with the full
 * single-bucket case (examples/validation-discharge.yaml: casing, drive train, 150 g), or over
 * the speeds given as arguments (belt speeds of the table, comma-separated, e.g. 0.59,0.79,1.19),
 * or checks an existing sweep CSV given as the argument (`... out/discharge/discharge-sweep.csv`).
 * Reads the sweep's CSV and checks, against the book (ch. 10):
 *  - the regime from the flow is the book's observed regime at every speed (gravity <= 0.69,
 *    mixed 0.79, centrifugal >= 0.89 m/s);
 *  - the discharge start angle rises with speed through the gravity and mixed speeds (the book:
 *    rises up to ~0.87 m/s). Start angle here: the 1 % mass point (p01_deg, ~7 spheres), not
 *    the first sphere, which at 1.87 m/s is a single sphere jerked off the heap at 4.8 deg;
 *  - the content is at rest in the bucket when it reaches the head: fewer than 10 % of the
 *    spheres out before 30 deg past the wrap entry, and, from the sweep's --trace of the
 *    bucket's motion (trace-earth-<v>.csv), on the up leg from z = 0.9 m to the wrap (the fill
 *    has settled by 0.9 m at every speed) the bed's kinetic energy relative to the bucket below
 *    1.5e-4 J (the energy that lifts the 0.15 kg content by 0.1 mm) and no sphere centre above
 *    the rim (0.070 m over the bucket floor). What this guards: the bucket tilts with the chord
 *    over its back plate (drive_params.bucket_height_m; docs/analyses.md); tilting with the
 *    span slope at its attachment point, which jumps at every span grid point (0.064 m),
 *    shakes the bed at 1.87 m/s to 3e-2 J and spheres rise to 88 mm;
 *  - eq 4.8 (gamma = asin(g / (r_s omega^2)), the run's r_s and omega): where it has no solution
 *    (r_s omega^2 < g) the first sphere leaves past the top dead centre (> 90 deg); where the
 *    pull is clearly centrifugal (r_s omega^2 >= 1.3 g) before the top (< 90 deg). In between
 *    (1.09 m/s: 1.18 g) no side is asserted: the bucket is half full (bed top 37 mm of the 70 mm
 *    wall) and opens in the running direction, so a sphere leaves only when the effective
 *    gravity (r omega^2 - g sin theta outward, g cos theta towards the bottom) has turned the
 *    bed's surface, steepened by its own repose angle phi ~ 17 deg, up to the front lip: with
 *    the lip at 45 deg from the bed's centre that needs r omega^2 / g >= sin theta +
 *    tan(45 + phi) cos theta, i.e. theta >= 85 deg at 1.18 g (77 deg at 1.19 m/s, 1.40 g; 68
 *    at 1.29 m/s), within the flow's lag of the top (measured 105.6, 82.8, 71.9 deg; the
 *    earlier sweeps' 60.6 and 82.2 deg at 1.09 m/s were single spheres knocked out by the
 *    tilt jumps). Where eq 4.8 has a start, start - eq 4.8 lies in [0, 50] deg and
 *    p01 - eq 4.8 in [0, 70] deg. The first spheres out are the heap above the rim; they start
 *    to move outward when the centrifugal pull appears at the wrap entry and need a time
 *    ~ sqrt(2 d / (r_s omega^2)) to cover the d ~ 3 cm to the lip, i.e. an angle
 *    ~ sqrt(2 d / r_s) ~ 35 deg whatever the speed: the DEM's start levels off at 50-85 deg
 *    while eq 4.8 tends to 0 (measured: start 24-41 deg, p01 36-55 deg behind eq 4.8 at
 *    1.09-1.97 m/s; the bounds are those plus margin for the run-to-run scatter of a granular
 *    flow, docs/analyses.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

#include <mdl/table81.h>

#define MAXP 17

typedef struct {
    double v, start, p01, p10, eq48, tdis, chute, mass, rs, om;
    char flow[16], book[16];
} row;

static int col(const char *hdr, const char *name)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", hdr);
    int i = 0;
    for (char *t = strtok(buf, ",\n"); t; t = strtok(NULL, ",\n"), i++)
        if (!strcmp(t, name)) return i;
    return -1;
}

static const char *field(const char *line, int k, char *out, size_t n)
{
    const char *p = line;
    for (int i = 0; i < k && p; i++) {
        p = strchr(p, ',');
        if (p) p++;
    }
    if (!p) return NULL;
    size_t len = strcspn(p, ",\n");
    if (len >= n) len = n - 1;
    memcpy(out, p, len);
    out[len] = 0;
    return out;
}

int main(int argc, char **argv)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    if (!src || !bin) {
        printf("ELEVSIM_SOURCE_DIR / ELEVSIM_BINARY_DIR not set\n");
        return 1;
    }
    char cmd[8192], csv[4200];
    snprintf(csv, sizeof csv, "%s/tests/analysis/discharge-sweep/discharge-sweep.csv", bin);
    snprintf(cmd, sizeof cmd, "%s/elevsim sweep discharge --case %s/examples/validation-discharge.yaml "
             "--speeds %s --out %s/tests/analysis/discharge-sweep --quiet --trace", bin, src,
             argc > 1 ? argv[1] : "all", bin);
    const size_t la = argc > 1 ? strlen(argv[1]) : 0;
    if (la > 4 && !strcmp(argv[1] + la - 4, ".csv")) {
        snprintf(csv, sizeof csv, "%s", argv[1]);
    } else {
        printf("%s\n", cmd);
        EXPECT_TRUE(system(cmd) == 0, "the sweep runs");
    }
    FILE *f = fopen(csv, "r");
    if (!f) {
        EXPECT_TRUE(0, "sweep CSV written");
        return check_summary();
    }
    char hdr[4096], line[4096], b[64];
    if (!fgets(hdr, sizeof hdr, f)) return 1;
    const int cv = col(hdr, "belt_speed_m_s"), cs = col(hdr, "start_deg"), c10 = col(hdr, "p10_deg"),
              c01 = col(hdr, "p01_deg"),
              ce = col(hdr, "eq48_deg"), ct = col(hdr, "discharge_time_s"),
              cc = col(hdr, "chute_kg"), cm = col(hdr, "mass_kg"), cf = col(hdr, "regime_flow"),
              cb = col(hdr, "regime_book"), crs = col(hdr, "r_s_m"), com = col(hdr, "omega_rad_s");
    EXPECT_TRUE(cv >= 0 && cs >= 0 && c10 >= 0 && c01 >= 0 && ce >= 0 && ct >= 0 && cc >= 0 &&
                cm >= 0 && cf >= 0 && cb >= 0 && crs >= 0 && com >= 0,
                "sweep CSV has every column the checks read");
    if (c01 < 0 || cv < 0 || cs < 0 || c10 < 0 || ce < 0 || cf < 0 || cb < 0 || crs < 0 ||
        com < 0) {
        fclose(f);
        return check_summary();
    }
    row r[MAXP];
    int n = 0;
    while (n < MAXP && fgets(line, sizeof line, f)) {
        row *x = &r[n++];
        x->v = atof(field(line, cv, b, sizeof b));
        x->start = atof(field(line, cs, b, sizeof b));
        x->p10 = atof(field(line, c10, b, sizeof b));
        x->p01 = atof(field(line, c01, b, sizeof b));
        x->eq48 = atof(field(line, ce, b, sizeof b));
        x->tdis = atof(field(line, ct, b, sizeof b));
        x->chute = atof(field(line, cc, b, sizeof b));
        x->mass = atof(field(line, cm, b, sizeof b));
        x->rs = atof(field(line, crs, b, sizeof b));
        x->om = atof(field(line, com, b, sizeof b));
        field(line, cf, x->flow, sizeof x->flow);
        field(line, cb, x->book, sizeof x->book);
    }
    fclose(f);
    EXPECT_TRUE(n > 0, "sweep points read");
    /* the traces beside the CSV (a sweep run without --trace has none: those checks are skipped) */
    char dir[4200];
    snprintf(dir, sizeof dir, "%s", csv);
    char *slash = strrchr(dir, '/');
    if (slash) *slash = 0;
    else snprintf(dir, sizeof dir, ".");
    for (int i = 0; i < n; i++) {
        char tp[4400], what[160];
        snprintf(tp, sizeof tp, "%s/trace-earth-%.2f.csv", dir, r[i].v);
        FILE *t = fopen(tp, "r");
        if (!t) {
            printf("  %.2f m/s: no %s: bed checks skipped\n", r[i].v, tp);
            continue;
        }
        char th[4096], tl[4096];
        if (!fgets(th, sizeof th, t)) th[0] = 0;
        const int kx = col(th, "bucket_x_m"), kz = col(th, "bucket_z_m"),
                  kk = col(th, "bed_rel_kinetic_J"), ktop = col(th, "bed_top_m");
        double ke = 0, top = 0;
        int rows = 0;
        while (kx >= 0 && kz >= 0 && kk >= 0 && ktop >= 0 && fgets(tl, sizeof tl, t)) {
            const double x = atof(field(tl, kx, b, sizeof b)), z = atof(field(tl, kz, b, sizeof b));
            if (x >= 0 || z < 0.9 || z > 1.55) continue; /* up leg, settled, before the wrap */
            ke = fmax(ke, atof(field(tl, kk, b, sizeof b)));
            top = fmax(top, atof(field(tl, ktop, b, sizeof b)));
            rows++;
        }
        fclose(t);
        snprintf(what, sizeof what, "%.2f m/s: trace has the up leg z 0.9-1.55 m (%d looks)",
                 r[i].v, rows);
        EXPECT_TRUE(rows > 100, what);
        snprintf(what, sizeof what, "%.2f m/s: bed at rest on the up leg: relative KE %.2e J < "
                 "1.5e-4 J", r[i].v, ke);
        EXPECT_TRUE(ke < 1.5e-4, what);
        snprintf(what, sizeof what, "%.2f m/s: no sphere above the rim on the up leg (top %.4f m "
                 "< 0.070 m)", r[i].v, top);
        EXPECT_TRUE(top < 0.070, what);
    }
    for (int i = 0; i < n; i++) {
        char what[128];
        snprintf(what, sizeof what, "%.2f m/s: flow regime %s is the book's %s", r[i].v,
                 r[i].flow, r[i].book);
        EXPECT_TRUE(!strcmp(r[i].flow, r[i].book), what);
        /* the CSV writes a start angle eq 4.8 does not have as nan */
        const int settled = !(r[i].p10 < 30);
        snprintf(what, sizeof what, "%.2f m/s: content at rest before the head (p10 %.1f > 30 deg)",
                 r[i].v, r[i].p10);
        EXPECT_TRUE(settled, what);
        /* centrifugal pull over gravity at the content's centre of mass */
        const double pull = r[i].rs * r[i].om * r[i].om / 9.80665;
        if (settled && isfinite(r[i].eq48)) {
            snprintf(what, sizeof what, "%.2f m/s: eq 4.8 has a start and r_s omega^2 = %.2f g "
                     ">= 1.3 g: first out before the top", r[i].v, pull);
            if (pull >= 1.3) EXPECT_TRUE(r[i].start < 90, what);
            else printf("  %.2f m/s: r_s omega^2 = %.2f g < 1.3 g: first out at %.1f deg (no "
                        "before-the-top check)\n", r[i].v, pull, r[i].start);
            snprintf(what, sizeof what, "%.2f m/s: start - eq 4.8 in [0, 50] deg", r[i].v);
            EXPECT_ABS(r[i].start - r[i].eq48, 25, 25, what);
            snprintf(what, sizeof what, "%.2f m/s: p01 - eq 4.8 in [0, 70] deg", r[i].v);
            EXPECT_ABS(r[i].p01 - r[i].eq48, 35, 35, what);
        } else if (settled) {
            snprintf(what, sizeof what, "%.2f m/s: no eq 4.8 start: first out past the top",
                     r[i].v);
            EXPECT_TRUE(r[i].start > 90, what);
        }
        printf("  %.2f m/s: start %.1f, p01 %.1f, p10 %.1f, eq 4.8 %.1f deg, t90-t10 %.3f s, "
               "chute %.1f %%\n", r[i].v, r[i].start, r[i].p01, r[i].p10, r[i].eq48, r[i].tdis,
               100 * r[i].chute / r[i].mass);
    }
    /* through the gravity and mixed speeds: below the book's mixed|centrifugal boundary */
    mdl_ctx *mc = NULL;
    mdl_table81 tab;
    mdl_ctx_create(&mc);
    EXPECT_CODE(mdl_table81_load(mc, NULL, &tab), MDL_OK, "Table 8.1 of the data directory");
    mdl_ctx_free(&mc);
    const double v_mc = mdl_table81_regime_end(&tab, MDL_REGIME_MIXED);
    for (int i = 1; i < n; i++)
        if (r[i].v < v_mc && r[i - 1].v < r[i].v) {
            char what[96];
            snprintf(what, sizeof what, "start angle (p01) rises from %.2f to %.2f m/s",
                     r[i - 1].v, r[i].v);
            EXPECT_TRUE(r[i].p01 > r[i - 1].p01, what);
        }
    return check_summary();
}
