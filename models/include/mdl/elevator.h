/* mdl/elevator.h: the validation elevator as a coupled model -- the machine geometry around the
 * belt as DEM parts (casing with separate up and down shafts, boot, head hood, feed chute,
 * discharge chute) and the coupled case file (docs/coupled-run.md) that ties a DEM case
 * (mdl/dem_case.h: materials, particles, inserters, run and output settings), a machine
 * (mdl/machine.h), the bucket (parametric, mdl/bucket.h, or an STL file) and the drive and
 * coupling settings together.
 *
 * Frame: x horizontal from the up leg to the down leg, z up, y
 * across the belt, boot drum axis at the origin, head drum axis at (0, 0, head_height). The
 * casing is derived from the machine (mdl_casing_derive: the buckets' sweep, the outer radius
 * of the bucket path and its rim corner, with stated clearances); the machine file's and the
 * case's `casing:` sections may give each dimension. */
#ifndef ELEVSIM_MDL_ELEVATOR_H
#define ELEVSIM_MDL_ELEVATOR_H

#include <stddef.h>

#include <dem/ctx.h>
#include <drive/params.h>
#include <mdl/bucket.h>
#include <mdl/cfg.h>
#include <mdl/ctx.h>
#include <mdl/dem_case.h>
#include <mdl/machine.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Casing around the belt, every value [m]. Walls are thin boxes (`wall_m` thick); the two side
 * covers are planes at y = +-half_width (transparent Plexiglas on the rig). */
typedef struct {
    double half_width_m;      /* covers at y = +-this (> bucket half width) */
    double outer_x_m;         /* outer walls of both shafts and the boot at x = +-this */
    double divider_x_m;       /* the divider between the shafts spans x in +-this (inside the
                                 belt loop: < drum radius) */
    double divider_z_m[2];    /* its bottom and top (between the drums) */
    double boot_floor_z_m;    /* boot floor (below the buckets' sweep) */
    double boot_floor_half_m; /* the flat floor spans x in +-this; 45 deg slopes rise from its
                                 edges to the outer walls (a trough that keeps a boot fill
                                 under the drum, where the buckets dig) */
    double roof_z_m;          /* head hood roof (above the buckets' sweep) */
    double feed_opening_z_m[2];      /* opening in the up-side outer wall for the feed chute */
    double discharge_opening_z_m[2]; /* opening in the down-side outer wall for the discharge */
    double feed_outlet_m[2];  /* (x, z) of the feed chute's lower (outlet) edge: sheet
                                 (-0.20, 0.35) */
    double feed_length_m;     /* chute length along its slope */
    double feed_angle_rad;    /* inclination (sheet: 45 deg), rising away from the belt */
    double discharge_lip_m[2];/* (x, z) of the discharge chute's upper (lip) edge */
    double discharge_length_m;
    double discharge_angle_rad; /* inclination, falling away from the belt */
    double wall_m;            /* wall (box) thickness */
    double boot_clearance_m;  /* 0: the flat floor and slopes above. > 0: a boot shaped to the
                                 buckets' path: the floor part is a half-cylinder trough (a
                                 trimesh) about the boot drum axis, radius = the rim corner's
                                 sweep + this clearance, and the two slope parts rise at 45 deg
                                 from its rim (z = 0, x = +-radius) to the outer walls;
                                 boot_floor_z_m is then -radius and boot_floor_half_m unused */
} mdl_casing;

/* What a casing is derived from: the machine's drums and buckets. */
typedef struct {
    double drum_radius_m, head_height_m;
    double reach_m;      /* the buckets' outermost point, outward of the belt's pitch line */
    double projection_m; /* the bucket's depth from its rear wall to its lip */
    double height_m;     /* the bucket's length along the belt */
    double width_m;      /* the wider of the bucket and the belt */
} mdl_casing_basis;

/* The dimensions a machine or case file gives for its casing (section `casing:`,
 * docs/machine-format.md); NaN for a value not given, which mdl_casing_derive then derives.
 * Heights near the head are given below the head drum axis, so that they follow the centres. */
