/* mdl/labtest.h: virtual versions of the source book's material lab tests (Gelnar & Zegzulka
 * 2019, ch. 6, Tables 6.1-6.2) run in the DEM, and the calibration of DEM material parameters
 * on measured lab values (`elevsim calibrate-material`, docs/material-calibration.md).
 *
 * Tests (each builds and frees its own dem_ctx; all are deterministic for a given set-up):
 *   drop     a sphere dropped from H onto a plate: e = sqrt(h/H) from the bounce height h
 *            (book eq 6.3). Measures the particle-wall restitution.
 *   slide    a plate of glued spheres on a tilting plane: tan of the angle at which it starts
 *            to slide. Measures the particle-wall static friction mu_s.
 *   roll     a plate loaded with 1.1 kg on loose spheres on a tilting plane (plate and plane of
 *            the wall material): tan of the angle at which it starts to roll. Measures the
 *            particle-wall rolling friction mu_r (type A: tan alpha = mu_r, see labtest.c).
 *   repose   spheres poured from a funnel outlet onto a round tray; the angle of repose is fitted
 *            to the pile surface. Depends on the particle-particle pair (and the tray's).
 *   bulk     spheres poured into a cylinder and settled; bulk density = mass / volume of the
 *            filled height (the wall effect of a cylinder a few diameters wide is reported).
 *
 * Lifecycle: fill a mdl_lab_setup (start from mdl_lab_setup_default()), call a test's _eval.
 * Not thread-safe on one mdl_ctx; the tests themselves run on setup.threads threads. */
#ifndef ELEVSIM_MDL_LABTEST_H
#define ELEVSIM_MDL_LABTEST_H

#include <stddef.h>

#include <dem/material.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The calibration particle, the material it is tested against and their interactions. The
 * name strings are borrowed. */
typedef struct {
    dem_material particle; /* the spheres' material (density, E or G, nu) */
    dem_material wall;     /* the plate / plane / tray material */
    double radius_m;       /* sphere radius [m], > 0 */
    dem_pair pw;           /* particle-wall interaction (e, mu_s, mu_r, rolling model) */
    dem_pair pp;           /* particle-particle interaction */
    double dt_fraction;    /* of the Rayleigh step, dimensionless (default 0.25) */
    unsigned long seed;    /* RNG seed of the pouring tests (default 1) */
    int threads;           /* OpenMP threads (default 1) */
} mdl_lab_setup;

/* The numerics only (dt_fraction 0.25, seed 1, one thread, default pairs); no materials and no
 * radius: a test refuses such a set-up until the caller or mdl_lab_setup_load gives them. */
mdl_lab_setup mdl_lab_setup_default(void);
/* The set-up of `particle` spheres of radius_m against `wall` from a materials-1 file (path;
 * NULL: the data directory's materials.yaml, the source book's Tables 6.1 and 6.2): both
 * materials and the particle-wall and particle-particle interactions. The names are borrowed.
 * MDL_OK, or MDL_E_INPUT naming the file and the material or pair it lacks. */
int mdl_lab_setup_load(mdl_ctx *ctx, const char *path, const char *particle, const char *wall,
                       double radius_m, mdl_lab_setup *s);

/* ---- drop test ---- */
typedef struct {
    double drop_height_m;    /* H_p: drop height of the sphere's lowest point above the plate */
    double bounce_height_m;  /* h_p: apex of the first bounce above the plate */
    double restitution;      /* sqrt(h_p / H_p) (eq 6.3), dimensionless */
    double impact_speed_m_s; /* speed at first touch */
    double contact_time_s;   /* duration of the first contact */
} mdl_lab_drop_result;

/* Drop the sphere from rest, drop_height_m (> 0, <= 10) above a horizontal plate of the wall
 * material, and read the apex of the first bounce from the ballistic flight after separation
 * (z + v_z^2 / 2g, exact for free flight). MDL_E_INPUT on a bad set-up (message names the
 * field), MDL_E_NOCONV when the sphere does not leave the plate within 1 s. */
int mdl_labtest_drop_eval(mdl_ctx *ctx, const mdl_lab_setup *s, double drop_height_m,
                          mdl_lab_drop_result *out);

/* ---- tilting-plane tests ---- */
typedef struct {
    double tan_angle;   /* tan of the smallest tilt at which the plate moves, dimensionless */
    double angle_rad;
    double resolution;  /* half-width of the final bisection bracket in tan_angle */
    int runs;           /* DEM runs made */
} mdl_lab_tilt_result;

