/* Direct-flow filling drag, eq 4.11 of the book in its momentum form: a stream of
 * 0.3 kg/s of ABS spheres (G scaled by 0.01, stated), thrown down at 1 m/s from a patch 0.10 m
 * above the rim of a bucket rising on the up leg at v = 0.79 m/s (prescribed kinematics: the
 * bucket speed is exactly v; the patch lies below the next bucket up), for 0.06 s; the run goes
 * on to 0.135 s so that the content comes to rest in the bucket. Momentum of the content: the
 * bucket must supply, beyond the content's weight, each entering particle's change of velocity
 * from -v_1 (its downward entry speed) to +v:
 *     integral of (-F_z - g M_content) dt  =  sum over entering particles m_i (v_1,i + v)
 * which, per unit time, is F_s = q (v_1 + v), eq 4.11 with q = V_k k_phi rho_v v / t_k the
 * mass flow into the bucket. F_z: the particles' force on the bucket from the coupling's
 * impulse counter (cpl_sim_get_bucket_impulse), M_content and v_1 from the particles inside
 * the cavity, checked every step. Tolerance 5 %: the entry speed is taken at the step a centre
 * crosses into the cavity box (the particle still falls a little inside it), and rebounds. */
#include "lab_bucket.h"
#include "check.h"
#include "cpl_fixture.h"

#include <string.h>

#include <dem/insert.h>

static int inside(const double p[3], const double R[9], const mdl_bucket *b, double x,
                  double y, double z)
{
    const double dx = x - p[0], dy = y - p[1], dz = z - p[2];
    const double lx = R[0] * dx + R[3] * dy + R[6] * dz; /* R^T (x - p) */
    const double ly = R[1] * dx + R[4] * dy + R[7] * dz;
    const double lz = R[2] * dx + R[5] * dy + R[8] * dz;
    return lx > b->rear_offset_m && lx < b->rear_offset_m + b->projection_m &&
           fabs(ly) < 0.5 * b->width_m && lz > 0 && lz < b->height_m;
}

