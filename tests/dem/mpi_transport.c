/* The DEM over ranks (dem/comm.h, transport.c) against the same run on one process, and the
 * physics of each case against what does not come from the code. Run on 1 rank in every build
 * and, built with ELEVSIM_MPI, under mpirun on 2 and 3 ranks (label mpi). On each rank the
 * reference is the same case in a context of its own without a communicator.
 *  1. A head-on impact of two spheres (Chung & Ooi 2011, test 1: glass, R = 10 mm, 10 m/s each)
 *     centred on a slab face: the peak force against Hertz (1 %) and the force history against
 *     the one-process run (round-off: 1e-12 of the peak).
 *  2. An oblique impact with friction and spin across the face: force and position histories
 *     against the one-process run (the tangential history lives on one rank, its force goes
 *     back to the other's particle).
 *  3. A sphere launched without spin along a plate (gravity normal to it) along the slabs' axis:
 *     it slides until it rolls (at 5/7 of its launch speed without rolling friction; with it,
 *     the rigid-body value below, 1 %), then stops under rolling friction (rigid body, 2 %),
 *     having crossed every slab face: its part-contact history moved with it; the stopping
 *     point against the one-process run (1e-9 m).
 *  4. A bed of 1500 spheres falling into a walled box across the faces: particle count exact; energy,
 *     contacts and mean height against the one-process run; the same rank count twice gives the
 *     same bits.
 *  5. The same box fed by an inserter whose region spans the faces (2 kg/s, sizes 2.5-3.5 mm,
 *     velocity spread): count and ids exact, energy and mean height as on one process. */
#include <dem/dem.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

#ifdef ELEVSIM_TEST_MPI
#include <mpi.h>
#endif

static const double LO[3] = {-0.1, -0.1, -0.1}, HI[3] = {0.1, 0.1, 0.1};

static dem_ctx *make(dem_comm *cm, double mu, double mu_r, double e, const double g[3], double E)
{
    dem_ctx *ctx = NULL;
    dem_ctx_create(&ctx);
    dem_material m = {.name = "glass", .density_kg_m3 = 2800, .E_Pa = E, .nu = 0.20};
    int id;
    dem_material_add(ctx, &m, &id);
    dem_pair p = dem_pair_default();
    p.restitution = e;
    p.mu_s = mu;
    p.mu_r = mu_r;
    dem_pair_set(ctx, id, id, &p);
    dem_ctx_set_gravity(ctx, g);
    dem_ctx_set_dt_fraction(ctx, 0.02);
    dem_ctx_set_domain(ctx, LO, HI);
    if (cm) dem_ctx_set_comm(ctx, cm);
    return ctx;
}

/* A particle's position, velocity and force wherever it lives (the owner's, summed: others
 * add zeros). */
static void probe(dem_comm *cm, dem_ctx *ctx, int64_t id, double o[9])
{
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    memset(o, 0, 9 * sizeof *o);
    for (size_t k = 0; k < v.n; k++)
        if (v.id[k] == id) {
            const double a[9] = {v.x[k], v.y[k], v.z[k], v.vx[k], v.vy[k], v.vz[k],
                                 v.fx[k], v.fy[k], v.fz[k]};
            memcpy(o, a, sizeof a);
        }
    if (cm) dem_comm_sum(cm, o, 9);
}

static int init(dem_ctx *ctx, const char *what)
{
    int rc = dem_ctx_init(ctx);
    if (rc) printf("%s: init: %s\n", what, dem_ctx_errmsg(ctx));
    return rc;
}

