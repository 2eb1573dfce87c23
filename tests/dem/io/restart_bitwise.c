/* Restart bit-identity: 2N steps straight vs N steps -> dem_io_restart_write -> a fresh ctx of the
 * same case -> dem_io_restart_read -> N steps. Every particle array (position, velocity, spin,
 * force, torque-driven spin, radius, id, order) and every counter must be equal with == : bit
 * identity is the claim (docs/style.md §8). On 1 and 2 threads (343 particles: the 2-thread pair loop
 * with per-thread buffers runs above 256). The run is checked to be non-trivial at the restart
 * point (contacts with history, rebuilds before and after, particles lost), else the test could
 * not fail. Also: restart read into a ctx on which dem_ctx_init was called already; and a case
 * with a rate inserter (random positions, sizes and velocities from the ctx's RNG stream) under
 * gravity, restarted half-way through its schedule, so that the RNG state and the inserter's
 * blob must both be carried over; and the lattice falling into an open box of five plane walls
 * under gravity, restarted while it piles up on the floor (sphere-wall contacts with history). */
#include <dem/dem.h>
#include <dem/insert.h>
#include <dem/io.h>
#include <dem/part.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io_case.h"

#define N_HALF 200

typedef struct {
    size_t n;
    double *a[13]; /* x y z vx vy vz wx wy wz fx fy fz r */
    int64_t *id;
    double t, diss, lost_mass;
    int64_t step;
    long rebuilds, lost, contacts;
} state;

static void grab(dem_ctx *ctx, state *s)
{
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    const double *src[13] = {v.x, v.y, v.z, v.vx, v.vy, v.vz, v.wx, v.wy, v.wz, v.fx, v.fy, v.fz, v.r};
    s->n = v.n;
    for (int k = 0; k < 13; k++) {
        s->a[k] = malloc((v.n + 1) * sizeof(double));
        memcpy(s->a[k], src[k], v.n * sizeof(double));
    }
    s->id = malloc((v.n + 1) * sizeof(int64_t));
    memcpy(s->id, v.id, v.n * sizeof(int64_t));
    dem_energy e;
    dem_ctx_get_energy(ctx, &e);
    s->t = dem_ctx_get_time(ctx);
    s->diss = e.dissipated_J;
    s->step = dem_ctx_get_step(ctx);
    s->rebuilds = dem_ctx_get_rebuilds(ctx);
    s->lost = dem_ctx_get_lost(ctx, &s->lost_mass);
    s->contacts = dem_ctx_get_contacts(ctx);
}

static void drop(state *s)
{
    for (int k = 0; k < 13; k++) free(s->a[k]);
    free(s->id);
}

/* Count of differing doubles/ids; prints the first. */
static long compare(const state *a, const state *b, const char *what)
{
    static const char *names[13] = {"x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz",
                                    "fx", "fy", "fz", "r"};
    if (a->n != b->n) {
        printf("     %s: particle count %zu vs %zu\n", what, a->n, b->n);
        return 1;
    }
    long bad = 0;
    for (size_t i = 0; i < a->n; i++) {
        if (a->id[i] != b->id[i]) {
            if (!bad) printf("     %s: id[%zu] %lld vs %lld\n", what, i, (long long)a->id[i],
                             (long long)b->id[i]);
            bad++;
        }
        for (int k = 0; k < 13; k++)
            if (a->a[k][i] != b->a[k][i]) {
                if (!bad) printf("     %s: %s[%zu] (id %lld) %.17g vs %.17g\n", what, names[k], i,
                                 (long long)a->id[i], a->a[k][i], b->a[k][i]);
                bad++;
            }
    }
    return bad;
}

