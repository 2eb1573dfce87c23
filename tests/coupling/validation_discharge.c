/* Validation (long): the single-bucket discharge test (book ch. 8-10) at the 17 speeds of
 * Table 8.1, or at the speeds given as arguments (frequency_Hz:speed_m_s ...). The bucket with
 * 150 g (examples/validation-discharge.yaml, bucket 12) is followed over the head: every 1 ms the
 * spheres inside its cavity are counted (bucket frame), and each sphere that has left since the
 * last look is attributed to the front lip (local x beyond half the projection: thrown outward,
 * centrifugal) or to the rear (falling off the inner edge, gravity). Reported per speed: the
 * fraction over the front lip, the regime (gravity < 0.3 <= mixed <= 0.7 < centrifugal), and the
 * discharge start angle (bucket rotation past the head-drum top when 10 % of the content has
 * left), with the book's observation (gravity <= 0.69, mixed 0.79, centrifugal >= 0.89 m/s) and
 * eq 4.8 (sin gamma = g / (r_s omega^2), r_s = 0.14 m, the content's radius, eq 10.3).
 * Asserted: the regime at every speed run; printed: start angles against eq 4.8. */
#include <stdlib.h>
#include <string.h>

#include "check.h"

#include <cpl/sim.h>
#include <dem/dem.h>
#include <dem/part.h>
#include <drive/ctx.h>
#include <cpl/discharge.h>
#include <mdl/elevator.h>
#include <mdl/table81.h>

static const char *regime_name(double front)
{
    return front < 0.3 ? "gravity" : front <= 0.7 ? "mixed" : "centrifugal";
}

/* run one speed; 0 on success */
static int run(const char *case_path, double f, double v, double *front, double *start_deg)
{
    mdl_ctx *m;
    mdl_ctx_create(&m);
    mdl_elevator_case *ec = NULL;
    if (mdl_elevator_case_open(m, case_path, &ec)) {
        printf("%s\n", mdl_ctx_errmsg(m));
        return -1;
    }
    const mdl_elevator_settings *S = mdl_elevator_case_get_settings(ec);
    drive_ctx *drv = NULL;
    const double t0[1] = {0}, f0[1] = {f};
    if (drive_ctx_create(mdl_elevator_case_get_machine(ec), &drv) ||
        drive_set_schedule(drv, 1, t0, f0) || drive_set_initial_speed(drv, v))
        return -1;
    cpl_settings cs = cpl_settings_default();
    cs.bucket_material = S->bucket_material;
    cs.bucket_vert = S->bucket_vert, cs.bucket_nv = S->bucket_nv;
    cs.bucket_tri = S->bucket_tri, cs.bucket_nt = S->bucket_nt;
    cs.borrow_dem = 1;
    cs.drum_part[0] = S->drum_first_part, cs.drum_part[1] = S->drum_first_part + 1;
    dem_ctx *d = mdl_elevator_case_get_dem(ec);
    cpl_sim *sim = NULL;
    if (cpl_sim_create(d, drv, &cs, &sim) || cpl_sim_init(sim)) {
        printf("%s\n", cpl_sim_errmsg(sim));
        return -1;
    }
    const int k = 12;
    int part;
    cpl_sim_get_bucket_part(sim, k, &part);
    const double xr = S->bucket.rear_offset_m, xp = xr + S->bucket.projection_m;
    const double hw = 0.5 * S->bucket.width_m, hh = S->bucket.height_m;
    size_t cap = 1 << 16;
    unsigned char *in = calloc(cap, 1);
    double m0 = -1, left = 0, left_front = 0;
    *start_deg = NAN;
    const double H = mdl_elevator_case_get_machine(ec)->head_height_m;
    for (double t = 1e-3; t < 6.0; t += 1e-3) {
        if (cpl_sim_advance_to(sim, t)) break;
        double p[3], R[9], a;
        dem_part_get_pose(d, part, p, R);
        drive_get_bucket_pose(drv, k, NULL, &a, NULL, NULL);
        dem_particle_view pv;
        dem_particle_get_view(d, &pv);
        double mass = 0;
        for (size_t i = 0; i < pv.n; i++) {
            if ((size_t)pv.id[i] >= cap) continue;
            const double dx = pv.x[i] - p[0], dy = pv.y[i] - p[1], dz = pv.z[i] - p[2];
            const double lx = R[0] * dx + R[3] * dy + R[6] * dz;
            const double ly = R[1] * dx + R[4] * dy + R[7] * dz;
            const double lz = R[2] * dx + R[5] * dy + R[8] * dz;
            const int now = lx > xr && lx < xp && fabs(ly) < hw && lz > 0 && lz < hh + 0.01;
            if (now) mass += pv.m[i];
            if (in[pv.id[i]] == 1 && !now && m0 > 0 && p[2] > H - 0.3) {
                left += pv.m[i];
                if (lx > xr + 0.5 * (xp - xr)) left_front += pv.m[i];
                in[pv.id[i]] = 2;
            } else if (now && in[pv.id[i]] == 0) {
                in[pv.id[i]] = 1;
            }
        }
        if (m0 < 0 && t > 0.2) m0 = mass; /* settled content */
        /* rotation past the top: the tangent angle falls from pi/2 (up leg) through 0 (top) */
        if (m0 > 0 && isnan(*start_deg) && left > 0.1 * m0) *start_deg = (M_PI / 2 - a) * 180 / M_PI - 90;
        if (m0 > 0 && left > 0.9 * m0) break;
        if (p[0] > 0 && p[2] < H - 0.4) break; /* the bucket is well down the return leg */
    }
    *front = left > 0 ? left_front / left : NAN;
    printf("  content %.4f kg, left over the head %.4f kg\n", m0, left);
    free(in);
    cpl_sim_free(&sim);
    mdl_elevator_case_close(&ec);
    mdl_ctx_free(&m);
    return 0;
}