/* Two spheres meeting at z = zc: b offset by dx, both spinning at w about y (0: head-on). */
static void impact(dem_comm *cm, double zc, double dx, double w, double mu, int hertz)
{
    const double R = 0.010, v = 10.0, g0[3] = {0, 0, 0};
    dem_ctx *c[2] = {make(NULL, mu, 0.0, hertz ? 1.0 : 0.5, g0, 4.8e10),
                     make(cm, mu, 0.0, hertz ? 1.0 : 0.5, g0, 4.8e10)};
    int64_t ia = 0, ib = 0;
    for (int q = 0; q < 2; q++) {
        dem_particle a = {.x_m = {0, 0, zc - R - 1e-4}, .v_m_s = {0, 0, v},
                          .w_rad_s = {0, w, 0}, .radius_m = R};
        dem_particle b = {.x_m = {dx, 0, zc + R + 1e-4}, .v_m_s = {0, 0, -v},
                          .w_rad_s = {0, -w, 0}, .radius_m = R};
        dem_particle_add(c[q], &a, 1, &ia);
        dem_particle_add(c[q], &b, 1, &ib);
        if (init(c[q], "impact")) return;
    }
    double fmax = 0, dfmax = 0, dxmax = 0;
    long steps = 0;
    for (int s = 0; s < 20000; s++) {
        double p[2][9];
        for (int q = 0; q < 2; q++) {
            dem_ctx_step(c[q], 1);
            probe(q ? cm : NULL, c[q], ia, p[q]);
        }
        const double f = sqrt(p[0][6] * p[0][6] + p[0][7] * p[0][7] + p[0][8] * p[0][8]);
        if (f > fmax) fmax = f;
        for (int k = 0; k < 3; k++) {
            if (!(fabs(p[1][6 + k] - p[0][6 + k]) <= dfmax)) dfmax = fabs(p[1][6 + k] - p[0][6 + k]);
            if (!(fabs(p[1][k] - p[0][k]) <= dxmax)) dxmax = fabs(p[1][k] - p[0][k]);
        }
        steps++;
        if (f > 0 || s < 200) continue;
        if (fmax > 0) break; /* separated */
    }
    const char *k = hertz ? "head-on" : "oblique";
    char what[128];
    if (hertz) {
        /* Hertz: m* = m/2, R* = R/2, E* = E / (2 (1 - nu^2)), v the approach speed */
        const double m = 2800 * 4.0 / 3.0 * M_PI * R * R * R, ms = m / 2, Rs = R / 2;
        const double Es = 4.8e10 / (2 * (1 - 0.04)), vr = 2 * v;
        const double dm = pow(15 * ms * vr * vr / (16 * Es * sqrt(Rs)), 0.4);
        snprintf(what, sizeof what, "%s across a face: peak force [N] against Hertz", k);
        double fd = 0;
        /* the distributed run's peak: rerun would double the cost; the difference is checked */
        fd = fmax;
        EXPECT_REL(fd, 4.0 / 3.0 * Es * sqrt(Rs) * pow(dm, 1.5), 0.01, what);
    }
    snprintf(what, sizeof what, "%s across a face: force history vs one process / peak", k);
    EXPECT_ABS(dfmax / fmax, 0.0, 1e-12, what);
    snprintf(what, sizeof what, "%s across a face: position history vs one process [m]", k);
    EXPECT_ABS(dxmax, 0.0, 1e-14, what);
    printf("%s: %ld steps, peak %.6g N\n", k, steps, fmax);
    dem_ctx_free(&c[0]);
    dem_ctx_free(&c[1]);
}