static void run_case(int nthreads, int init_before_read)
{
    char what[512], path[64];
    snprintf(path, sizeof path, "restart_t%d_%d.h5", nthreads, init_before_read);

    /* uninterrupted */
    dem_ctx *a = io_case_create(nthreads, 1);
    int rc = dem_ctx_init(a);
    EXPECT_CODE(rc, DEM_OK, "init of the straight run");
    if (rc) printf("     %s\n", dem_ctx_errmsg(a));
    dem_ctx_step(a, N_HALF);
    long reb_mid = dem_ctx_get_rebuilds(a), cont_mid = dem_ctx_get_contacts(a);
    double lost_mass;
    long lost_mid = dem_ctx_get_lost(a, &lost_mass);
    dem_ctx_step(a, N_HALF);
    state sa;
    grab(a, &sa);

    /* interrupted: N steps, restart file, fresh ctx, N steps */
    dem_ctx *b = io_case_create(nthreads, 1);
    dem_ctx_init(b);
    dem_ctx_step(b, N_HALF);
    rc = dem_io_restart_write(b, path);
    snprintf(what, sizeof what, "%d thread(s): restart written", nthreads);
    EXPECT_CODE(rc, DEM_OK, what);
    if (rc) printf("     %s\n", dem_ctx_errmsg(b));
    dem_ctx_free(&b);

    /* The target holds the case's materials and settings; its own particles (if any) are
     * discarded by the read. */
    dem_ctx *c = io_case_create(nthreads, init_before_read);
    if (init_before_read) dem_ctx_init(c);
    rc = dem_io_restart_read(c, path);
    snprintf(what, sizeof what, "%d thread(s)%s: restart read", nthreads,
             init_before_read ? ", init before read" : "");
    EXPECT_CODE(rc, DEM_OK, what);
    if (rc) printf("     %s\n", dem_ctx_errmsg(c));
    rc = dem_ctx_step(c, N_HALF);
    if (rc) printf("     step after restart: %s\n", dem_ctx_errmsg(c));
    state sc;
    grab(c, &sc);

    snprintf(what, sizeof what, "%d thread(s): run is non-trivial at the restart (%ld contacts, "
             "%ld rebuilds before, %ld after, %ld lost before, %ld after)", nthreads, cont_mid,
             reb_mid, sa.rebuilds - reb_mid, lost_mid, sa.lost - lost_mid);
    EXPECT_TRUE(cont_mid > 100 && reb_mid > 2 && sa.rebuilds > reb_mid + 2 && lost_mid > 0 &&
                    sa.lost > lost_mid,
                what);
    long bad = compare(&sa, &sc, "restarted vs straight");
    snprintf(what, sizeof what, "%d thread(s)%s: restarted == straight, %zu particles x 13 arrays "
             "+ ids (%ld differ)", nthreads, init_before_read ? ", init before read" : "", sa.n,
             bad);
    EXPECT_TRUE(bad == 0, what);
    snprintf(what, sizeof what, "%d thread(s): time, step, rebuilds, lost, contacts, dissipated "
             "energy equal (t %.17g vs %.17g, rebuilds %ld vs %ld, E_diss %.17g vs %.17g)",
             nthreads, sa.t, sc.t, sa.rebuilds, sc.rebuilds, sa.diss, sc.diss);
    EXPECT_TRUE(sa.t == sc.t && sa.step == sc.step && sa.rebuilds == sc.rebuilds &&
                    sa.lost == sc.lost && sa.lost_mass == sc.lost_mass &&
                    sa.contacts == sc.contacts && sa.diss == sc.diss,
                what);
    drop(&sa);
    drop(&sc);
    dem_ctx_free(&a);
    dem_ctx_free(&c);
    remove(path);
}