typedef struct {
    double half_width_m, outer_x_m, divider_x_m;
    double divider_clearance_m;   /* the divider's ends from the drum axes */
    double boot_floor_z_m, boot_floor_half_m, boot_clearance_m;
    double roof_clearance_m;      /* roof above the buckets' sweep about the head axis */
    double feed_outlet_m[2], feed_angle_deg, feed_length_m, feed_opening_z_m[2];
    double discharge_lip_x_m, discharge_lip_below_head_m, discharge_angle_deg;
    double discharge_length_m, discharge_opening_below_head_m[2]; /* lower, upper edge */
    double wall_m;
} mdl_casing_spec;

/* Where the values of a casing came from, for refusals: the `casing:` sections of the case and
 * of the machine file (either NULL) and the machine file's path. */
typedef struct {
    mdl_node *case_section, *machine_section;
    const char *machine_path;
} mdl_casing_where;

/* A spec with nothing given (every value NaN). */
mdl_casing_spec mdl_casing_spec_none(void);
/* Read the casing keys of `section` (a machine file's or a case's `casing:`; NULL: nothing)
 * over *spec: the values it gives replace those in *spec. Errors name file, line and key. */
int mdl_casing_spec_read(mdl_ctx *ctx, mdl_node *section, mdl_casing_spec *spec);
/* The casing for machine b: each value of spec that is given, the others derived from the
 * drums and buckets with the clearances of docs/machine-format.md ("Casing"). */
mdl_casing mdl_casing_derive(const mdl_casing_basis *b, const mdl_casing_spec *spec);
/* The belt's width and thickness for the DEM geometry and the casing (belt.width_m,
 * belt.thickness_m of the machine file at root): unless given, 50 mm wider than the buckets and
 * 8 mm thick (a two-ply EP belt with its covers) [assumed]. Errors name file, line and key. */
int mdl_belt_dims(mdl_ctx *m, mdl_node *root, double bucket_width_m, double *width_m,
                  double *thickness_m);

/* The casing of the machine file at machine_path (drive train P, parametric bucket b): its
 * `casing:` section over the dimensions derived from P, b and the belt width. */
int mdl_casing_for_machine(mdl_ctx *ctx, const char *machine_path, const drive_params *P,
                           const mdl_bucket *b, mdl_casing *out);

/* The parametric bucket of the machine file at machine_path (its buckets.shape, required; keys
 * given there: front_tilt_deg 15, wall_m 0.002; the rear wall on the belt's outer face),
 * checked. */
int mdl_bucket_of_machine(mdl_ctx *ctx, const char *machine_path, mdl_bucket *b);

/* Parts made by mdl_casing_build, in this order (the indices are first + MDL_CASING_*). */
enum {
    MDL_CASING_COVER_NEG_Y = 0, MDL_CASING_COVER_POS_Y, MDL_CASING_BOOT_FLOOR,
    MDL_CASING_UP_OUTER_LOW, MDL_CASING_UP_OUTER_HIGH, MDL_CASING_DOWN_OUTER_LOW,
    MDL_CASING_DOWN_OUTER_HIGH, MDL_CASING_ROOF, MDL_CASING_DIVIDER, MDL_CASING_FEED_CHUTE,
    MDL_CASING_DISCHARGE_CHUTE, MDL_CASING_BOOT_SLOPE_NEG_X, MDL_CASING_BOOT_SLOPE_POS_X,
    MDL_CASING_N
};
/* The two drums with the belt wrapped on them, as cylinders (axis along y, radius = pitch
 * radius + drum_cover_m, length = belt width), made by mdl_drums_build; the coupling turns them
 * with the drive's drum speeds and moves the boot drum with the take-up (cpl_settings). */
enum { MDL_DRUM_BOOT = 0, MDL_DRUM_HEAD = 1 };
/* Create the boot and head drums in d (material: the belt face's); *first gets the boot drum's
 * part index, the head drum follows. */
