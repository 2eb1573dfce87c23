/* Verification: the throw trajectory of a single sphere leaving a bucket at the head follows
 * eq 4.9-4.10 (book ch. 4.1.3): x = v sin(gamma) t, z = v cos(gamma) t - g t^2 / 2 from the
 * point of release, v and gamma the speed and direction (from the vertical) of the release.
 *
 * One ABS sphere (6 mm, Table 6.1/6.2, G scaled by 1/100 for the step) rides in the bucket that
 * starts nearest the head on the up leg of the validation elevator, buckets on the prescribed
 * rigid path at 1.19 m/s (centrifugal, Table 8.1). The discharge observer (cpl/discharge.h)
 * finds the release (member out of the cavity with zero contact force) and tracks the sphere;
 * the test checks that the sphere is in free flight over the compared window (no contact) and
 * that the tracked path stays within 1 % of the flight distance of eq 4.9-4.10 (velocity Verlet
 * is exact for constant acceleration: the 1 % is the figure; errors of the observer --
 * release taken while still touching the bucket, a wrong axis -- are tens of per cent).
 * Also checked: the release is after the wrap entry and the speed at release is at least the
 * bucket's rigid speed at the sphere's radius (the sphere slides outward before leaving). */
#include <math.h>
#include <stdio.h>

#include "lab_bucket.h"
#include "check.h"
#include "lab_casing.h"
#include "../coupling/cpl_fixture.h"

#include <cpl/discharge.h>
#include <dem/particle.h>

int main(void)
{
    fix_opts o = fix_defaults();
    o.v0_m_s = 1.19, o.f_Hz = 60, o.n_particles = 1, o.prescribed = 1;
    /* the bucket starting highest on the up leg, below the wrap entry */
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    drive_ctx *tmp = NULL;
    if (fix_drive(m, &o, &tmp) || drive_ctx_init(tmp)) return 1;
    const double H = 1.60, r = 0.125;
    double zbest = -1;
    for (int k = 0; k < drive_get_n_buckets(tmp); k++) {
        double p[3];
        drive_get_bucket_pose(tmp, k, p, NULL, NULL, NULL);
        if (p[0] < 0 && p[2] < H - 0.10 && p[2] > zbest) zbest = p[2], o.fill_bucket = k;
    }
    drive_ctx_free(&tmp);
    mdl_ctx_free(&m);
    printf("bucket %d starts at z = %.3f m\n", o.fill_bucket, zbest);
    cpl_sim *sim = NULL;
    if (fix_sim(&o, &sim)) return 1;
    dem_ctx *d = cpl_sim_get_dem(sim);
    double g3[3];
    dem_ctx_get_gravity(d, g3);
    const double g = -g3[2];
    const mdl_bucket b = lab_bucket();
    cpl_discharge_geom geo;
    cpl_discharge *ob = NULL;
    const int k = o.fill_bucket;
    mdl_casing cas;
    EXPECT_CODE(lab_casing(&cas), 0, "the lab casing");
    EXPECT_CODE(cpl_discharge_geom_default(&b, &cas, r, H, g, &geo), CPL_OK, "geometry");
    geo.chute_x_m = 10, geo.shaft_z_m = -10; /* no casing in the fixture: follow the free flight */
    EXPECT_CODE(cpl_discharge_create(&geo, &ob), CPL_OK, "create observer");
    cpl_discharge_set_buckets(ob, 1, &k);
    dem_particle_view pv;
    dem_particle_get_view(d, &pv);
    const long long id = pv.id[0];
    cpl_discharge_set_track_id(ob, id);
    const double dt_obs = 5e-4, window = 0.10;
    double t_rel = NAN;
    int contact_in_window = 0;
    for (int i = 0; i < 4000 && !cpl_discharge_done(ob); i++) {
        if (cpl_sim_advance_to(sim, cpl_sim_get_time(sim) + dt_obs) ||
            cpl_discharge_observe(ob, sim))
            break;
        const double *trk;
        size_t n;
        cpl_discharge_get_track(ob, &trk, &n);
        if (n && isnan(t_rel)) t_rel = trk[0];
        if (!isnan(t_rel) && cpl_sim_get_time(sim) <= t_rel + window + 1e-9) {
            dem_particle_get_view(d, &pv);
            if (pv.fx[0] != 0 || pv.fy[0] != 0 || pv.fz[0] != 0) contact_in_window = 1;
        }
        if (!isnan(t_rel) && cpl_sim_get_time(sim) > t_rel + window) break;
    }
    const cpl_discharge_release *rel;
    size_t nrel = 0;
    EXPECT_TRUE(cpl_discharge_count(ob) == 1, "one pass of the bucket over the head");
    cpl_discharge_get_releases(ob, 0, &rel, &nrel);
    EXPECT_TRUE(nrel == 1, "the sphere was released");
    const double *trk;
    size_t n = 0;
    cpl_discharge_get_track(ob, &trk, &n);
    EXPECT_TRUE(n > 100, "tracked over the window (>= 100 samples)");
    EXPECT_TRUE(!contact_in_window, "free flight over the compared window");
    if (nrel == 1 && n > 1) {
        const double vx = rel[0].v_m_s[0], vz = rel[0].v_m_s[1], x0 = rel[0].x_m[0],
                     z0 = rel[0].x_m[1];
        const double v = hypot(vx, vz), gam = atan2(vx, vz); /* from the vertical, eq 4.9 */
        double worst = 0, dist = 0;
        for (size_t i = 0; i < n; i++) {
            const double t = trk[3 * i] - rel[0].t_s;
            if (t <= 0 || t > window + 1e-9) continue;
            const double xe = x0 + v * sin(gam) * t;               /* eq 4.9 */
            const double ze = z0 + v * cos(gam) * t - 0.5 * g * t * t; /* eq 4.10 */
            const double e = hypot(trk[3 * i + 1] - xe, trk[3 * i + 2] - ze);
            const double s = hypot(xe - x0, ze - z0);
            if (t > 0.01 && e / s > worst) worst = e / s;
            dist = s;
        }
        printf("release at %.1f deg past the wrap entry, t = %.4f s, (x, z) = (%.4f, %.4f) m, "
               "v = %.4f m/s, gamma = %.2f deg; flight distance compared %.4f m\n",
               rel[0].angle_deg, rel[0].t_s, x0, z0, v, gam * 180 / M_PI, dist);
        EXPECT_ABS(worst, 0, 0.01, "max path error / flight distance vs eq 4.9-4.10");
        EXPECT_TRUE(rel[0].angle_deg > 0, "released on the head wrap or later");
        const double rr = hypot(x0, z0 - H), w = o.v0_m_s / r;
        printf("bucket rigid speed at the release radius %.4f m: %.4f m/s\n", rr, w * rr);
        EXPECT_TRUE(v >= 0.98 * w * rr, "release speed >= the bucket's rigid speed there");
    }
    cpl_discharge_free(&ob);
    cpl_sim_free(&sim);
    return check_summary();
}