int main(int argc, char **argv)
{
    mdl_ctx *mc = NULL;
    mdl_table81 tab;
    mdl_ctx_create(&mc);
    if (mdl_table81_load(mc, NULL, &tab)) return printf("%s\n", mdl_ctx_errmsg(mc)), 1;
    mdl_ctx_free(&mc);
    double fv[2 * MDL_TABLE81_MAX_ROWS];
    int n = 0;
    for (int i = 1; i < argc && n < tab.n; i++)
        if (sscanf(argv[i], "%lf:%lf", &fv[2 * n], &fv[2 * n + 1]) == 2) n++;
    if (!n)
        for (n = 0; n < tab.n; n++)
            fv[2 * n] = tab.row[n].frequency_Hz, fv[2 * n + 1] = tab.row[n].belt_speed_m_s;
    const char *src = getenv("ELEVSIM_SOURCE_DIR");
    char path[4096];
    snprintf(path, sizeof path, "%s/examples/validation-discharge.yaml", src ? src : "../..");
    for (int i = 0; i < n; i++) {
        const double f = fv[2 * i], v = fv[2 * i + 1], om = v / 0.125, rs = 0.14;
        double front, start;
        if (run(path, f, v, &front, &start)) {
            EXPECT_TRUE(0, "run completes");
            continue;
        }
        const char *want = cpl_discharge_regime_name(mdl_table81_regime(&tab, v));
        const double s = 9.81 / (rs * om * om);
        printf("v = %.2f m/s: over the front lip %.2f -> %s (book: %s); start %.1f deg past the "
               "top; eq 4.8 gamma = %s%.1f deg\n", v, front, regime_name(front), want, start,
               s <= 1 ? "" : "none (sin > 1) ", s <= 1 ? asin(s) * 180 / M_PI : 0.0);
        char what[128];
        snprintf(what, sizeof what, "regime at %.2f m/s is the book's %s", v, want);
        EXPECT_TRUE(!strcmp(regime_name(front), want), what);
    }
    return check_summary();
}