int mdl_drums_build(mdl_ctx *ctx, dem_ctx *d, double drum_radius_m, double head_height_m,
                    double cover_m, double width_m, int material, int *first);
/* Name of casing part i (MDL_CASING_*), for output. */
const char *mdl_casing_part_name(int i);

/* Check the casing (positive sizes, openings ordered, walls clear of the buckets' sweep for a
 * bucket reaching `reach_m` outward of the pitch line and `height_m` along it); MDL_E_INPUT
 * names the key, where it was given (w: the file and line of the case's or the machine's
 * `casing:` entry, or "derived from" the machine; w NULL: the key only) and what would fit. */
int mdl_casing_check(mdl_ctx *ctx, const mdl_casing *c, double drum_radius_m,
                     double head_height_m, double reach_m, double height_m,
                     const mdl_casing_where *w);

/* Create the casing parts in d: walls, floor, roof, divider and chutes of material `walls`,
 * covers of material `covers`. *first gets the index of the first part (MDL_CASING_N parts in
 * the order above). The DEM domain is left to the caller (particles beyond the discharge chute
 * leave the machine). MDL_E_INPUT with the solver's message on a refusal. */
int mdl_casing_build(mdl_ctx *ctx, const mdl_casing *c, dem_ctx *d, int walls, int covers,
                     int *first);

/* Bucket surface read from an STL file (ASCII or binary; coordinates times `scale`) in the bucket
 * frame of mdl/bucket.h, as arrays for cpl_settings: *vert (3 per vertex) and *tri (3 per
 * triangle), malloc'ed, caller frees. Vertices with identical coordinates are merged. */
int mdl_bucket_read_stl(mdl_ctx *ctx, const char *path, double scale, double **vert, size_t *nv,
                        int **tri, size_t *nt);

/* A coupled case (format tag `elevsim: coupled-case-1`, docs/coupled-run.md). */
typedef struct mdl_elevator_case mdl_elevator_case;

enum { MDL_ELEVATOR_MAX_OVERRIDES = 32 };