/* Options of the tilting-plane tests (defaults from mdl_lab_tilt_default()). */
typedef struct {
    double tan_lo, tan_hi;  /* initial bracket of tan(alpha); the plate must hold at tan_lo and
                               move at tan_hi (checked) */
    double tol;             /* bisection stops when the bracket is narrower than 2 tol */
    double ramp_s;          /* the tilt is raised smoothly from 0 over ramp_s [s] ... */
    double hold_s;          /* ... then held for hold_s [s] */
    double slip_m;          /* the plate has moved when its displacement along the slope
                               exceeds slip_m [m] */
    int n_spheres;          /* slide: spheres glued into the plate (1..16); roll: loose spheres
                               (under the plate, if any) */
    double load_kg;         /* roll: mass of the loaded plate [kg] (the book's: 1.1); 0: no
                               plate, the loose spheres roll on the plane themselves (the same
                               threshold tan a = mu_r for type A; see the note below) */
} mdl_lab_tilt_opts;

/* tan range [0, 1.2], tol 1e-3 (relative), ramp 0.015 s, hold 0.04 s, slip 0 (= 1e-3 R for
 * slide, 1e-4 R for roll), 3 spheres, load 0.
 * Note (measured, docs/material-calibration.md): with the DEM's type-A law the book's 1.1 kg
 * plate creeps at any tilt: the constant rolling torque of a loaded sphere changes its spin by
 * mu_r R F_n dt / I per step (0.7 rad/s at dt = 0.25 T_R), more than the spin it should stop,
 * so the torque flips sign every step and averages to ~0. A 1 g plate at dt = 0.05 T_R gives
 * tan a = mu_r; hence the default of no plate. */
mdl_lab_tilt_opts mdl_lab_tilt_default(void);

/* Sliding friction: a plate of o->n_spheres glued spheres (a rigid, non-rotating group: after
 * every step each sphere gets the group's mean velocity and zero spin) on a plane of the wall
 * material, tilted by turning gravity. Bisection on tan(alpha) of hold / slide. o NULL:
 * defaults. MDL_E_INPUT when the plate does not hold at tan_lo or does not move at tan_hi. */
int mdl_labtest_slide_eval(mdl_ctx *ctx, const mdl_lab_setup *s, const mdl_lab_tilt_opts *o,
                           mdl_lab_tilt_result *out);

/* Rolling friction: a rigid plate (a plane of the wall material, mass o->load_kg, translation
 * only, integrated here by velocity Verlet on the DEM's part load) on o->n_spheres loose spheres
 * on a base plane of the wall material, tilted by turning gravity. Bisection as for slide. */
int mdl_labtest_roll_eval(mdl_ctx *ctx, const mdl_lab_setup *s, const mdl_lab_tilt_opts *o,
                          mdl_lab_tilt_result *out);

/* ---- pouring tests (particle-particle pair) ---- */
typedef struct {
    long n_particles;     /* spheres poured (default 1500) */
    double tray_radius_m; /* repose: radius of the round tray (0: from n_particles) */
    double cylinder_radius_m; /* bulk: inner radius of the cylinder (0: 10 R, or less for few
                                 spheres, so that the fill stands >= 20 R high) */
    double pour_rate_kg_s;    /* default 0.2 (1000 spheres of 6 mm per second) */
    double settle_s;          /* after the pour (default 0.3) */
    int n_sectors;            /* repose: azimuthal sectors the pile is read in (0: 8) */
} mdl_lab_pour_opts;
/* 1500 spheres, tray and cylinder radius 0 (from the count), 0.2 kg/s, 0.3 s settling. */
mdl_lab_pour_opts mdl_lab_pour_default(void);

#define MDL_LAB_MAX_SECTORS 32

typedef struct {
    double angle_rad;      /* angle of repose: mean of the sectors' flank angles */
    double angle_sd_rad;   /* its standard error: sector_sd_rad / sqrt(n_sectors) */
    double height_m;       /* pile height (highest sphere top) */
    long n_on_tray;        /* spheres left on the tray */
    double sim_s;          /* simulated time [s] (0 from mdl_labtest_repose_read) */
    double sector_sd_rad;  /* spread (sample sd) of the sectors' angles: the reading's scatter */
    int n_sectors;         /* sectors with a flank fit */
    double sector_angle_rad[MDL_LAB_MAX_SECTORS]; /* each sector's angle (NaN: too few points) */
    double pooled_angle_rad, pooled_sd_rad; /* one line through all sectors' flank points, and
                                               the standard error of its slope as an angle */
    long n_surface;        /* visible sphere tops on the flank band, all sectors */
    double bed_m;          /* bed level: median visible top in the tray's outer tenth */
} mdl_lab_repose_result;

