/* drive/params.h: the plain parameter struct of a drive train (docs/style.md §5: a value struct the
 * user fills). Every physical value comes from a machine file (models/ reads it); this header
 * only fixes names and units. Numerical settings have defaults (drive_params_default). */
#ifndef ELEVSIM_DRIVE_PARAMS_H
#define ELEVSIM_DRIVE_PARAMS_H

#ifdef __cplusplus
extern "C" {
#endif

/* Take-up (tensioner) on the boot drum axle: a type selected by name (drive/takeup.h). A type
 * whose parameters have no field of their own below keeps them in takeup_par. */
#define DRIVE_TAKEUP_MAX_PARAMS 6

/* Linear solver inside CVODE's Newton iteration, selected by name (machine file key
 * numerics.linear_solver). One line per solver: enum tag, name, summary. There is no banded
 * direct solver: the drum and take-up states couple to whichever nodes are on the wraps,
 * outside any band, and without those entries Newton does not converge (drive/src/ctx.c). */
#define DRIVE_LINSOL_LIST(X)                                                                     \
    X(GMRES_BANDPRE, "gmres-bandpre",                                                            \
      "SPGMR, banded difference-quotient preconditioner (drum/take-up coupling left to GMRES)")  \
    X(KLU, "klu", "sparse direct (KLU), coloured difference-quotient Jacobian with the drum, "    \
                  "take-up and span-tension couplings (default)")
typedef enum {
#define DRIVE_LINSOL_ENUM(tag, name, summary) DRIVE_LS_##tag,
    DRIVE_LINSOL_LIST(DRIVE_LINSOL_ENUM)
#undef DRIVE_LINSOL_ENUM
    DRIVE_LS_COUNT
} drive_linsol;

/* Name of linear solver ls ("?" if out of range); a static string. */
const char *drive_linsol_name(drive_linsol ls);
/* One-line summary of linear solver ls ("" if out of range); a static string. */
const char *drive_linsol_summary(drive_linsol ls);
/* Look up a linear solver by name: DRIVE_OK and *out set, or DRIVE_E_INPUT (unknown name; the
 * known names are "gmres-bandpre", "klu"). */
int drive_linsol_find(const char *name, drive_linsol *out);

/* Induction motor model, selected by name (machine file key motor.model). One line per model:
 * enum tag, name, summary. */
#define DRIVE_MOTOR_MODEL_LIST(X)                                                                \
    X(QUASI_STATIC, "quasi-static",                                                              \
      "per-phase equivalent circuit at each instant; the rotor speed is the only state (default)") \
    X(DQ, "dq", "5th-order dq model (Krause) in the synchronous frame, plus the iron-loss branch: "  \
                "stator, rotor and magnetising flux linkages are states")
typedef enum {
#define DRIVE_MOTOR_MODEL_ENUM(tag, name, summary) DRIVE_MOTOR_##tag,
    DRIVE_MOTOR_MODEL_LIST(DRIVE_MOTOR_MODEL_ENUM)
#undef DRIVE_MOTOR_MODEL_ENUM
    DRIVE_MOTOR_MODEL_COUNT
} drive_motor_model;

/* Name of motor model m ("?" if out of range); a static string. */
const char *drive_motor_model_name(drive_motor_model m);
/* Look up a motor model by name: DRIVE_OK and *out set, or DRIVE_E_INPUT (unknown; the known
 * names are "quasi-static" and "dq"). */
int drive_motor_model_find(const char *name, drive_motor_model *out);

/* All inputs of a drive train, SI units, the unit in each name. Geometry: boot drum axis at
 * the origin, head drum axis at (0, 0, head_height_m); up leg at x = -r, down leg at x = +r. */
typedef struct {
    double gravity_m_s2;               /* magnitude of g, acting along -z */
    /* drums */
    double drum_radius_m;              /* pitch radius of both drums (to the belt centre line) */
    double head_height_m;              /* head drum axis height above the boot drum axis */
    double head_inertia_kg_m2;         /* head (drive) drum about its axle */
    double boot_inertia_kg_m2;         /* boot drum about its axle */
    /* belt */
    double belt_mass_kg_m;             /* mass per length */
    double belt_EA_N;                  /* axial stiffness */
    double belt_retardation_s;         /* Kelvin-Voigt retardation time c/EA */
    double belt_length_m;              /* unstretched closed-loop length on the pitch line */
    double belt_transverse_damping_N_s_m2; /* viscous damping of transverse span motion (0: none) */
    double belt_drum_friction;         /* Coulomb coefficient belt-drum (dimensionless) */
    double slip_velocity_m_s;          /* regularisation: friction = mu N tanh(v_slip / this) */
    /* buckets */
    int n_buckets;                     /* count, equally spaced along the loop */
    double bucket_mass_kg;             /* each */
    /* take-up */
    const char *takeup;                /* take-up type by name: "gravity" (constant force of a
                                          counterweight), "spring" (screw + spring), ...
                                          (drive_takeup_types); NULL = the first, gravity */
    double takeup_force_N;             /* gravity: total downward force on the axle */
    double takeup_mass_kg;             /* moving carriage (boot drum + frame) */
    double takeup_travel_min_m;        /* travel limits about nominal, positive down */
    double takeup_travel_max_m;
    double takeup_stiffness_N_m;       /* spring take-up */
    double takeup_preload_N;           /* spring take-up: force at nominal position */
    double takeup_stop_stiffness_N_m;  /* end stops beyond the travel limits */
    double takeup_par[DRIVE_TAKEUP_MAX_PARAMS]; /* parameters of the other types (their tables) */
    /* motor: per-phase equivalent circuit at the rated frequency (reactances scale with f) */
    int motor_poles;                   /* pole count (4 = 2 pole pairs) */
    double motor_Rs_ohm, motor_Rr_ohm; /* stator, rotor (referred) resistance */
    double motor_Xls_ohm, motor_Xlr_ohm, motor_Xm_ohm; /* leakage and magnetising reactances */
    double motor_Rfe_ohm;              /* iron-loss resistance, parallel to X_m, constant */
    double motor_f_rated_Hz;           /* frequency of the reactances above */
    double motor_inertia_kg_m2;        /* rotor + motor-side gear inertia */
    /* gearbox */
    double gear_ratio;                 /* motor speed / head drum speed */
    double gear_efficiency;            /* constant, forward power flow (dimensionless) */
    /* frequency converter */
    double vfd_f_min_Hz, vfd_f_max_Hz; /* allowed set-point range (0 also allowed: output off) */
    double vfd_V_rated_V;              /* line voltage at vfd_f_rated_Hz (V/f linear below) */
    double vfd_f_rated_Hz;             /* above this the voltage stays at vfd_V_rated_V */
    double vfd_boost_V;                /* line voltage added at 0 Hz (negative: an output below the
                                          V/f line, a dead-time drop; >= -0.1 V_rated) */
    /* numerics (defaults from drive_params_default) */
    int n_nodes;                       /* belt nodes on the loop */
    int n_span_points;                 /* interior transverse grid points per free span */
    double rtol;                       /* CVODE relative tolerance */
    double atol_m;                     /* absolute tolerance on positions (velocities scaled) */
    double max_step_s;                 /* CVODE maximum step (0: none) */
    drive_linsol linsol;
    drive_motor_model motor_model;     /* default quasi-static */
    /* > 0: length of each bucket's back plate along the belt [m] (the span between its bolts).
     * On a leg the bucket then tilts with the chord of the span over that length, and its
     * moment enters the span as a couple of forces at the plate's ends: continuous in the
     * bucket's position (the slope of the piecewise-linear span at one point jumps at every
     * grid point, and so did the bucket's tilt: docs/analyses.md, Discharge). 0 (default): the
     * span slope at the attachment point and a couple over one grid spacing. */
    double bucket_height_m;
    /* A bucket's face across the belt, width x height [m^2] (the air drag's default area);
     * 0 (default): not known. */
    double bucket_frontal_area_m2;
    /* The drums under the spans: a span grid point next to a drum that would go inside the
     * drum's pitch circle (the belt would wrap the drum there) is pushed out by this penalty
     * stiffness [N/m], a conservative contact counted in the elastic energy. 0: off (the span
     * passes through the drum). Default 1e5. */
    double span_drum_stiffness_N_m;
    /* Height above the boot drum axis where the up leg's deflection is read (the output
     * deflection_feed_m: a probe at the feed inlet); NaN (default): half the centres. */
    double deflection_probe_z_m;
} drive_params;

/* Fill p with NaN for every physical value (so a forgotten one is caught by drive_ctx_create)
 * and with the numerical defaults: 200 nodes, 24 span points, rtol 1e-5, atol 1e-7 m, slip
 * regularisation 0.01 m/s, end-stop stiffness 1e6 N/m, linear solver "klu".
 * Machine values belong in machine files (models/data/ *.yaml), never here. */
void drive_params_default(drive_params *p);

#ifdef __cplusplus
}
#endif
#endif