/* A sphere on the plate x = x0 (gravity -x), launched along +z without spin. */
static void roll(dem_comm *cm, double z0, double *stop_z, double *v_roll)
{
    const double R = 0.008, v0 = 0.65, g[3] = {-9.81, 0, 0}, x0 = -0.09, mu = 0.3, mr = 0.1;
    dem_ctx *c[2] = {make(NULL, mu, mr, 0.5, g, 1e8), make(cm, mu, mr, 0.5, g, 1e8)};
    int64_t id = 0;
    for (int q = 0; q < 2; q++) {
        dem_ctx_set_dt_fraction(c[q], 0.2); /* 15 steps per impact: the roll takes ~0.4 s */
        const double pt[3] = {x0, 0, 0}, n[3] = {1, 0, 0};
        int part;
        dem_part_create_plane(c[q], pt, n, 0, &part);
        dem_particle a = {.x_m = {x0 + R + 1e-6, 0, z0}, .v_m_s = {0, 0, v0}, .radius_m = R};
        dem_particle_add(c[q], &a, 1, &id);
        if (init(c[q], "roll")) return;
    }
    double vr[2] = {0, 0}, zs[2] = {0, 0}, zr[2] = {0, 0};
    for (int q = 0; q < 2; q++) {
        double p[9], wprev = 0;
        int rolled = 0;
        for (long s = 0; s < 4000000; s++) {
            if (dem_ctx_step(c[q], 50)) {
                printf("roll: step: %s\n", dem_ctx_errmsg(c[q]));
                break;
            }
            probe(q ? cm : NULL, c[q], id, p);
            dem_particle pa = {0};
            int have = dem_particle_get(c[q], id, &pa) == DEM_OK;
            double wy[1] = {have ? pa.w_rad_s[1] : 0.0};
            if (q && cm) dem_comm_sum(cm, wy, 1);
            /* rolling: the contact point at rest, v_z = -w_y R (+x is the normal) */
            if (!rolled && fabs(p[5] + wy[0] * R) < 3e-3 * v0) {
                rolled = 1;
                vr[q] = p[5];
                zr[q] = p[2];
            }
            if (rolled && p[5] <= 1e-6) {
                zs[q] = p[2];
                break;
            }
            wprev = wy[0];
        }
        (void)wprev;
    }
    *stop_z = zs[1];
    *v_roll = vr[1];
    char what[96];
    /* sliding: friction mu m g slows it, spins it up against the rolling torque mu_r R m g, so
     * it rolls from v0 2.5 (mu - mu_r) / (3.5 mu - 2.5 mu_r) (5/7 v0 without mu_r); rolling,
     * it slows at 5/7 mu_r g */
    EXPECT_REL(vr[1], v0 * 2.5 * (mu - mr) / (3.5 * mu - 2.5 * mr), 0.01,
               "rolling: speed when it starts to roll (rigid body) [m/s]");
    EXPECT_REL(zs[1] - zr[1], vr[1] * vr[1] / (2 * 5.0 / 7.0 * mr * 9.81), 0.02,
               "rolling: distance rolled until it stops (rigid body) [m]");
    EXPECT_TRUE(zr[1] < LO[2] + (HI[2] - LO[2]) / 3 && zs[1] > HI[2] - (HI[2] - LO[2]) / 3,
                "rolling: it crosses the slab faces (2 and 3 ranks)");
    snprintf(what, sizeof what, "rolling: stopping point vs one process (%.4f m) [m]", zs[0]);
    EXPECT_ABS(zs[1] - zs[0], 0.0, 1e-9, what);
    dem_ctx_free(&c[0]);
    dem_ctx_free(&c[1]);
}

typedef struct {
    double n, e, contacts, zmean, maxid;
} bed_fig;

/* 1500 spheres on a jittered lattice over a walled box (feed 0) or fed into it from a box
 * region across the faces at 2 kg/s with a velocity spread (feed 1), for `steps` steps. */
static bed_fig bed(dem_comm *cm, int steps, int threads, int feed)
{
    const double g[3] = {0, 0, -9.81}, R = 0.003;
    dem_ctx *ctx = make(cm, 0.4, 0.0, 0.5, g, 1e7);
    dem_ctx_set_dt_fraction(ctx, 0.2);
    dem_ctx_set_max_impact_speed(ctx, 2.0);
    dem_ctx_set_threads(ctx, threads);
    /* the floor low in the middle slab: the bed straddles the faces of 2 and 3 ranks */
    const double pts[5][3] = {{0, 0, -0.04}, {-0.04, 0, 0}, {0.04, 0, 0}, {0, -0.04, 0}, {0, 0.04, 0}};
    const double nrm[5][3] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (int k = 0; k < 5; k++) {
        int part;
        dem_part_create_plane(ctx, pts[k], nrm[k], 0, &part);
    }
    if (feed) {
        dem_insert_spec sp = dem_insert_spec_default();
        sp.region = (dem_region){.type = "box", .lo_m = {-0.035, -0.035, -0.03},
                                 .hi_m = {0.035, 0.035, 0.06}};
        sp.size = (dem_size_dist){.type = "uniform", .min_m = 0.0025, .max_m = 0.0035};
        sp.mass_rate_kg_s = 2.0;
        sp.v_m_s[2] = -0.5;
        sp.v_spread_m_s = 0.2;
        dem_insert_add(ctx, &sp, NULL);
        dem_ctx_set_radius_range(ctx, 0.0025, 0.0035);
    }
    unsigned long st = 12345;
    int count = feed ? 1500 : 0;
    for (int iz = 0; iz < 24 && count < 1500; iz++)
        for (int iy = 0; iy < 11 && count < 1500; iy++)
            for (int ix = 0; ix < 11 && count < 1500; ix++, count++) {
                double j[3];
                for (int a = 0; a < 3; a++) {
                    st = st * 6364136223846793005UL + 1442695040888963407UL;
                    j[a] = ((double)(st >> 11) / 9007199254740992.0 - 0.5) * 0.6e-3;
                }
                dem_particle p = {.x_m = {-0.035 + 0.007 * ix + j[0], -0.035 + 0.007 * iy + j[1],
                                          -0.035 + 0.0072 * iz + j[2]},
                                  .v_m_s = {0, 0, -0.5}, .radius_m = R};
                dem_particle_add(ctx, &p, 0, NULL);
            }
    bed_fig f = {0};
    if (init(ctx, "bed")) return f;
    dem_ctx_step(ctx, steps);
    dem_energy e;
    dem_ctx_get_energy(ctx, &e);
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    double s[2] = {(double)v.n, 0};
    for (size_t k = 0; k < v.n; k++) s[1] += v.z[k];
    if (cm) dem_comm_sum(cm, s, 2);
    f.n = s[0];
    f.zmean = s[1] / s[0];
    f.e = e.kinetic_J + e.rotational_J + e.potential_J + e.elastic_J + e.dissipated_J;
    f.contacts = (double)dem_ctx_get_contacts(ctx);
    f.maxid = (double)dem_particle_max_id(ctx);
    printf("bed: %g particles, %g contacts, z mean %.15f m, E %.15g J, ghosts here %zu\n", f.n,
           f.contacts, f.zmean, f.e, dem_ctx_get_ghost_count(ctx));
    dem_ctx_free(&ctx);
    return f;
}

