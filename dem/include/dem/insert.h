/* dem/insert.h: inserters -- particles generated in a volume or on a surface, all at once, at a
 * count rate or at a mass rate, with a size distribution, an initial velocity and spin, placed
 * at random without overlapping existing particles or machine parts.
 *
 * Region shapes and size distributions are types selected by name (docs/style.md §4): regions "box",
 * "cylinder" (volumes) and "rectangle" (a generating surface, e.g. a chute inlet); distributions
 * "constant", "uniform", "normal", "table". dem_region_types()/dem_size_types() list them.
 *
 * Lifecycle: fill a dem_insert_spec (start from dem_insert_spec_default()), dem_insert_add()
 * before dem_ctx_init. At init the inserters report their radius range to the time-step check,
 * and every "all at once" inserter with start_s = 0 places its particles. Rate inserters (and
 * all-at-once ones with start_s > 0) insert during dem_ctx_step, before the force evaluation.
 *
 * Placement: random trial positions from the context's RNG stream (deterministic for a seed),
 * each tested against the particles near it (a cell grid over the region, not all pairs) and
 * against the parts; a radius is drawn once per particle and kept across trials, so rejection
 * does not bias the size distribution. Spheres lie wholly inside a volume region; on a
 * rectangle their centres lie on the patch, inset by the radius from its edges. */
#ifndef ELEVSIM_DEM_INSERT_H
#define ELEVSIM_DEM_INSERT_H

#include <stddef.h>
#include <dem/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Region of an inserter. Only the fields of the chosen type are read. */
typedef struct {
    const char *type;           /* "box", "cylinder" or "rectangle" */
    double lo_m[3], hi_m[3];    /* box: opposite corners, lo < hi on every axis */
    double base_m[3];           /* cylinder: centre of one end disc */
    double axis[3];             /* cylinder: direction from that end to the other (normalised
                                   by the library), dimensionless */
    double radius_m, length_m;  /* cylinder */
    double corner_m[3];         /* rectangle: one corner of the patch */
    double edge1_m[3], edge2_m[3]; /* rectangle: the two edges from that corner, perpendicular */
} dem_region;

/* Size (radius) distribution by number of particles. Only the fields of the type are read. */
typedef struct {
    const char *type;     /* "constant", "uniform", "normal" or "table" */
    double radius_m;      /* constant */
    double min_m, max_m;  /* uniform: bounds; normal: truncation bounds (both 0: mean -/+ 3 sd,
                             the lower one at least mean/10) */
    double mean_m, sd_m;  /* normal (sd 0 is refused: use constant) */
    size_t n;             /* table: number of entries (1..64) */
    const double *radii_m;       /* table: radii, copied */
    const double *mass_fraction; /* table: mass fraction of each radius, copied, normalised to
                                    sum 1; the number fraction follows as mass / r^3 */
} dem_size_dist;

/* One inserter. */
typedef struct {
    const char *name;        /* label for messages (copied); NULL: "insert <index>" */
    dem_region region;
    dem_size_dist size;
    int material;            /* material index (dem_material_find) */
    long count;              /* count schedules: particles to insert in all (> 0) */
    double count_per_s;      /* 0: all `count` at once at start_s; > 0: this many per second
                                from start_s (the first at start_s) until `count` are placed */
    double mass_rate_kg_s;   /* > 0: mass schedule (count must be 0): this rate from start_s for
                                duration_s */
    double duration_s;       /* mass schedule only; INFINITY (default): to the end of the run */
    double start_s;          /* >= 0, default 0 */
    double v_m_s[3];         /* initial velocity */
    double v_spread_m_s;     /* each velocity component gets a uniform offset in [-s, s] */
    double w_rad_s[3];       /* initial spin */
    int max_attempts;        /* trial positions per particle before giving up (default 1000) */
} dem_insert_spec;

/* Defaults: region "box" and size "constant" (other fields zero, so both must still be filled),
 * material 0, start 0, duration INFINITY, no velocity, 1000 attempts. */
dem_insert_spec dem_insert_spec_default(void);

/* Add an inserter (before dem_ctx_init); *id (if non-NULL) gets its index (0, 1, ...).
 * Everything is checked at once: DEM_E_INPUT names the inserter and the bad field with its value
 * (unknown type names list the known ones). At init: DEM_E_INPUT when an all-at-once region
 * cannot hold its count at all (solid volume > 0.6 of a volume region, covered area > 0.9 of a
 * rectangle), with the numbers, or when the region lies outside the domain box. */
int dem_insert_add(dem_ctx *ctx, const dem_insert_spec *spec, int *id);
/* Number of inserters. */
int dem_insert_count(const dem_ctx *ctx);
/* The rate of a mass-schedule inserter [kg/s] (0 for a count schedule); DEM_E_INPUT for a bad
 * id. */
int dem_insert_get_mass_rate(const dem_ctx *ctx, int id, double *kg_s);
/* Set that rate (before dem_ctx_init): how a coupled case's duty sets the feed. DEM_E_INPUT
 * for a bad id, a count schedule, a rate not finite and > 0, or after dem_ctx_init. */
int dem_insert_set_mass_rate(dem_ctx *ctx, int id, double kg_s);

/* What an inserter has done so far. A particle is "due" when the schedule says it should be in;
 * a due particle that finds no free place within max_attempts is counted in `failed` and tried
 * again at the next step (rate schedules) or given up (all at once: then placed < count). */
typedef struct {
    long placed;         /* particles placed */
    double mass_kg;      /* their mass */
    long due;            /* count schedules: particles due by now */
    double due_mass_kg;  /* mass schedules: mass due by now */
    long failed;         /* placement failures (the warning counter) */
    int done;            /* 1 when the schedule is complete (or given up) */
} dem_insert_stats;
/* Stats of inserter `id`; DEM_E_INPUT for a bad id. */
int dem_insert_get_stats(const dem_ctx *ctx, int id, dem_insert_stats *out);
/* Sum of `failed` over all inserters: non-zero means some insertion fell behind its schedule. */
long dem_insert_get_warnings(const dem_ctx *ctx);

/* Smallest and largest radius a distribution can produce [m], and its mean radius [m]; checks
 * the distribution as dem_insert_add does (DEM_E_INPUT with the message in ctx). */
int dem_size_dist_get_range(dem_ctx *ctx, const dem_size_dist *d, double *r_min_m,
                            double *r_max_m, double *r_mean_m);

/* NULL-terminated lists of the known type names (static). */
const char *const *dem_region_types(void);
const char *const *dem_size_types(void);

#ifdef __cplusplus
}
#endif
#endif
