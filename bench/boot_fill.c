/* boot_fill: the "boot-fill" throughput benchmark as an elevsim case.
 *
 * 20 000 ABS spheres (d = 6 mm, rho 1780 kg/m^3, G 8.89e8 Pa, nu 0.35; the book's Table
 * 6.1) in a 0.2 x 0.2 x 0.6 m steel box (E 2.1e11 Pa, nu 0.30), six plane walls, gravity
 * 9.81 m/s^2 (the value the peer decks use), dt = 2e-6 s, skin 0.4 R. Pair interactions of
 * Table 6.2: ABS-ABS e 0.49, mu_s 0.40, mu_r 0.021; ABS-steel e 0.76, mu_s 0.44, mu_r 0.013;
 * rolling "cdt" (EDEM type A, as LIGGGHTS' rolling_friction cdt) and the closed-form Tsuji
 * damping ("tsuji", LIGGGHTS' formula), so that the model is the one of in.bench.liggghts.
 *
 * Modes:
 *   boot_fill [--data FILE] [--steps N] [--threads T] [--simd NAME] [--no-walls] [--gravity 0|1]
 *       Reads the settled bed (LAMMPS data file: Atoms "id type diameter density x y z ix iy
 *       iz", Velocities "id vx vy vz wx wy wz"), starts with zero contact history (as the peer
 *       decks must), and times N steps of dem_ctx_step (the loop only: no set-up, no output).
 *       Built with ELEVSIM_MPI it runs on the ranks mpirun gives it (slabs along z over the
 *       box, dem/comm.h): `mpirun -np 2 boot_fill --threads 1`; rank 0 prints.
 *   boot_fill --settle OUT [--threads T] [--settle-time S]
 *       Inserts the 20 000 spheres at random non-overlapping positions (zero velocity) in
 *       0..0.2 x 0..0.2 x 0.02..0.58 m, lets them fall and settle S s (default 0.45 s, as
 *       the peer settle deck), and writes OUT in the same data-file format.
 *
 * Output: "key = value" lines; the line starting "RESULT" is what bench/run.sh parses. */
#include <dem/dem.h>
#ifdef BOOT_FILL_MPI
#include <mpi.h>
#endif
#ifdef BOOT_FILL_HAVE_PARTS
#include <dem/part.h>
#endif

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BOX_X 0.2
#define BOX_Y 0.2
#define BOX_Z 0.6
#define G_BENCH 9.81

typedef struct {
    const char *data, *settle_out;
    long steps;
    int threads, walls, gravity;
    const char *simd; /* --simd NAME (dem_ctx_set_simd; default auto) */
    double settle_time;
} options;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int die(dem_ctx *ctx, const char *what, int rc)
{
    fprintf(stderr, "boot_fill: %s: %s (%s)\n", what, ctx ? dem_ctx_errmsg(ctx) : "",
            dem_strerror(rc));
#ifdef BOOT_FILL_MPI
    int up = 0;
    MPI_Initialized(&up);
    if (up) MPI_Abort(MPI_COMM_WORLD, 1); /* the other ranks would wait for this one */
#endif
    return 1;
}