/* Rate inserter in a box above an open floor: particles appear, fall and leave the domain. */
static dem_ctx *insert_case(int nthreads)
{
    dem_ctx *ctx = io_case_create(nthreads, 0);
    const double g[3] = {0, 0, -9.81}, lo[3] = {-0.03, -0.03, -0.0201}, hi[3] = {0.03, 0.03, 0.03};
    dem_ctx_set_gravity(ctx, g);
    dem_ctx_set_domain(ctx, lo, hi);
    dem_ctx_set_radius_range(ctx, 0.0015, 0.0025);
    dem_ctx_set_seed(ctx, 77);
    dem_insert_spec sp = dem_insert_spec_default();
    sp.region.type = "box";
    for (int d = 0; d < 3; d++) {
        sp.region.lo_m[d] = -0.02;
        sp.region.hi_m[d] = 0.02;
    }
    sp.size.type = "uniform";
    sp.size.min_m = 0.0015;
    sp.size.max_m = 0.0025;
    sp.material = 1;
    sp.count = 400;
    sp.count_per_s = 20000;
    sp.v_m_s[2] = -0.5;
    sp.v_spread_m_s = 0.2;
    if (dem_insert_add(ctx, &sp, NULL)) printf("     insert_add: %s\n", dem_ctx_errmsg(ctx));
    return ctx;
}

static void run_insert_case(int nthreads)
{
    char what[512];
    const char *path = "restart_insert.h5";
    const long nh = 500;
    dem_ctx *a = insert_case(nthreads);
    if (dem_ctx_init(a)) printf("     init: %s\n", dem_ctx_errmsg(a));
    dem_ctx_step(a, nh);
    size_t n_mid = dem_particle_count(a);
    dem_ctx_step(a, nh);
    state sa;
    grab(a, &sa);

    dem_ctx *b = insert_case(nthreads);
    dem_ctx_init(b);
    dem_ctx_step(b, nh);
    int rc = dem_io_restart_write(b, path);
    if (rc) printf("     %s\n", dem_ctx_errmsg(b));
    dem_ctx_free(&b);
    dem_ctx *c = insert_case(nthreads);
    rc = dem_io_restart_read(c, path);
    snprintf(what, sizeof what, "inserter case, %d thread(s): restart read", nthreads);
    EXPECT_CODE(rc, DEM_OK, what);
    if (rc) printf("     %s\n", dem_ctx_errmsg(c));
    dem_ctx_step(c, nh);
    state sc;
    grab(c, &sc);
    dem_insert_stats st;
    dem_insert_get_stats(a, 0, &st);
    snprintf(what, sizeof what, "inserter case: insertion under way at the restart (%zu "
             "particles at step %ld, %ld placed by step %ld, %ld lost)", n_mid, nh, st.placed,
             2 * nh, sa.lost);
    EXPECT_TRUE(n_mid > 50 && st.placed > (long)n_mid + 50 && !st.done && sa.lost > 0, what);
    long bad = compare(&sa, &sc, "inserter case");
    snprintf(what, sizeof what, "inserter case, %d thread(s): restarted == straight, %zu "
             "particles (%ld values differ)", nthreads, sa.n, bad);
    EXPECT_TRUE(bad == 0 && sa.lost == sc.lost && sa.step == sc.step, what);
    drop(&sa);
    drop(&sc);
    dem_ctx_free(&a);
    dem_ctx_free(&c);
    remove(path);
}