/* What a coupled run needs besides the solvers. Arrays are owned by the case. */
typedef struct {
    const char *name;             /* case name (file name without directory) */
    double duration_s;            /* from the DEM case's run.duration_s */
    double frequency_Hz;          /* converter frequency, held */
    double initial_speed_m_s;     /* belt speed at t = 0 (0: at rest) */
    int exchange_every;           /* DEM steps per exchange */
    double prescribed_speed_m_s;  /* > 0: buckets on the rigid path, drive not advanced */
    int bucket_material, casing_material, cover_material; /* DEM material indices */
    const double *bucket_vert;    /* bucket mesh, bucket frame */
    size_t bucket_nv;
    const int *bucket_tri;
    size_t bucket_nt;
    int parametric_bucket;        /* 1: mdl/bucket.h shape (then `bucket` is valid) */
    mdl_bucket bucket;
    double bucket_cavity_m3;      /* V_k: the parametric bucket's, or a closed STL cup's to its
                                     brim (0 for an open STL surface) */
    int casing;                   /* 1: the casing parts were made */
    int casing_first_part;
    int drum_first_part;          /* boot drum part, head drum next (-1: none) */
    double drum_outer_radius_m;   /* pitch radius + half the belt thickness */
    int belt_legs;                /* 1: the belt between the drums in the DEM too (with the
                                     drums; key belt_legs_in_dem, default false) */
    double belt_width_m;          /* the machine's belt width */
    double belt_face_m;           /* half its thickness: the belt face outward of the pitch line */
    double belt_legs_recess_m;    /* the leg parts' face this far behind it (key
                                     belt_legs_recess_m, default 0, at most 0.02 m) */
    double feed_height_m;         /* where the deflection is read (summary.feed_height_m;
                                     default: the casing's feed outlet height) */
    double feed_outlet_z_m;       /* the casing's feed outlet height (derived or given) */
    double fill_reference_z_m;    /* buckets crossing this height on the up leg are weighed
                                     for the filling factor (default feed height + 2.4 r) */
    double bulk_density_kg_m3;    /* of the fed material (summary.bulk_density_kg_m3; default
                                     packing_fraction 0.60 x its particle density) */
    double gravity_m_s2;          /* the machine's */
    double feed_t_h;              /* the DEM case's inserters' mass rate, in t/h */
    double capacity_t_h;          /* what full buckets (V_k, pitch, bulk density) carry at
                                     duty_speed_m_s (0 for an STL bucket: no V_k) */
    double duty_speed_m_s;        /* the start speed, else the synchronous speed less the
                                     rated slip at the case's frequency */
    /* the bucket's cavity as a box in the bucket frame (parametric shape, or the STL mesh's
     * bounds): x in [rear, reach] outward of the pitch line, |y| < half width, z in [0, h] */
    double cavity_rear_m, cavity_reach_m, cavity_half_width_m, cavity_height_m;
    double boot_half_m;           /* the casing's flat boot floor half width (bed statistics) */
    mdl_casing casing_dims;       /* the casing's dimensions (also when not built) */
    double belt_legs_depth_m;     /* the belt-leg parts' depth behind the belt face (key
                                     belt_legs_depth_m; default twice the divider's inset
                                     r - divider_x_m) */
    double discharge_x_m;         /* particles leaving beyond this x over the chute count as
                                     discharged (throughput) */
    double G_scale;               /* the DEM case's stated stiffness scaling (info for output) */
    const mdl_dem_run *run;       /* the DEM case's run/output settings */
    /* wear (section `wear:`, docs/coupled-run.md; Archard account of dem/wear.h) */
    int wear_buckets, wear_casing; /* 1: those parts get dem_part_set_wear */
    double wear_k_w, wear_hardness_Pa;
    mdl_machine_effects machine_effects; /* the machine file's `effects:` (applied by the run) */
    /* the machine as a recording's header names it: the case's name as it is, a file as its
     * absolute path (as given, after the case's directory, when that cannot be resolved) */
    char machine[4096];
    /* the case's machine_overrides in their order (the first MDL_ELEVATOR_MAX_OVERRIDES) */
    int n_machine_overrides;
    char machine_override_key[MDL_ELEVATOR_MAX_OVERRIDES][64];
    double machine_override_value[MDL_ELEVATOR_MAX_OVERRIDES];
} mdl_elevator_settings;

/* Read the coupled case at path: the DEM case it names (opened with mdl_dem_case_open), the
 * machine with overrides, the bucket, the casing (added to the DEM case's ctx as parts) and the
 * drive/coupling settings. Errors name file, line and key. The DEM ctx stays owned by the case
 * (give cpl_sim borrow_dem = 1). */
int mdl_elevator_case_open(mdl_ctx *ctx, const char *path, mdl_elevator_case **out);
void mdl_elevator_case_close(mdl_elevator_case **c);
/* Borrowed, valid until close. */
dem_ctx *mdl_elevator_case_get_dem(const mdl_elevator_case *c);
const drive_params *mdl_elevator_case_get_machine(const mdl_elevator_case *c);
const mdl_elevator_settings *mdl_elevator_case_get_settings(const mdl_elevator_case *c);

/* The drive train of case S on machine P (the case's machine, possibly changed by the caller):
 * the converter held at f_Hz from t = 0, the belt started at v0_m_s (when > 0) and the machine
 * file's `effects:` switched on. A parametric bucket is a rigid plate bolted to the belt: it
 * tilts with the belt's chord over its height (drive_params.bucket_height_m) unless the machine
 * gives its own. MDL_OK, or MDL_E_INPUT with the drive's message. */
int mdl_elevator_drive_create(mdl_ctx *ctx, const mdl_elevator_settings *S,
                              const drive_params *P, double f_Hz, double v0_m_s,
                              drive_ctx **out);

#ifdef __cplusplus
}
#endif
#endif
