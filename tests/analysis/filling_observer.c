/* The filling observer (cpl/filling.h) on a case with known answers: the validation elevator
 * with the buckets on the rigid belt path at 0.79 m/s (prescribed kinematics, the book's EDEM
 * set-up), N ABS spheres settled in one bucket low on the up leg and M in the bucket ahead, the
 * filling zone a 0.25 m stretch of the up leg that only the filled bucket runs through whole.
 *  - k_phi: the pass's content is the N spheres (count exact, not the M next door), k_phi =
 *    N m / (rho_v V_k) to round-off;
 *  - A = int F ds against a known force: on the straight leg at constant speed the content rests
 *    on the bucket, so the particles' force along the running direction is their weight m g
 *    and A = m g s (tolerance 1 %: settling jitter of the bed, G scaled down 100x);
 *  - Q_h of eq 4.1 from that pass = m v / t_k * 3.6 (0.1 %: the measured mean speed is the chord
 *    speed of the attachment points, on the wraps 1e-5 below the path speed);
 *  - a sphere thrown across the discharge plane counts as delivered once; one beyond it at
 *    create does not; when it leaves the domain, circulation brings it back in the return box;
 *  - the files are written and refused settings are named. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cpl/filling.h>
#include <cpl/sim.h>
#include <dem/dem.h>
#include <dem/part.h>
#include <drive/ctx.h>
#include <mdl/bucket.h>
#include <mdl/bucket_volume.h>
#include <mdl/machine.h>

#include "lab_bucket.h"
#include "check.h"

#define V_BELT 0.79
#define RAD 0.003

static int make_drive(mdl_ctx *m, drive_ctx **out)
{
    char path[4096];
    drive_params p;
    *out = NULL;
    if (mdl_machine_path(m, "validation-elevator", path, sizeof path) ||
        mdl_machine_load(m, path, &p) || drive_ctx_create(&p, out))
        return -1;
    const double t[1] = {0}, f[1] = {40};
    return drive_set_schedule(*out, 1, t, f) || drive_set_initial_speed(*out, V_BELT);
}

/* spheres on a lattice in the cavity of a bucket at pose (pos, a), moving with it */
static int fill(dem_ctx *d, const mdl_bucket *b, const double pos[3], double a, int n, int mat)
{
    double R[9];
    cpl_bucket_rotation(a, R);
    const double gap = 2.05 * RAD;
    const double x0 = b->rear_offset_m + b->wall_m + 1.1 * RAD;
    const double x1 = b->rear_offset_m + b->projection_m - b->height_m * tan(b->front_tilt_rad);
    const double y0 = -0.5 * b->width_m + b->wall_m + 1.1 * RAD, z0 = b->wall_m + 1.1 * RAD;
    const int nx = (int)((x1 - x0) / gap), ny = (int)(-2 * y0 / gap) + 1;
    int added = 0;
    for (int kz = 0; added < n && kz < 40; kz++)
        for (int ky = 0; added < n && ky < ny; ky++)
            for (int kx = 0; added < n && kx < nx; kx++) {
                const double l[3] = {x0 + kx * gap, y0 + ky * gap, z0 + kz * gap};
                double w[3];
                for (int i = 0; i < 3; i++)
                    w[i] = pos[i] + R[3 * i] * l[0] + R[3 * i + 1] * l[1] + R[3 * i + 2] * l[2];
                dem_particle p = {.x_m = {w[0], w[1], w[2]}, .v_m_s = {0, 0, V_BELT},
                                  .radius_m = RAD, .material = mat};
                if (dem_particle_add(d, &p, 0, NULL)) return -1;
                added++;
            }
    return 0;
}