/* Options of the pile reading (mdl_lab_repose_read_default: 8 sectors, band 0.2 .. 0.8,
 * cover radius 1.25). */
typedef struct {
    int n_sectors;         /* azimuthal sectors, 3 .. MDL_LAB_MAX_SECTORS */
    double band_lo, band_hi; /* the flank: visible tops between these fractions of the way
                                from the bed to the apex (off the foot and the rounded top) */
    double cover_radius;   /* a sphere is hidden when another centre lies within this many of
                              its radii horizontally and more than one radius higher */
} mdl_lab_repose_read_opts;
mdl_lab_repose_read_opts mdl_lab_repose_read_default(void);

/* Read the angle of repose from a pile of n spheres (centres x, y, z and radii r [m], tray
 * surface at z = 0 centred on the z axis, radius tray_radius_m), as from photographs taken all
 * round the pile: the visible sphere tops (see cover_radius) are split into o->n_sectors
 * azimuthal sectors; in each, a least-squares line z = a - b r through the tops on the flank
 * band gives the sector's angle atan(b). The angle is the sectors' mean, its standard error their
 * spread over sqrt(n_sectors) (the sectors see different grains: their scatter is the reading's
 * uncertainty; neighbouring sectors share the apex, so this is a lower bound when the pile is
 * lopsided). o NULL: defaults. Spheres below z = 0 or beyond the tray are ignored.
 * MDL_E_INPUT on bad options, MDL_E_NOCONV when fewer than 3 sectors have >= 5 flank points,
 * MDL_E_NOMEM. The arrays are read only. */
int mdl_labtest_repose_read(mdl_ctx *ctx, const double *x, const double *y, const double *z,
                            const double *r, size_t n, double tray_radius_m,
                            const mdl_lab_repose_read_opts *o, mdl_lab_repose_result *out);

/* Angle of repose: spheres poured at pour_rate_kg_s from a funnel outlet (a cylinder of radius
 * 5 R above the tray's centre) onto a round tray of the wall material with a rim 2 R high, which
 * holds a bed of spheres (spheres falling off the tray are removed), read by
 * mdl_labtest_repose_read in o->n_sectors sectors. MDL_E_INPUT on bad options, MDL_E_NOCONV
 * when the pile cannot be read (too flat: fewer than 3 sectors with a flank). */
int mdl_labtest_repose_eval(mdl_ctx *ctx, const mdl_lab_setup *s, const mdl_lab_pour_opts *o,
                            mdl_lab_repose_result *out);

typedef struct {
    double density_kg_m3;  /* bulk density of the core (spheres' mass in the cylinder between
                              5 R above the floor and 5 R below the fill height / its volume) */
    double density_full_kg_m3; /* mass / (pi r^2 H) of the whole fill (wall and top included) */
    double fill_height_m;
    double solid_fraction; /* density / particle density */
} mdl_lab_bulk_result;

/* Bulk density: spheres poured into a cylinder of the wall material (default radius 10 R) and
 * settled. The wall loosens the packing within ~ 2 R of it (Benenati & Brosilow 1962); the
 * core density excludes the top and bottom layers but keeps the wall zone, as a lab cylinder
 * does: both figures are reported. */
int mdl_labtest_bulk_eval(mdl_ctx *ctx, const mdl_lab_setup *s, const mdl_lab_pour_opts *o,
                          mdl_lab_bulk_result *out);

/* ---- calibration on measured lab values (lab-values-1 files) ---- */
typedef struct mdl_labfit mdl_labfit;

/* Read measured lab values (format `lab-values-1`, docs/material-calibration.md) and the
 * materials they refer to. Errors name file, line and key. *out owns everything. */
int mdl_labfit_open(mdl_ctx *ctx, const char *path, mdl_labfit **out);
/* The same from text; `name` stands for the file in messages, base_dir resolves the
 * materials file (NULL: "."). */
int mdl_labfit_open_string(mdl_ctx *ctx, const char *name, const char *text,
                           const char *base_dir, mdl_labfit **out);
