/* dem_impl.h: the layout of dem_ctx and the solver's internal interfaces. Private to dem/src.
 *
 * Memory layout (docs/style.md §6): particles are a structure of arrays; the neighbour list is a
 * half list in CSR form (pairs (i, j) listed once, under i) whose entries carry the contact
 * history. History is keyed by particle ids, not indices, so that it survives neighbour-list
 * rebuilds, re-sorting and -- later -- migration between MPI ranks (docs/design.md: nothing assumes
 * one address space; a rank would hold owned + ghost particles in this same store). */
#ifndef ELEVSIM_DEM_IMPL_H
#define ELEVSIM_DEM_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include <gsl/gsl_rng.h>

#include <dem/clump.h>
#include <dem/comm.h>
#include <dem/ctx.h>
#include <dem/decomp.h>
#include <dem/insert.h>
#include <dem/material.h>
#include <dem/particle.h>

#include "insert/region.h"
#include "phase_timers.h"

#define DEM_MAX_MATERIALS 32

/* the contact kernel's instruction sets, narrowest first (force.c, force_lanes.h) */
enum { DEM_SIMD_SCALAR = 0, DEM_SIMD_SSE2, DEM_SIMD_AVX2, DEM_SIMD_AVX512 };
/* The widest set this CPU runs (ctx.c). */
int dem_simd_best(void);

typedef struct {
    char name[64];
    double rho, E, G, nu;
} dem_material_rec;

/* Per material pair, precomputed at init (docs/style.md §6: E*, G*, beta once, not per contact). */
typedef struct {
    int set;
    dem_pair in;             /* as given (strings are not kept: see roll, law, damping_exact) */
    const struct dem_rolling_model *roll; /* rolling/rolling.h, selected by name */
    int damping_exact;
    double E_star, G_star;   /* 1/E* = sum (1-nu^2)/E ; 1/G* = sum 2(2-nu)(1+nu)/E  */
    double beta;             /* normal damping ratio, < 0 (0 for e = 1) */
    double mu_s, mu_r, eta_r;
    const struct dem_contact_law *law;   /* contact/law.h, selected by name */
    double law_par[DEM_LAW_MAX_PARAMS];  /* the law's own parameters */
} dem_pair_rec;

/* Particle store: owned particles [0, n). Capacity grows geometrically, only at insertion. */
typedef struct {
    size_t n, cap;
    double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz;
    double *fx, *fy, *fz, *tx, *ty, *tz;
    double *r, *m, *inv_m, *inv_I; /* contact mass (what the contact laws read as m*: a clump
                                      member's is its whole body's, clump.c) and inverses */
    double *x0, *y0, *z0;    /* positions at the last neighbour-list build */
    double *mass;            /* the particle's own mass: m for a free sphere, a clump member's
                                share of its body (shares add up to the body mass); what mass
                                sums (particle view, snapshots) count */
    int *mat;
    int64_t *id;
    int32_t *clump;          /* body index of a clump member (clump.c), -1 for a free sphere */
} dem_store;

/* Contact history of one pair: tangential spring (3) and EPSD rolling spring torque (3). */
#define DEM_HIST 6

/* Half neighbour list: for particle i, entries [start[i], start[i+1]) hold j and history. */
typedef struct {
    size_t *start;      /* n + 1 */
    int32_t *j;
    double *hist;       /* DEM_HIST per entry */
    unsigned char *touch; /* 1 where the pair was in contact at the last evaluation */
    size_t n_entries, cap_entries;
    size_t cap_start;
    size_t n_listed;    /* particles [0, n_listed) covered by start[]; 0 = no valid list */
    void *pending;      /* history saved by id before a removal (neighbour.c) */
    size_t npending;
    /* cell grid of the last build */
    double lo[3], cell;
    int nc[3];
    size_t *cell_start; /* ncells + 1 */
    size_t *cell_idx;   /* particle indices sorted by cell */
    size_t cap_cells, cap_cellidx;
    /* per-thread particle blocks of the step (force.c): thread t of own_nt owns particles
     * [own[t], own[t+1]) in the force loop and the part contacts; valid while
     * own_nt > 0 and own_n is the store's n (reset at every list or part-candidate rebuild) */
    size_t own[257];
    size_t own_touch[256]; /* end of the range block t's pairs touch (force.c: the spill) */
    int own_nt;
    size_t own_n;
} dem_nlist;