int main(void)
{
    const int N = 150, M = 20;
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    drive_ctx *drv = NULL, *probe = NULL;
    dem_ctx *d = NULL;
    if (make_drive(m, &drv) || make_drive(m, &probe) || drive_ctx_init(probe)) {
        fprintf(stderr, "drive: %s %s\n", mdl_ctx_errmsg(m), drv ? drive_ctx_errmsg(drv) : "");
        return 1;
    }
    /* the lowest bucket on the straight up leg above z = 0.05 m, and the one ahead of it */
    const int nb = drive_get_n_buckets(probe);
    int kf = -1;
    double zf = INFINITY, pf[3] = {0}, af = 0;
    for (int k = 0; k < nb; k++) {
        double p[3], a, v[3], om;
        drive_get_bucket_pose(probe, k, p, &a, v, &om);
        if (p[0] < 0 && p[2] > 0.05 && p[2] < 1.0 && fabs(a - M_PI / 2) < 1e-6 && p[2] < zf)
            kf = k, zf = p[2], memcpy(pf, p, sizeof p), af = a;
    }
    int ka = -1;
    double pa[3] = {0}, aa = 0, za = INFINITY;
    for (int k = 0; k < nb; k++) {
        double p[3], a, v[3], om;
        drive_get_bucket_pose(probe, k, p, &a, v, &om);
        if (p[0] < 0 && p[2] > zf + 0.1 && p[2] < za && fabs(a - M_PI / 2) < 1e-6)
            ka = k, za = p[2], memcpy(pa, p, sizeof p), aa = a;
    }
    drive_ctx_free(&probe);
    EXPECT_TRUE(kf >= 0 && ka >= 0, "a bucket low on the up leg and one ahead found");
    if (kf < 0 || ka < 0) return check_summary();
    printf("     filled bucket %d at z = %.4f m, bucket ahead %d at z = %.4f m\n", kf, zf, ka, za);

    int rc = dem_ctx_create(&d);
    int mp = 0, mb = 0;
    const dem_material abs_p = {"ABS particles", 1780, 0, 8.89e8 * 0.01, 0.35};
    const dem_material abs_b = {"ABS printed", 1780, 0, 8.89e8 * 0.01, 0.35};
    if (!rc) rc = dem_material_add(d, &abs_p, &mp) || dem_material_add(d, &abs_b, &mb);
    dem_pair pp = dem_pair_default(), pb = dem_pair_default(), bb = dem_pair_default();
    pp.restitution = 0.49, pp.mu_s = 0.40, pp.mu_r = 0.021;
    pb.restitution = 0.34, pb.mu_s = 0.54, pb.mu_r = 0.024;
    if (!rc) rc = dem_pair_set(d, mp, mp, &pp) || dem_pair_set(d, mp, mb, &pb) ||
                  dem_pair_set(d, mb, mb, &bb);
    /* the domain ends at x = 0.45 m: the thrown sphere leaves it (circulation check) */
    const double lo[3] = {-0.5, -0.2, -0.5}, hi[3] = {0.45, 0.2, 2.0};
    if (!rc) rc = dem_ctx_set_seed(d, 3) || dem_ctx_set_radius_range(d, RAD, RAD) ||
                  dem_ctx_set_max_impact_speed(d, 3.0) || dem_ctx_set_domain(d, lo, hi);
    mdl_bucket b = lab_bucket();
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    if (!rc) rc = mdl_bucket_mesh(m, &b, vert, tri);
    if (!rc) rc = fill(d, &b, pf, af, N, mp) || fill(d, &b, pa, aa, M, mp);
    /* one sphere thrown across the discharge plane x = 0.32 m (z = 1.2 m, clear of the
     * buckets), one beyond it from the start */
    dem_particle thrown = {.x_m = {0.30, 0, 1.2}, .v_m_s = {1.0, 0, 0}, .radius_m = RAD,
                           .material = mp};
    dem_particle beyond = {.x_m = {0.40, 0.05, 1.2}, .radius_m = RAD, .material = mp};
    if (!rc) rc = dem_particle_add(d, &thrown, 0, NULL) || dem_particle_add(d, &beyond, 0, NULL);
    /* two spheres that fall past the filled bucket and are just outside it (8 mm in front of its
     * front lip, 8 mm beside its side wall, mid height) when the pass closes at T = 0.30 m / v:
     * dropped from g T^2 / 2 above, moving up with the bucket (they touch nothing on the way) */
    const double T = 0.30 / V_BELT, drop = 0.5 * 9.81 * T * T;
    const double lout[2][3] = {{b.rear_offset_m + b.projection_m + 0.008 + RAD, 0, 0.035},
                               {0.03, 0.5 * b.width_m + 0.008 + RAD, 0.035}};
    for (int i = 0; i < 2 && !rc; i++) {
        double R[9];
        cpl_bucket_rotation(af, R);
        dem_particle q = {.v_m_s = {0, 0, V_BELT}, .radius_m = RAD, .material = mp};
        for (int c = 0; c < 3; c++)
            q.x_m[c] = pf[c] + R[3 * c] * lout[i][0] + R[3 * c + 1] * lout[i][1] +
                       R[3 * c + 2] * lout[i][2] + (c == 2 ? drop : 0);
        rc = dem_particle_add(d, &q, 0, NULL);
    }
    if (rc) {
        fprintf(stderr, "setup: %s %s\n", mdl_ctx_errmsg(m), dem_ctx_errmsg(d));
        return 1;
    }
    cpl_settings cs = cpl_settings_default();
    cs.bucket_material = mb;
    cs.bucket_vert = vert, cs.bucket_nv = MDL_BUCKET_NV;
    cs.bucket_tri = tri, cs.bucket_nt = MDL_BUCKET_NT;
    cs.prescribed_speed_m_s = V_BELT;
    cpl_sim *sim = NULL;
    rc = cpl_sim_create(d, drv, &cs, &sim);
    if (!rc) rc = cpl_sim_init(sim);
    if (rc) {
        fprintf(stderr, "sim: %s\n", cpl_sim_errmsg(sim));
        return 1;
    }

    /* refused settings */
    cpl_filling_settings fs = cpl_filling_settings_default();
    cpl_filling *f = NULL;
    char msg[512] = "";
    fs.bulk_density_kg_m3 = -1;
    EXPECT_CODE(cpl_filling_create(sim, &fs, &f, msg, sizeof msg), CPL_E_INPUT,
                "negative bulk density refused");
    EXPECT_HAS(msg, "bulk_density_kg_m3", "the message names the setting");
    EXPECT_TRUE(f == NULL, "no observer on failure");
    fs = cpl_filling_settings_default();
    fs.bulk_density_kg_m3 = 0.60 * 1780; /* the ABS spheres at random loose packing */
    fs.zone_from_m = fs.zone_to_m = 0.3;
    EXPECT_CODE(cpl_filling_create(sim, &fs, &f, msg, sizeof msg), CPL_E_INPUT,
                "an empty zone refused");
    EXPECT_HAS(msg, "zone", "the message names the zone");

    fs = cpl_filling_settings_default();
    fs.bulk_density_kg_m3 = 0.60 * 1780; /* the ABS spheres at random loose packing */
    fs.bucket_vert = vert, fs.bucket_nv = MDL_BUCKET_NV;
    fs.bucket_tri = tri, fs.bucket_nt = MDL_BUCKET_NT;
    fs.zone_from_m = zf + 0.05; /* on the up leg the path coordinate is z */
    fs.zone_to_m = zf + 0.30;
    fs.discharge_x_m = 0.32;
    fs.discharge_z_m = 1.0;
    /* circulation: what leaves the domain re-enters in a free box off the buckets' path */
    const double rlo[3] = {0.35, -0.02, 0.10}, rhi[3] = {0.40, 0.02, 0.15};
    for (int q = 0; q < 3; q++) fs.return_lo_m[q] = rlo[q], fs.return_hi_m[q] = rhi[q];
    fs.return_radius_m = RAD;
    fs.return_material = mp;
    const size_t n_before = dem_particle_count(cpl_sim_get_dem(sim));
    rc = cpl_filling_create(sim, &fs, &f, msg, sizeof msg);
    EXPECT_CODE(rc, CPL_OK, "observer created");
    if (rc) {
        printf("     %s\n", msg);
        return check_summary();
    }
    const double t_end = (0.30 + 0.02) / V_BELT; /* past the zone's end */
    for (double t = 1e-3; t <= t_end + 1e-9 && !rc; t += 1e-3) {
        rc = cpl_sim_advance_to(sim, t);
        if (!rc) rc = cpl_filling_observe(f, sim);
    }
    EXPECT_CODE(rc, CPL_OK, "run and observations");
    if (rc) printf("     %s %s\n", cpl_sim_errmsg(sim), cpl_filling_errmsg(f));
    cpl_filling_results r;
    cpl_filling_get_results(f, &r);
    EXPECT_TRUE(r.n_passes == 1, "exactly one pass (the filled bucket; the one ahead started "
                                 "inside the zone)");
    const double mp_kg = 1780 * 4.0 / 3.0 * M_PI * RAD * RAD * RAD, g = 9.81;
    double Vk;
    mdl_bucket_volume *bv = NULL;
    mdl_bucket_volume_create_parametric(m, &b, &bv);
    mdl_bucket_volume_get_brim(bv, NULL, &Vk);
    mdl_bucket_volume_free(&bv);
    EXPECT_REL(r.V_k_m3, Vk, 1e-12, "V_k of the observer [m^3]");
    if (r.n_passes >= 1) {
        const cpl_filling_pass *p = &r.pass[0];
        EXPECT_TRUE(p->bucket == kf, "the pass is the filled bucket's");
        EXPECT_TRUE(p->content_count == N, "content count = the spheres filled in");
        printf("     content %ld spheres, %.6g kg\n", p->content_count, p->content_kg);
        const double kphi = N * mp_kg / (fs.bulk_density_kg_m3 * Vk);
        EXPECT_REL(p->k_phi, kphi, 1e-9, "k_phi = N m / (rho_v V_k)");
        EXPECT_REL(p->path_m, 0.25, 0.01, "path run in the zone [m] (zone length, +- one window)");
        const double want = N * mp_kg * g * p->path_m;
        EXPECT_REL(p->work_J, want, 0.01, "A = int F ds = m g s on the leg [J]");
        EXPECT_REL(p->force_mean_N, N * mp_kg * g, 0.01, "F_hs = A / s = m g [N]");
        EXPECT_REL(p->A_h_J_kg, g * p->path_m, 0.01, "A_h = A / (V_k k_phi rho_v) = g s [J/kg]");
        EXPECT_REL(r.Q_h_eq41_t_h, p->content_kg * V_BELT / r.pitch_m * 3.6, 1e-3,
                   "Q_h eq 4.1 = m v / t_k 3.6 [t/h]");
        EXPECT_REL(r.belt_speed_m_s, V_BELT, 1e-4, "mean bucket speed [m/s]");
    }
    EXPECT_REL(r.delivered_kg, mp_kg, 1e-9, "delivered: the thrown sphere only [kg]");
    double lost_kg;
    const long lost = dem_ctx_get_lost(cpl_sim_get_dem(sim), &lost_kg);
    printf("     left the domain: %ld (%.4g kg); returned %ld\n", lost, lost_kg, r.returned);
    EXPECT_TRUE(lost == 1, "circulation: the thrown sphere left the domain");
    EXPECT_TRUE(r.returned == 1 && r.return_owed == 0, "circulation: it re-entered once");
    EXPECT_REL(r.returned_kg, lost_kg, 1e-9, "circulation: returned mass = mass lost [kg]");
    EXPECT_TRUE(dem_particle_count(cpl_sim_get_dem(sim)) == n_before,
                "circulation: the particle count is kept");
    {
        dem_particle_view v;
        dem_particle_get_view(cpl_sim_get_dem(sim), &v);
        int in_box = 0; /* the newest particle (largest id) */
        size_t inew = 0;
        for (size_t i = 0; i < v.n; i++)
            if (v.id[i] > v.id[inew]) inew = i;
        /* it fell from rest for at most the run's last 0.25 s: within the box's x and y */
        in_box = v.x[inew] >= rlo[0] && v.x[inew] <= rhi[0] && v.y[inew] >= rlo[1] &&
                 v.y[inew] <= rhi[1] && v.z[inew] <= rhi[2];
        EXPECT_TRUE(in_box, "circulation: the new particle entered in the return box");
    }
    size_t n;
    const double *ts, *F, *S, *W;
    EXPECT_CODE(cpl_filling_get_series(f, kf, &n, &ts, &F, &S, &W), CPL_OK, "series");
    EXPECT_TRUE(n == (size_t)llround(t_end / 1e-3), "one window per observation");
    EXPECT_CODE(cpl_filling_get_series(f, nb, &n, &ts, &F, &S, &W), CPL_E_INPUT,
                "series of a bucket out of range refused");
    EXPECT_CODE(cpl_filling_write(f, "filling_observer"), CPL_OK, "files written");
    FILE *fp = fopen("filling_observer_fill_passes.csv", "r");
    char line[512] = "";
    if (fp) {
        if (!fgets(line, sizeof line, fp)) line[0] = 0;
        fclose(fp);
    }
    EXPECT_HAS(line, "work_J", "passes CSV has its header with units");
    EXPECT_CODE(cpl_filling_write(f, "/nonexistent-dir/x"), CPL_E_IO, "unwritable path refused");
    EXPECT_HAS(cpl_filling_errmsg(f), "/nonexistent-dir/x", "the message names the path");
    cpl_filling_free(&f);
    EXPECT_TRUE(f == NULL, "free sets the handle to NULL");
    cpl_sim_free(&sim);
    mdl_ctx_free(&m);
    return check_summary();
}