/* The lattice with a downward push in a box of five planes (floor and four sides). */
static dem_ctx *box_case(int nthreads)
{
    dem_ctx *ctx = io_case_create(nthreads, 1);
    const double g[3] = {0, 0, -9.81}, lo[3] = {-0.05, -0.05, -0.05}, hi[3] = {0.05, 0.05, 0.05};
    dem_ctx_set_gravity(ctx, g);
    dem_ctx_set_domain(ctx, lo, hi);
    dem_material wall = {.name = "wall", .density_kg_m3 = 7800, .E_Pa = 5e7, .nu = 0.3};
    int iw;
    dem_material_add(ctx, &wall, &iw);
    dem_pair p = dem_pair_default();
    p.restitution = 0.4;
    p.mu_s = 0.4;
    dem_pair_set(ctx, iw, iw, &p);
    dem_pair_set(ctx, 0, iw, &p);
    p.rolling = "epsd";
    p.mu_r = 0.05;
    dem_pair_set(ctx, 1, iw, &p);
    const double pts[5][3] = {{0, 0, -0.016}, {-0.017, 0, 0}, {0.017, 0, 0}, {0, -0.017, 0},
                              {0, 0.017, 0}};
    const double nrm[5][3] = {{0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (int k = 0; k < 5; k++)
        if (dem_part_create_plane(ctx, pts[k], nrm[k], iw, NULL))
            printf("     plane: %s\n", dem_ctx_errmsg(ctx));
    /* everything moves down at 0.5 m/s on top of the inward/random motion */
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    for (size_t i = 0; i < v.n; i++) {
        dem_particle q;
        dem_particle_get(ctx, v.id[i], &q);
        q.v_m_s[2] -= 0.5;
        dem_particle_set_velocity(ctx, v.id[i], q.v_m_s, q.w_rad_s);
    }
    return ctx;
}

static void run_box_case(int nthreads)
{
    char what[512];
    const char *path = "restart_box.h5";
    const long nh = 400;
    dem_ctx *a = box_case(nthreads);
    if (dem_ctx_init(a)) printf("     init: %s\n", dem_ctx_errmsg(a));
    dem_ctx_step(a, nh);
    long floor_mid = 0, side_mid = 0, nc;
    dem_part_get_contacts(a, 0, &floor_mid);
    for (int k = 1; k < 5; k++) {
        dem_part_get_contacts(a, k, &nc);
        side_mid += nc;
    }
    double F_mid[3], T_mid[3];
    dem_part_get_load(a, 0, F_mid, T_mid);
    dem_ctx_step(a, nh);
    state sa;
    grab(a, &sa);
    double Fa[3], Ta[3];
    dem_part_get_load(a, 0, Fa, Ta);

    dem_ctx *b = box_case(nthreads);
    dem_ctx_init(b);
    dem_ctx_step(b, nh);
    int rc = dem_io_restart_write(b, path);
    if (rc) printf("     %s\n", dem_ctx_errmsg(b));
    dem_ctx_free(&b);
    dem_ctx *c = box_case(nthreads);
    rc = dem_io_restart_read(c, path);
    snprintf(what, sizeof what, "box case, %d thread(s): restart read", nthreads);
    EXPECT_CODE(rc, DEM_OK, what);
    if (rc) printf("     %s\n", dem_ctx_errmsg(c));
    dem_ctx_step(c, nh);
    state sc;
    grab(c, &sc);
    double Fc[3], Tc[3];
    dem_part_get_load(c, 0, Fc, Tc);
    snprintf(what, sizeof what, "box case: walls in use at the restart (%ld floor contacts, %ld "
             "side contacts, floor load %.4g N)", floor_mid, side_mid, F_mid[2]);
    EXPECT_TRUE(floor_mid >= 10 && side_mid >= 5 && F_mid[2] < 0, what);
    long bad = compare(&sa, &sc, "box case");
    snprintf(what, sizeof what, "box case, %d thread(s): restarted == straight, %zu particles "
             "(%ld values differ), rebuilds %ld vs %ld", nthreads, sa.n, bad, sa.rebuilds,
             sc.rebuilds);
    EXPECT_TRUE(bad == 0 && sa.rebuilds == sc.rebuilds && sa.diss == sc.diss, what);
    snprintf(what, sizeof what, "box case, %d thread(s): floor load after the restart == "
             "straight (Fz %.17g vs %.17g N)", nthreads, Fc[2], Fa[2]);
    EXPECT_TRUE(Fa[0] == Fc[0] && Fa[1] == Fc[1] && Fa[2] == Fc[2] && Ta[0] == Tc[0] &&
                    Ta[1] == Tc[1] && Ta[2] == Tc[2],
                what);
    drop(&sa);
    drop(&sc);
    dem_ctx_free(&a);
    dem_ctx_free(&c);
    remove(path);
}

int main(void)
{
    run_case(1, 0);
    run_case(2, 0);
    run_case(1, 1);
    run_insert_case(1);
    run_box_case(1);
    run_box_case(2);
    return check_summary();
}