/* Materials, pairs and settings of the case; *abs_id gets the particle material. */
static int setup_case(dem_ctx *ctx, const options *o, int *abs_id)
{
    int rc, abs, steel;
    dem_material m_abs = {.name = "abs_particles", .density_kg_m3 = 1780.0, .G_Pa = 8.89e8,
                          .nu = 0.35};
    dem_material m_steel = {.name = "steel", .density_kg_m3 = 7850.0, .E_Pa = 2.1e11, .nu = 0.30};
    if ((rc = dem_material_add(ctx, &m_abs, &abs))) return rc;
    if ((rc = dem_material_add(ctx, &m_steel, &steel))) return rc;
    dem_pair pp = dem_pair_default();
    pp.restitution = 0.49;
    pp.mu_s = 0.40;
    pp.mu_r = 0.021;
    pp.rolling = "cdt";
    pp.damping = "tsuji";
    dem_pair pw = pp;
    pw.restitution = 0.76;
    pw.mu_s = 0.44;
    pw.mu_r = 0.013;
    if ((rc = dem_pair_set(ctx, abs, abs, &pp))) return rc;
    if ((rc = dem_pair_set(ctx, abs, steel, &pw))) return rc;
    if ((rc = dem_pair_set(ctx, steel, steel, &pw))) return rc; /* unused, must be defined */
    double g[3] = {0.0, 0.0, o->gravity ? -G_BENCH : 0.0};
    if ((rc = dem_ctx_set_gravity(ctx, g))) return rc;
    if ((rc = dem_ctx_set_dt(ctx, 2e-6))) return rc;
    /* The init check of contact durations runs over every material pair, steel-steel included,
     * which no contact of this case has (walls are massless parts). Steel-steel at 5 m/s would
     * get 6.5 steps per contact; 0.5 m/s (the settled bed's fastest rattler moves at 0.44 m/s)
     * passes it. The pairs that occur pass at 5 m/s: ABS-ABS 21, ABS-wall 18 steps. */
    if ((rc = dem_ctx_set_max_impact_speed(ctx, 0.5))) return rc;
    if ((rc = dem_ctx_set_skin(ctx, 0.4 * 0.003))) return rc;
    if ((rc = dem_ctx_set_threads(ctx, o->threads))) return rc;
    if ((rc = dem_ctx_set_simd(ctx, o->simd ? o->simd : "auto"))) return rc;
    if ((rc = dem_ctx_set_radius_range(ctx, 0.003, 0.003))) return rc;
    /* Box walls: the six planes x = 0, 0.2; y = 0, 0.2; z = 0, 0.6 (normals into the box). */
    if (o->walls) {
#ifdef BOOT_FILL_HAVE_PARTS
        const double pts[6][3] = {{0, 0, 0},     {BOX_X, 0, 0}, {0, 0, 0},
                                  {0, BOX_Y, 0}, {0, 0, 0},     {0, 0, BOX_Z}};
        const double nrm[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (int k = 0; k < 6; k++) {
            int part;
            if ((rc = dem_part_create_plane(ctx, pts[k], nrm[k], steel, &part))) return rc;
        }
#else
        fprintf(stderr, "boot_fill: this build has no plane parts (dem/part.h): use --no-walls\n");
        return DEM_E_INPUT;
#endif
    }
    *abs_id = abs;
    return DEM_OK;
}

/* ---- data file (LAMMPS format, atom_style sphere) ---- */

typedef struct {
    long n;
    int64_t *id;
    double *d, *x, *v, *w; /* x, v, w: 3 per particle */
} bed;

static void bed_free(bed *b)
{
    free(b->id);
    free(b->d);
    free(b->x);
    free(b->v);
    free(b->w);
    memset(b, 0, sizeof *b);
}

static int read_bed(const char *fn, bed *b)
{
    FILE *f = fopen(fn, "r");
    if (!f) {
        fprintf(stderr, "boot_fill: cannot open %s\n", fn);
        return -1;
    }
    char line[1024];
    long natoms = -1, na = 0, nv = 0;
    int sec = 0; /* 1 atoms, 2 velocities */
    memset(b, 0, sizeof *b);
    while (fgets(line, sizeof line, f)) {
        long nn;
        if (natoms < 0 && sscanf(line, "%ld atoms", &nn) == 1 && strstr(line, "atoms")) {
            natoms = nn;
            b->id = calloc((size_t)nn, sizeof *b->id);
            b->d = calloc((size_t)nn, sizeof *b->d);
            b->x = calloc(3 * (size_t)nn, sizeof *b->x);
            b->v = calloc(3 * (size_t)nn, sizeof *b->v);
            b->w = calloc(3 * (size_t)nn, sizeof *b->w);
            if (!b->id || !b->d || !b->x || !b->v || !b->w) goto bad;
            continue;
        }
        if (!strncmp(line, "Atoms", 5)) { sec = 1; continue; }
        if (!strncmp(line, "Velocities", 10)) { sec = 2; continue; }
        long long id;
        int type;
        double a[6], dens;
        if (sec == 1 && natoms > 0 &&
            sscanf(line, "%lld %d %lf %lf %lf %lf %lf", &id, &type, &a[0], &dens, &a[1], &a[2],
                   &a[3]) == 7) {
            if (na >= natoms) goto bad;
            b->id[na] = id;
            b->d[na] = a[0];
            memcpy(b->x + 3 * na, a + 1, 3 * sizeof *a);
            na++;
        } else if (sec == 2 && natoms > 0 &&
                   sscanf(line, "%lld %lf %lf %lf %lf %lf %lf", &id, &a[0], &a[1], &a[2], &a[3],
                          &a[4], &a[5]) == 7) {
            /* Velocities are listed in the same order as Atoms in write_data files; check. */
            if (nv >= na || b->id[nv] != id) goto bad;
            memcpy(b->v + 3 * nv, a, 3 * sizeof *a);
            memcpy(b->w + 3 * nv, a + 3, 3 * sizeof *a);
            nv++;
        }
    }
    fclose(f);
    if (natoms <= 0 || na != natoms || nv != natoms) {
        fprintf(stderr, "boot_fill: %s: %ld atoms declared, %ld read, %ld velocities\n", fn,
                natoms, na, nv);
        bed_free(b);
        return -1;
    }
    b->n = natoms;
    return 0;
bad:
    fclose(f);
    fprintf(stderr, "boot_fill: %s: malformed data file\n", fn);
    bed_free(b);
    return -1;
}

static int write_bed(const char *fn, const dem_ctx *ctx, double density)
{
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    FILE *f = fopen(fn, "w");
    if (!f) return -1;
    fprintf(f, "LAMMPS data file via elevsim bench/boot_fill, t = %.9g s\n\n%zu atoms\n"
            "2 atom types\n\n%.16e %.16e xlo xhi\n%.16e %.16e ylo yhi\n%.16e %.16e zlo zhi\n\n"
            "Atoms\n\n", dem_ctx_get_time(ctx), v.n, 0.0, BOX_X, 0.0, BOX_Y, 0.0, BOX_Z);
    for (size_t i = 0; i < v.n; i++)
        fprintf(f, "%lld 1 %.16e %.16e %.16e %.16e %.16e 0 0 0\n", (long long)v.id[i],
                2.0 * v.r[i], density, v.x[i], v.y[i], v.z[i]);
    fprintf(f, "\nVelocities\n\n");
    for (size_t i = 0; i < v.n; i++)
        fprintf(f, "%lld %.16e %.16e %.16e %.16e %.16e %.16e\n", (long long)v.id[i], v.vx[i],
                v.vy[i], v.vz[i], v.wx[i], v.wy[i], v.wz[i]);
    return fclose(f) ? -1 : 0;
}

/* ---- statistics of the bed: what the peer decks print ---- */

/* FNV-1a over the bytes of the state arrays (the store order is deterministic): equal hashes
 * mean bit-identical positions, velocities and spins. */
static uint64_t state_hash(const dem_particle_view *v)
{
    uint64_t hsh = 1469598103934665603ull;
    const double *arr[9] = {v->x, v->y, v->z, v->vx, v->vy, v->vz, v->wx, v->wy, v->wz};
    for (int a = 0; a < 9; a++) {
        const unsigned char *p = (const unsigned char *)arr[a];
        for (size_t k = 0; k < v->n * sizeof(double); k++) {
            hsh ^= p[k];
            hsh *= 1099511628211ull;
        }
    }
    return hsh;
}

/* the ranks (one without MPI): rank 0 prints; counts and sums are over all */
static dem_comm *g_comm;

static void report(const char *tag, const dem_ctx *ctx)
{
    dem_energy e;
    dem_ctx_get_energy(ctx, &e);
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    double sums[3] = {0.0, 0.0, (double)v.n};
    for (size_t i = 0; i < v.n; i++) {
        sums[0] += v.z[i];
        sums[1] += v.x[i] + 2.0 * v.y[i] + 3.0 * v.z[i];
    }
    dem_comm_sum(g_comm, sums, 3);
    const double zs = sums[0], cs = sums[1];
    const size_t n = (size_t)sums[2];
    long c = dem_ctx_get_contacts(ctx);
    /* the state hash is of this rank's particles: all of them on one rank */
    const unsigned long long hash = (unsigned long long)state_hash(&v);
    if (dem_comm_rank(g_comm) != 0) return;
    printf("%s: step %lld t %.6f s N %zu pp_contacts %ld Z %.4f KE %.6e J KE_rot %.6e J "
           "mean_z %.9f m rebuilds %ld checksum %.17g hash %016llx\n",
           tag, (long long)dem_ctx_get_step(ctx), dem_ctx_get_time(ctx), n, c,
           n ? 2.0 * (double)c / (double)n : 0.0, e.kinetic_J, e.rotational_J,
           n ? zs / (double)n : 0.0, dem_ctx_get_rebuilds(ctx), cs, hash);
}

/* ---- settle stage: random sequential insertion on a cell grid, then fall ---- */

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double urand(uint64_t *s) { return (double)(splitmix(s) >> 11) * 0x1.0p-53; }

static int insert_random(dem_ctx *ctx, int mat, long n, double R)
{
    const double lo[3] = {R, R, 0.02 + R}, hi[3] = {BOX_X - R, BOX_Y - R, 0.58 - R};
    const double cell = 2.0 * R;
    int nc[3];
    for (int a = 0; a < 3; a++) nc[a] = (int)ceil((hi[a] - lo[a]) / cell) + 1;
    size_t ncell = (size_t)nc[0] * (size_t)nc[1] * (size_t)nc[2];
    /* cell size 2R: at most ~8 centres per cell can be non-overlapping; keep 16 slots */
    double *slot = malloc(ncell * 16 * 3 * sizeof *slot);
    int *cnt = calloc(ncell, sizeof *cnt);
    if (!slot || !cnt) {
        free(slot);
        free(cnt);
        return DEM_E_NOMEM;
    }
    uint64_t seed = 15485863u;
    long placed = 0, tries = 0;
    while (placed < n && tries < 1000 * n) {
        tries++;
        double p[3];
        int c[3];
        for (int a = 0; a < 3; a++) {
            p[a] = lo[a] + (hi[a] - lo[a]) * urand(&seed);
            c[a] = (int)((p[a] - lo[a]) / cell);
        }
        int ok = 1;
        for (int dz = -1; dz <= 1 && ok; dz++)
            for (int dy = -1; dy <= 1 && ok; dy++)
                for (int dx = -1; dx <= 1 && ok; dx++) {
                    int q[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
                    if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= nc[0] || q[1] >= nc[1] ||
                        q[2] >= nc[2])
                        continue;
                    size_t k = ((size_t)q[2] * (size_t)nc[1] + (size_t)q[1]) * (size_t)nc[0] +
                               (size_t)q[0];
                    for (int s = 0; s < cnt[k] && ok; s++) {
                        const double *o = slot + (k * 16 + (size_t)s) * 3;
                        double d2 = (o[0] - p[0]) * (o[0] - p[0]) +
                                    (o[1] - p[1]) * (o[1] - p[1]) + (o[2] - p[2]) * (o[2] - p[2]);
                        if (d2 < 4.0 * R * R) ok = 0;
                    }
                }
        size_t k = ((size_t)c[2] * (size_t)nc[1] + (size_t)c[1]) * (size_t)nc[0] + (size_t)c[0];
        if (!ok || cnt[k] >= 16) continue;
        memcpy(slot + (k * 16 + (size_t)cnt[k]) * 3, p, sizeof p);
        cnt[k]++;
        dem_particle dp = {.x_m = {p[0], p[1], p[2]}, .radius_m = R, .material = mat};
        int rc = dem_particle_add(ctx, &dp, 0, NULL);
        if (rc) {
            free(slot);
            free(cnt);
            return rc;
        }
        placed++;
    }
    free(slot);
    free(cnt);
    return placed == n ? DEM_OK : DEM_E_NOCONV;
}

static void usage(void)
{
    fprintf(stderr, "usage: boot_fill [--data FILE] [--steps N] [--threads T] [--simd NAME] [--no-walls] "
                    "[--gravity 0|1]\n       boot_fill --settle OUT [--settle-time S] "
                    "[--threads T]\n");
}

int main(int argc, char **argv)
{
#ifdef BOOT_FILL_MPI
    MPI_Init(&argc, &argv);
#endif
    options o = {.data = getenv("ELEVSIM_BENCH_DATA"), .steps = 20000, .threads = 1,
                 .walls = 1, .gravity = 1, .settle_time = 0.45};
    if (!o.data) o.data = "settled.data";
    for (int k = 1; k < argc; k++) {
        const char *a = argv[k];
        const char *val = k + 1 < argc ? argv[k + 1] : NULL;
        if (!strcmp(a, "--data") && val) o.data = argv[++k];
        else if (!strcmp(a, "--steps") && val) o.steps = atol(argv[++k]);
        else if (!strcmp(a, "--threads") && val) o.threads = atoi(argv[++k]);
        else if (!strcmp(a, "--simd") && val) o.simd = argv[++k];
        else if (!strcmp(a, "--gravity") && val) o.gravity = atoi(argv[++k]);
        else if (!strcmp(a, "--no-walls")) o.walls = 0;
        else if (!strcmp(a, "--settle") && val) o.settle_out = argv[++k];
        else if (!strcmp(a, "--settle-time") && val) o.settle_time = atof(argv[++k]);
        else {
            usage();
            return 2;
        }
    }
    if (o.steps < 0 || o.threads < 1) {
        usage();
        return 2;
    }

    dem_ctx *ctx;
    int rc = dem_ctx_create(&ctx);
    if (rc) return die(NULL, "create", rc);
    int abs;
    if ((rc = setup_case(ctx, &o, &abs))) return die(ctx, "case set-up", rc);
    if ((rc = dem_comm_create_world(ctx, &g_comm))) return die(ctx, "communicator", rc);
    const int rank = dem_comm_rank(g_comm), nranks = dem_comm_size(g_comm);
    if (nranks > 1) { /* slabs over the box's height (a domain is what the slabs split) */
        const double lo[3] = {-0.01, -0.01, -0.01}, hi[3] = {BOX_X + 0.01, BOX_Y + 0.01, BOX_Z + 0.01};
        if ((rc = dem_ctx_set_domain(ctx, lo, hi)) || (rc = dem_ctx_set_comm(ctx, g_comm)))
            return die(ctx, "ranks", rc);
    }

    if (o.settle_out) {
        const double R = 0.003;
        double t0 = now_s();
        if ((rc = insert_random(ctx, abs, 20000, R))) return die(ctx, "insertion", rc);
        if ((rc = dem_ctx_init(ctx))) return die(ctx, "init", rc);
        const long chunk = 12500; /* 0.025 s */
        long total = (long)llround(o.settle_time / 2e-6);
        for (long done = 0; done < total; done += chunk) {
            long ns = total - done < chunk ? total - done : chunk;
            if ((rc = dem_ctx_step(ctx, ns))) return die(ctx, "settle step", rc);
            report("settle", ctx);
            fflush(stdout);
        }
        printf("settle_wall_s = %.2f\n", now_s() - t0);
        if (write_bed(o.settle_out, ctx, 1780.0)) {
            fprintf(stderr, "boot_fill: cannot write %s\n", o.settle_out);
            return 1;
        }
        dem_ctx_free(&ctx);
        return 0;
    }

    bed b;
    if (read_bed(o.data, &b)) return 1;
    for (long i = 0; i < b.n; i++) {
        dem_particle p = {.radius_m = 0.5 * b.d[i], .material = abs};
        for (int a = 0; a < 3; a++) {
            p.x_m[a] = b.x[3 * i + a];
            p.v_m_s[a] = b.v[3 * i + a];
            p.w_rad_s[a] = b.w[3 * i + a];
        }
        if ((rc = dem_particle_add(ctx, &p, 0, NULL))) return die(ctx, "particle", rc);
    }
    bed_free(&b);
    double ti = now_s();
    if ((rc = dem_ctx_init(ctx))) return die(ctx, "init", rc);
    ti = now_s() - ti;
    report("start", ctx);
    /* timed loop, in chunks of 5000 steps with a progress line after each (as the peer decks'
     * thermo output every 5000 steps; the energy sum is O(N) and not timed separately) */
    double t0 = now_s(), c0 = cpu_s();
    for (long done = 0; done < o.steps;) {
        const long ns = o.steps - done < 5000 ? o.steps - done : 5000;
        if ((rc = dem_ctx_step(ctx, ns))) return die(ctx, "step", rc);
        done += ns;
        if (done < o.steps) {
            dem_energy e;
            dem_ctx_get_energy(ctx, &e);
            const long nc = dem_ctx_get_contacts(ctx);
            if (rank == 0)
                printf("progress: step %ld KE %.6e J KE_rot %.6e J contacts %ld wall %.3f s\n", done,
                   e.kinetic_J, e.rotational_J, nc, now_s() - t0);
        }
    }
    double loop = now_s() - t0, cpu = cpu_s() - c0;
    report("end", ctx);
    double cnt[2] = {(double)dem_particle_count(ctx), cpu};
    dem_comm_sum(g_comm, cnt, 2);
    double ps = cnt[0] * (double)o.steps;
    if (rank == 0)
        printf("RESULT code=elevsim ranks=%d threads=%d walls=%d nsteps=%ld loop_s=%.3f "
               "init_s=%.3f particle_steps_per_s=%.4e cpu_s=%.3f\n",
               nranks, o.threads, o.walls, o.steps, loop, ti, loop > 0 ? ps / loop : 0.0, cnt[1]);
    dem_ctx_free(&ctx);
    dem_comm_free(&g_comm);
#ifdef BOOT_FILL_MPI
    MPI_Finalize();
#endif
    return 0;
}