/* Per-thread force/torque buffers for the half-list pair loop (deterministic reduction). */
typedef struct {
    int n;              /* threads with a buffer */
    size_t cap;         /* particles per buffer */
    double **f;         /* [thread][6 * cap]: fx fy fz tx ty tz interleaved per particle */
    double *dissip;     /* [thread] dissipated power * dt of the current step */
    long *contacts;
#ifdef DEM_PHASE_TIMERS
    double ph[DEM_PH_MAXT][DEM_PH_N]; /* phase_timers.h: bench-only build */
    double ph_mark;                   /* end of the last timed region */
    long ph_calls;
#endif
} dem_tbuf;

struct dem_parts;   /* machine parts via ODE: part/part_impl.h */
struct dem_clumps;  /* multi-sphere clumps: below, implemented in clump.c */
struct dem_inserts; /* inserters: insert/insert_impl.h */
struct dem_xport;   /* the slab transport of a distributed run: transport.c */

struct dem_ctx {
    char msg[1024];
    dem_err_handler handler;
    void *handler_user;

    /* settings */
    double g[3];
    double dt, dt_user, dt_fraction, t_rayleigh, v_impact_max, skin, skin_user;
    double contact_reach; /* largest reach of the contact laws beyond touching [m] (timestep.c) */
    double r_min_decl, r_max_decl;
    int n_threads;
    unsigned long seed;
    int have_domain;
    double dom_lo[3], dom_hi[3];
    int sort_every;
    int simd; /* DEM_SIMD_*: the contact kernel's instruction set (dem_ctx_set_simd) */
    /* dem_io_restart_set_branch: a restart read takes the case's material values where they
     * differ from the file's and lists them here (io/restart_io.c) */
    int restart_branch;
    char restart_changes[1024];

    /* state */
    int initialised;
    double t;
    int64_t step;
    int64_t next_id;
    long rebuilds, lost, taken;
    double lost_mass, lost_energy, dissipated, taken_mass; /* lost_energy: also the taken's */
    /* exact energy account (dem_ctx_get_energy): work of all contact forces on the particles
     * (integrate.c), work of moving parts on the particles and elastic energy stored in part
     * contacts at the last evaluation (part/), elastic energy of all contacts at init */
    double work_contacts, work_parts_in, U_parts, U0;
    long contacts;
    /* largest squared displacement since the list build of particles [0, disp_n), found by the
     * drift of step disp_step (integrate.c), so the rebuild check needs no pass of its own */
    double disp2_max;
    size_t disp_n;
    int64_t disp_step;

    dem_material_rec mat[DEM_MAX_MATERIALS];
    int nmat;
    dem_pair_rec pair[DEM_MAX_MATERIALS * DEM_MAX_MATERIALS];

    dem_store p;
    dem_nlist nl;
    dem_tbuf tb;
    int64_t *idx_of_id;  /* id -> index (-1 if gone), size id_cap */
    size_t id_cap;

    gsl_rng *rng;
    struct dem_parts *parts;
    struct dem_inserts *ins;
    struct dem_clumps *cl; /* NULL until the first clump type: a clump-free run skips all */
    dem_comm *comm;        /* borrowed (dem_ctx_set_comm); NULL: one process */
    struct dem_xport *xp;  /* NULL unless comm has more than one rank (transport.c) */
    size_t ng;             /* ghosts, at [p.n, p.n + ng) of the store (0 without xp) */
};