/* Free the fit (NULL-safe; sets *f = NULL). */
void mdl_labfit_close(mdl_labfit **f);
/* Called with a line of progress text for every virtual test run (NULL: quiet). MDL_OK. */
int mdl_labfit_set_progress(mdl_labfit *f, void (*fn)(const char *line, void *user), void *user);

/* Fit the parameters the file asks for. Per wall material: e from the drop test, mu_s from
 * the sliding test, mu_r from the rolling test, each by a 1-D root (Brent) of virtual = measured,
 * since each virtual test depends on its parameter alone (see fit.c); the particle's G from the
 * drop test's contact time if asked; the particle-particle mu_s and mu_r from the angle of repose
 * and the bulk density together, by weighted least squares (GSL multifit_nlinear,
 * Levenberg-Marquardt) on planes fitted over star designs of pours with the file's seed list
 * (particle_particle.seeds, default 1..4), with a bootstrap over the seeds
 * (particle_particle.bootstrap resamples, default 400) for the 95 % interval. MDL_E_NOCONV when a root cannot be
 * bracketed in the parameter's range (the message gives the virtual values at the ends). */
int mdl_labfit_eval(mdl_ctx *ctx, mdl_labfit *f);

/* One fitted parameter. Strings are owned by the fit. */
typedef struct {
    const char *material_a, *material_b; /* the pair (b NULL for a material property) */
    const char *name;       /* "restitution", "static_friction", "rolling_friction",
                               "shear_modulus_Pa" */
    double value, sd;       /* fitted value and its standard deviation (from the measurement's
                               uncertainty through the local slope, or the LSQ covariance) */
    const char *measured;   /* what was measured ("bounce_height_m", "sliding_angle_deg", ...) */
    double meas, meas_sd;   /* measured value (mean) and its standard deviation */
    double virt;            /* the virtual test's value at the fitted parameter */
    double residual;        /* (virt - meas) / meas_sd, dimensionless */
    int runs;               /* virtual tests run for this parameter */
    /* particle-particle mu_s, mu_r (NaN for the others): the bootstrap over the seed list and
     * the measurements -- its sd and its 95 % percentile interval. sd above is then the
     * Jacobian's, (J^T J)^-1 with the measurement and the virtual mean's variance. */
    double sd_bootstrap, ci95_lo, ci95_hi;
} mdl_labfit_param;

/* The particle-particle fit's local model (after mdl_labfit_eval with repose and bulk density):
 * planes fitted by least squares over the last star design of pours, y = y0 + dy/dmu_s (mu_s -
 * centre_s) + dy/dmu_r (mu_r - centre_r), with the standard errors of the slopes and the
 * scatter of one pour about the plane (the virtual test's own noise). Angles in rad. */
typedef struct {
    double centre[2], step[2];                 /* (mu_s, mu_r) of the design and half-widths */
    double repose_rad, d_repose_d_mus, d_repose_d_mur, d_repose_sd[2];
    double bulk_kg_m3, d_bulk_d_mus, d_bulk_d_mur, d_bulk_sd[2];
    double repose_scatter_rad, bulk_scatter_kg_m3;
    int n_designs, n_seeds, n_pours;           /* designs run, seeds per point, pours in all */
    int n_boot, n_boot_at_bound;               /* bootstrap fits, how many hit the trust region */
    int at_bound;                              /* the solution lies on the trust region's edge */
} mdl_labfit_pp_model;
/* Fill *out; MDL_E_INPUT when no particle-particle fit was made. */
int mdl_labfit_get_pp_model(const mdl_labfit *f, mdl_labfit_pp_model *out);

/* Number of fitted parameters after mdl_labfit_eval (0 before). */
size_t mdl_labfit_get_count(const mdl_labfit *f);
/* The i-th fitted parameter (0-based, in fitting order); MDL_E_INPUT for i out of range. The
 * strings in *out are owned by f. */
int mdl_labfit_get_param(const mdl_labfit *f, size_t i, mdl_labfit_param *out);
/* Write the materials and the fitted interactions as a `materials-1` file that DEM case files
 * load with `materials_file:` (atomically: temp + rename). MDL_E_IO names the path. */
int mdl_labfit_write_materials(mdl_ctx *ctx, const mdl_labfit *f, const char *path);

#ifdef __cplusplus
}
#endif
#endif