int main(void)
{
    (void)fix_sim; /* the fixture's full sim is not used: the stream needs an inserter first */
    fix_opts o = fix_defaults();
    o.n_particles = 0, o.prescribed = 1, o.fill_bucket = 12;
    const double v = o.v0_m_s, q = 0.3, t_feed = 0.06, T = 0.135, g = 9.81;
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    drive_ctx *drv = NULL, *tmp = NULL;
    dem_ctx *d = NULL;
    if (fix_drive(m, &o, &drv) || fix_drive(m, &o, &tmp) || drive_ctx_init(tmp)) return 1;
    double pos[3], a, vb[3], om;
    drive_get_bucket_pose(tmp, o.fill_bucket, pos, &a, vb, &om);
    drive_ctx_free(&tmp);
    printf("bucket %d at (%.4f, %.4f) m, angle %.4f rad\n", o.fill_bucket, pos[0], pos[2], a);
    int rc = dem_ctx_create(&d), mp = 0, mb = 0;
    const dem_material abs_p = {"ABS particles", 1780, 0, 8.89e8 * o.G_scale, 0.35};
    const dem_material abs_b = {"ABS printed", 1780, 0, 8.89e8 * o.G_scale, 0.35};
    if (!rc) rc = dem_material_add(d, &abs_p, &mp) || dem_material_add(d, &abs_b, &mb);
    dem_pair pp = dem_pair_default(), pb = dem_pair_default(), bb = dem_pair_default();
    pp.restitution = 0.49, pp.mu_s = 0.40, pp.mu_r = 0.021;
    pb.restitution = 0.34, pb.mu_s = 0.54, pb.mu_r = 0.024;
    if (!rc) rc = dem_pair_set(d, mp, mp, &pp) || dem_pair_set(d, mp, mb, &pb) ||
                  dem_pair_set(d, mb, mb, &bb);
    if (!rc) rc = dem_ctx_set_seed(d, o.seed) || dem_ctx_set_radius_range(d, 0.003, 0.003) ||
                  dem_ctx_set_max_impact_speed(d, 3.0);
    mdl_bucket b = lab_bucket();
    /* the stream: a patch over the middle of the cavity opening (world x = pos_x - local x on
     * the up leg), 0.10 m above the rim, thrown down at 1 m/s (clear of the patch at once) */
    dem_insert_spec is = dem_insert_spec_default();
    is.name = "stream";
    is.region.type = "rectangle";
    const double xa = b.rear_offset_m + b.wall_m + 0.012, xb = b.rear_offset_m + 0.045;
    const double zs = pos[2] + b.height_m + 0.10;
    const double c0[3] = {pos[0] - xb, -0.025, zs}, e1[3] = {xb - xa, 0, 0}, e2[3] = {0, 0.05, 0};
    memcpy(is.region.corner_m, c0, sizeof c0);
    memcpy(is.region.edge1_m, e1, sizeof e1);
    memcpy(is.region.edge2_m, e2, sizeof e2);
    is.size.type = "constant", is.size.radius_m = 0.003;
    is.material = mp;
    is.mass_rate_kg_s = q, is.duration_s = t_feed;
    is.v_m_s[2] = -1.0;
    if (!rc) rc = dem_insert_add(d, &is, NULL);
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    if (!rc) rc = mdl_bucket_mesh(m, &b, vert, tri);
    if (rc) {
        fprintf(stderr, "setup: %s %s\n", mdl_ctx_errmsg(m), d ? dem_ctx_errmsg(d) : "");
        return 1;
    }
    mdl_ctx_free(&m);
    cpl_settings s = cpl_settings_default();
    s.bucket_material = mb;
    s.bucket_vert = vert, s.bucket_nv = MDL_BUCKET_NV;
    s.bucket_tri = tri, s.bucket_nt = MDL_BUCKET_NT;
    s.prescribed_speed_m_s = v;
    cpl_sim *sim = NULL;
    rc = cpl_sim_create(d, drv, &s, &sim);
    if (!rc) rc = cpl_sim_init(sim);
    EXPECT_CODE(rc, CPL_OK, "coupled sim with a stream");
    if (rc) return printf("%s\n", cpl_sim_errmsg(sim)), check_summary();
    int part;
    cpl_sim_get_bucket_part(sim, o.fill_bucket, &part);
    const double dt = dem_ctx_get_dt(d);
    unsigned char *seen = calloc(1 << 16, 1);
    double lhs = 0, rhs = 0, J0[3], H0[3], v1m = 0, min = 0;
    cpl_sim_get_bucket_impulse(sim, o.fill_bucket, J0, H0);
    while (!rc && cpl_sim_get_time(sim) < T - 0.5 * dt) {
        rc = cpl_sim_advance_to(sim, cpl_sim_get_time(sim) + dt);
        double J[3], H[3], p[3], R[9], M = 0;
        cpl_sim_get_bucket_impulse(sim, o.fill_bucket, J, H);
        dem_part_get_pose(d, part, p, R);
        dem_particle_view pv;
        dem_particle_get_view(d, &pv);
        for (size_t i = 0; i < pv.n; i++) {
            if (!inside(p, R, &b, pv.x[i], pv.y[i], pv.z[i]) || pv.id[i] >= (1 << 16)) continue;
            M += pv.m[i];
            if (!seen[pv.id[i]]) { /* enters now: it must be brought from v_z to +v */
                seen[pv.id[i]] = 1;
                rhs += pv.m[i] * (v - pv.vz[i]);
                v1m += pv.m[i] * -pv.vz[i], min += pv.m[i];
            }
        }
        lhs += -(J[2] - J0[2]) - g * M * dt; /* impulse beyond the content's weight */
        memcpy(J0, J, sizeof J);
    }
    EXPECT_CODE(rc, CPL_OK, "run");
    dem_particle_view pv;
    dem_particle_get_view(d, &pv);
    double mtot = 0, vzc = 0;
    for (size_t i = 0; i < pv.n; i++) mtot += pv.m[i], vzc += pv.m[i] * pv.vz[i];
    printf("fed %.4f kg (%zu spheres), entered %.4f kg, mean entry speed v_1 %.3f m/s; content "
           "mean v_z at the end %.4f m/s (bucket %.2f)\n", mtot, pv.n, min, v1m / min,
           vzc / mtot, v);
    printf("impulse beyond the weight %.5f N s; sum m (v_1 + v) %.5f N s; mean drag over the "
           "feed %.4f N, q (v_1 + v) = %.4f N (q = fed mass / feed time %.4f kg/s)\n", lhs, rhs,
           lhs / t_feed, mtot / t_feed * (v1m / min + v), mtot / t_feed);
    EXPECT_REL(min, mtot, 0.05, "the stream is caught (entered / fed mass)");
    EXPECT_REL(vzc / mtot, v, 0.05, "content at rest in the bucket at the end [m/s]");
    EXPECT_REL(lhs, rhs, 0.05, "drag impulse vs eq 4.11 momentum, sum m (v_1 + v) [N s]");
    free(seen);
    cpl_sim_free(&sim);
    return check_summary();
}