/* Record a failure (message with what, where and the numbers) and return code. */
int dem_fail(dem_ctx *ctx, int code, const char *func, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define DEM_FAIL(ctx, code, ...) dem_fail((ctx), (code), __func__, __VA_ARGS__)

static inline dem_pair_rec *dem_pair_of(dem_ctx *ctx, int a, int b)
{
    return &ctx->pair[a * DEM_MAX_MATERIALS + b];
}

/* store.c */
int dem_store_reserve(dem_ctx *ctx, size_t cap);
/* Append a particle without checks; returns its index or -1 (no memory). */
long dem_store_append(dem_ctx *ctx, const dem_particle *p);
/* Remove particle at index k (swap with the last one); history entries of it are dropped at
 * the next rebuild, which the caller must force (dem_nlist_invalidate). */
void dem_store_remove(dem_ctx *ctx, size_t k);
/* Kinetic, rotational and potential energy of particle k [J] (what its removal takes away). */
double dem_store_energy(const dem_ctx *ctx, size_t k);
/* Rebuild idx_of_id from the store. */
int dem_store_index_ids(dem_ctx *ctx);
/* Make the id map cover ids up to max_id (the ids of other ranks' particles). */
int dem_store_id_map(dem_ctx *ctx, int64_t max_id);
/* Keep the particles with keep[k] != 0, in their order (stable: a migration must not reorder
 * the particles that stay); ids of the others are unmapped. */
void dem_store_compact(dem_ctx *ctx, const unsigned char *keep);
/* Particle state as DEM_PACK doubles (x y z, v, w, r, m, inv_m, inv_I, mass, mat, id): what a
 * migrating particle or a ghost carries. Ids below 2^53 are exact in a double. */
#define DEM_PACK 16
void dem_store_pack(const dem_ctx *ctx, size_t k, double *out);
/* Write packed state into slot k (k <= n + ghosts < cap); maps its id to k. */
void dem_store_unpack(dem_ctx *ctx, size_t k, const double *in);
/* Permute the store by `perm` (new index k holds old perm[k]); uses scratch of n doubles. */
int dem_store_permute(dem_ctx *ctx, const size_t *perm);

/* A contact history saved by particle ids (a < b) across a rebuild or a migration. */
typedef struct {
    int64_t a, b;
    double h[DEM_HIST];
} dem_saved_hist;

/* neighbour.c */
/* Build (or rebuild) the list: bin, optionally re-sort, list pairs within r_i + r_j + skin,
 * carry history over by id. */
int dem_nlist_build(dem_ctx *ctx, int resort);
/* 1 when some particle moved more than skin/2 since the last build (or the list is stale). */
int dem_nlist_needs_rebuild(dem_ctx *ctx, double part_disp);
void dem_nlist_invalidate(dem_ctx *ctx);
/* Save contact history by id before particles are removed (indices change). */
int dem_nlist_stash_history(dem_ctx *ctx);
void dem_nlist_free(dem_nlist *nl);

/* force.c: zero forces, add particle-particle contact forces and torques. */
int dem_forces_pairs(dem_ctx *ctx);
/* Each owned particle's share of a step's work, in the thread blocks' cost model (listed pairs,
 * contacts, part candidates); one each without a valid list. cost has p.n entries. */
void dem_forces_costs(const dem_ctx *ctx, double *cost);

/* integrate.c: velocity Verlet half-kick + drift, and the closing half-kick. */
void dem_integrate_first(dem_ctx *ctx);
void dem_integrate_second(dem_ctx *ctx);
/* dem_integrate_second, then dem_integrate_first of the next step, in one pass (bit-identical
 * to the two calls; dem_ctx_step uses it between the steps of one call). */
void dem_integrate_second_first(dem_ctx *ctx);

/* timestep.c: Rayleigh step, Hertz contact time, and the stability check of init. */
int dem_timestep_check(dem_ctx *ctx);
double dem_rayleigh_dt(double radius_m, double rho, double G, double nu);
/* Hertz contact duration of a pair (m*, R*, E*) impacting at v: 2.87 (m*^2/(R* E*^2 v))^(1/5). */
double dem_hertz_contact_time(double m_star, double R_star, double E_star, double v);

/* Elastic energy stored in all contacts now (pairs from the list, parts from their last
 * evaluation) [J]. */
double dem_elastic_energy(const dem_ctx *ctx);

/* used[m] = 1 for every material particles can have (present particles, inserters); with
 * neither, every material. Returns 1 when some particle material is known. */
int dem_particle_materials(const dem_ctx *ctx, unsigned char used[DEM_MAX_MATERIALS]);

/* Radius range of everything the run holds or will insert (particles, inserters, declared). */
void dem_radius_range(const dem_ctx *ctx, double *r_min, double *r_max);

/* ---- the distributed run (transport.c): every call a no-op without ctx->xp ---- */
/* Slabs over the domain's z, ghost width = the list's cut-off; keep the particles this rank
 * owns. At dem_ctx_init, after the time step check (collective). */
int dem_xport_init(dem_ctx *ctx);
void dem_xport_free(dem_ctx *ctx);
/* Agree on a status (dem_comm_agree) and on a flag (max over ranks): collective. */
int dem_xport_sync(dem_ctx *ctx, int rc, int *flag);
/* At a list build: drop the ghosts, send every particle outside this slab to its owner with
 * the saved histories whose lower id it is (*sv grows with those received). */
int dem_xport_migrate(dem_ctx *ctx, dem_saved_hist **sv, size_t *nsv);
/* After the migration (and a re-sort): the ghosts, appended at [n, n + ng). */
int dem_xport_ghosts(dem_ctx *ctx);
/* Each step without a build: the ghosts' positions and velocities from their owners. */
int dem_xport_forward(dem_ctx *ctx);
/* After the pair forces: what this rank's pairs put on ghosts, added to their owners. */
int dem_xport_reverse(dem_ctx *ctx);
/* The part histories at a migration (part_contact.c): stash them now (n entries), read an
 * entry's particle id, pack it (dem_parts_stash_width doubles), keep the entries with keep[k]
 * and add the nin packed ones received. */
size_t dem_parts_stash_width(void);
int dem_parts_stash_begin(dem_ctx *ctx, size_t *n);
int64_t dem_parts_stash_id(const dem_ctx *ctx, size_t k);
void dem_parts_stash_pack(const dem_ctx *ctx, size_t k, double *out);
int dem_parts_stash_keep(dem_ctx *ctx, const unsigned char *keep, const double *in, size_t nin);
/* 1 if this rank owns a particle at height z (1 without ranks). */
int dem_xport_owns(const dem_ctx *ctx, double z);
/* Every rank's owned particles inside the box [lo, hi] as x y z r (4 doubles each, in rank
 * order; *out malloc'ed, the caller frees it): the same on every rank (collective). */
int dem_xport_gather_box(dem_ctx *ctx, const double lo[3], const double hi[3], double **out,
                         size_t *n);
/* v[0..n) summed over the ranks in rank order (deterministic; collective). */
int dem_xport_sum(const dem_ctx *ctx, double *v, int n);

/* ---- machine parts (part/): called by the step; implemented in dem/src/part/ ---- */
int dem_parts_init(dem_ctx *ctx);          /* at dem_ctx_init */
int dem_parts_rebuild(dem_ctx *ctx);       /* after each neighbour-list build */
int dem_parts_forces(dem_ctx *ctx);        /* each step, after the pair forces */
/* The part contacts on the threads of the pair loop (force.c; one parallel region and one
 * particle partition for both): dem_parts_begin_on_threads zeroes the part loads and returns
 * 1 when the caller's nt threads shall each call dem_parts_eval_range for their particle
 * block, with thread number t (dem_parts_forces then only sums the part loads), 0 when
 * dem_parts_forces is to do it all. dem_parts_cands_below: candidates of particles < i. */
int dem_parts_begin_on_threads(dem_ctx *ctx, int nt);
void dem_parts_eval_range(dem_ctx *ctx, size_t i0, size_t i1, int t);
/* After all dem_parts_eval_range calls of the step (each of which also sums its block's part
 * loads), on one thread: those sums added in thread order into the part loads (status of a
 * stale candidate; dem_parts_forces then only books the energy terms). */
int dem_parts_sum_on_thread(dem_ctx *ctx);
size_t dem_parts_cands_below(const dem_ctx *ctx, size_t i);
/* The candidates' particle indices (non-decreasing), *n of them (NULL, 0: none). */
const int32_t *dem_parts_cand_index(const dem_ctx *ctx, size_t *n);
double dem_parts_max_disp(const dem_ctx *ctx); /* largest displacement of any part point since
                                                  the last rebuild [m] */
/* 1 if a sphere at x with radius r overlaps any part. */
int dem_parts_overlap(const dem_ctx *ctx, const double x[3], double r);
void dem_parts_free(dem_ctx *ctx);

/* ---- inserters (insert/) ---- */
int dem_inserts_init(dem_ctx *ctx);
int dem_inserts_step(dem_ctx *ctx);        /* each step, before the force evaluation */
void dem_inserts_radius_range(const dem_ctx *ctx, double *r_min, double *r_max);
void dem_inserts_free(dem_ctx *ctx);

/* ---- clumps (clump.c, clump_mass.c, clump_insert.c) ----
 * Rigid bodies of member spheres. Bodies are never re-ordered (an index is a body for the
 * whole run; a body that leaves the domain is marked dead). Members are store particles with
 * consecutive ids [id0, id0 + n); store.clump[i] is their body index. */
typedef struct {
    char name[64];
    int n, material;
    double t[DEM_CLUMP_MAX_MEMBERS][3]; /* member centres, template frame [m] */
    double r[DEM_CLUMP_MAX_MEMBERS];    /* member radii [m] */
    double b[DEM_CLUMP_MAX_MEMBERS][3]; /* member centres, body (principal) frame about the com */
    double m[DEM_CLUMP_MAX_MEMBERS];    /* member mass shares (by sphere volume), sum = M */
    dem_clump_props props;
    double M, I[3], inv_I[3];            /* body mass, principal moments, their inverses */
    double qA[4];                        /* rotation body -> template frame (columns: axes) */
} dem_clump_type_rec;

typedef struct {
    int type, alive;
    int64_t id0;                         /* first member id */
    size_t mo;                           /* offset of the members in the force stash (x6) */
    double X[3], V[3];                   /* centre of mass, velocity */
    double q[4];                         /* body frame -> world, unit quaternion (w, x, y, z) */
    double L[3];                         /* angular momentum about the com, world frame */
    double F[3], T[3];                   /* contact force and torque of the last evaluation */
} dem_body;

typedef struct {
    char name[64];
    const dem_region_type *rt; /* the region's type (insert/region.h) */
    dem_region_geo geo;        /* and what it precomputed */
    int type, max_attempts;
    int ntypes;                          /* > 0: a distribution over types[] by number */
    int types[DEM_CLUMP_MAX_TYPES_PER_INSERT];
    double cum[DEM_CLUMP_MAX_TYPES_PER_INSERT]; /* cumulative number fractions */
    long count, placed;
    double v[3], w[3];
    double count_per_s, mass_rate, duration, start; /* schedule (duration INFINITY: open) */
    double mass;                         /* mass placed [kg] */
    long failed;
    int next_type;                       /* rate schedules: type of the body due, -1 none */
    int done;                            /* schedule ended (all at once: placed) */
} dem_clump_ins;

struct dem_clumps {
    dem_clump_type_rec *types;
    int ntypes, cap_types;
    dem_body *b;
    long nb, cap_b;
    double *fstash;   /* member forces/torques of the last evaluation, 6 per member */
    size_t nmem, cap_fstash;
    dem_clump_ins *ins;
    int nins, cap_ins;
};

static inline int dem_has_clumps(const dem_ctx *ctx) { return ctx->cl && ctx->cl->nb > 0; }

/* Quaternion helpers (clump.c): q = (w, x, y, z); R(q) v = q v q*. */
void dem_quat_to_matrix(const double q[4], double R[9]);          /* row-major */
void dem_quat_mul(const double a[4], const double b[4], double out[4]);

/* Mass properties of a union of spheres on a grid of n x n columns (clump_mass.c). */
int dem_clump_mass_props(size_t n, const double (*c)[3], const double *r, double rho, int grid,
                         dem_clump_props *out);

/* A member sphere at x with radius r overlaps a particle of the store: its index, else -1
 * (particle.c; O(n), explicit additions only). */
long dem_particle_overlap_index(const dem_ctx *ctx, const double x[3], double r);

/* Step hooks (clump.c); each called only when dem_has_clumps(ctx). */
void dem_clumps_hide_forces(dem_ctx *ctx);   /* before dem_integrate_first */
int dem_clumps_first(dem_ctx *ctx);          /* after it: kick, drift, rotate; set members */
void dem_clumps_filter_list(dem_ctx *ctx);   /* after each list build: drop same-body pairs */
void dem_clumps_gather(dem_ctx *ctx);        /* after the force passes: sum onto the bodies */
void dem_clumps_second(dem_ctx *ctx);        /* after dem_integrate_second (shows forces) */
void dem_clumps_show_forces(dem_ctx *ctx);   /* put the gathered member forces back */
/* Kinetic (translational, rotational) and potential energy and momentum of the live bodies. */
void dem_clumps_energy(const dem_ctx *ctx, double *k, double *r, double *u, double p[3]);
/* The same for the live bodies whose first member id is > id_after (momentum not summed). */
void dem_clumps_energy_above(const dem_ctx *ctx, int64_t id_after, double *k, double *r,
                             double *u);
/* Mark bodies with a member outside the domain dead, book them as lost; returns how many. */
long dem_clumps_escape(dem_ctx *ctx);
/* Materials and radius range of the clump types. */
void dem_clumps_materials(const dem_ctx *ctx, unsigned char used[DEM_MAX_MATERIALS]);
void dem_clumps_radius_range(const dem_ctx *ctx, double *r_min, double *r_max);
/* Clump inserters: place the all-at-once ones due at init (clump_insert.c); returns bodies
 * placed or < 0 on error. */
long dem_clumps_insert_init(dem_ctx *ctx);
/* Each step, after the sphere inserters: what the rate schedules (and late all-at-once ones)
 * have due now. DEM_OK or an error status. */
int dem_clumps_insert_step(dem_ctx *ctx);
/* Restart state (bodies, types for the check, inserter counts), as the part/insert blobs. */
size_t dem_clumps_state_pack(const dem_ctx *ctx, void *buf, size_t cap);
int dem_clumps_state_unpack(dem_ctx *ctx, const void *buf, size_t n);
void dem_clumps_free(dem_ctx *ctx);

#endif