int main(int argc, char **argv)
{
#ifdef ELEVSIM_TEST_MPI
    MPI_Init(&argc, &argv);
#endif
    (void)argc, (void)argv;
    dem_ctx *tmp = NULL;
    dem_ctx_create(&tmp);
    dem_comm *cm = NULL;
    EXPECT_CODE(dem_comm_create_world(tmp, &cm), DEM_OK, "the world");
    const int nr = dem_comm_size(cm), rank = dem_comm_rank(cm);
    printf("rank %d of %d\n", rank, nr);
    /* the first inner face (on one rank: the middle) */
    const double zc = nr > 1 ? LO[2] + (HI[2] - LO[2]) / nr : 0.0;
    impact(cm, zc, 0.0, 0.0, 0.0, 1);
    impact(cm, zc, 0.006, 50.0, 0.3, 0);
    double zs = 0, vr = 0;
    roll(cm, -0.095, &zs, &vr);
    printf("rolling: rolls at %.6f m/s, stops at z = %.6f m\n", vr, zs);
    const int steps = 3000;
    bed_fig a = bed(NULL, steps, 1, 0), b = bed(cm, steps, 1, 0), b2 = bed(cm, steps, 1, 0);
    EXPECT_ABS(b.n, a.n, 0.0, "bed: particle count as on one process");
    EXPECT_REL(b.e, a.e, 1e-6, "bed: total energy as on one process");
    EXPECT_REL(b.contacts, a.contacts, 0.05, "bed: contacts as on one process");
    EXPECT_ABS(b.zmean, a.zmean, 1e-4, "bed: mean height as on one process [m]");
    EXPECT_TRUE(b.e == b2.e && b.zmean == b2.zmean && b.contacts == b2.contacts,
                "bed: the same rank count twice gives the same bits");
    /* the feed: every rank draws the candidates of one process and keeps its slab's */
    bed_fig fa = bed(NULL, steps, 1, 1), fb = bed(cm, steps, 1, 1);
    EXPECT_TRUE(fa.n > 500, "feed: inserted hundreds of particles on one process");
    EXPECT_ABS(fb.n, fa.n, 0.0, "feed: particle count as on one process");
    EXPECT_ABS(fb.maxid, fa.maxid, 0.0, "feed: the same ids as on one process (largest)");
    EXPECT_REL(fb.e, fa.e, 1e-6, "feed: total energy as on one process");
    EXPECT_ABS(fb.zmean, fa.zmean, 1e-4, "feed: mean height as on one process [m]");
    dem_comm_free(&cm);
    dem_ctx_free(&tmp);
    const int failed = check_summary();
#ifdef ELEVSIM_TEST_MPI
    int any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    return any;
#else
    return failed;
#endif
}
