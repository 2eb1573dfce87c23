/* drive/ctx.h: the drive-train object (docs/style.md §1): create -> set -> init -> advance_to -> get
 * -> free. One drive_ctx is one machine in one run; it owns its CVODE memory, its effects and
 * its last error. Not thread-safe: one thread per context (contexts are independent). */
#ifndef ELEVSIM_DRIVE_CTX_H
#define ELEVSIM_DRIVE_CTX_H

#include <stddef.h>
#include <drive/params.h>
#include <drive/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct drive_ctx drive_ctx;

/* Outputs at the current time (drive_get_outputs). Sensor effects act on the *_meas fields only. */
typedef struct {
    double time_s;
    double vfd_frequency_Hz, vfd_voltage_V;    /* converter output (line voltage) */
    double power_W;                            /* electric input, three phases */
    double current_A;                          /* RMS line current */
    double power_factor;                       /* cos(phi), dimensionless */
    double motor_torque_N_m;                   /* air-gap torque */
    double motor_speed_rad_s;
    double motor_slip;                         /* dimensionless */
    double head_shaft_torque_N_m;              /* torque the gearbox delivers to the head drum */
    double head_speed_rad_s, boot_speed_rad_s;
    double belt_speed_m_s;                     /* mean along-belt speed of the loop */
    double tension_tight_N, tension_slack_N;   /* at the head drum tangent points (up, down leg) */
    double takeup_force_N;                     /* force the belt exerts on the boot axle */
    double takeup_travel_m;                    /* from nominal, positive down */
    double deflection_feed_m;                  /* up-leg x deflection at the feed height */
    double deflection_max_m;                   /* max |x deflection| over the up leg (signed) */
    double head_slip_m_s;                      /* mean belt-minus-drum speed on the head wrap */
    double slip_margin;                        /* 1 - ln(T1/T2)/(mu*theta): 0 = about to slip */
    /* measured values as a sensor would report them (sensor effect; equal when off) */
    double power_meas_W, current_meas_A, drum_speed_meas_rpm;
} drive_outputs;

/* Energy account since drive_ctx_init, all in J (drive_get_energy). */
typedef struct {
    double electric_J;        /* electric input */
    double external_J;        /* work of the bucket loads on the belt */
    double kinetic_J, potential_J, elastic_J; /* stored now; elastic_J includes the dq motor's magnetic energy */
    double stored_initial_J;  /* kinetic+potential+elastic at init */
    double motor_loss_J;      /* stator + rotor copper, iron */
    double gear_loss_J;
    double belt_damping_J;    /* Kelvin-Voigt and transverse damping */
    double slip_J;            /* belt-drum friction */
    double effects_J;         /* all switched-on effects */
    double stop_J;            /* take-up end-stop damping */
} drive_energy;

/* Create a drive train from p (copied). Checks each value (finite, in range) and returns
 * DRIVE_E_INPUT naming the field and value; *out is then still set, so that drive_ctx_errmsg can
 * be read: free it with drive_ctx_free on success and failure alike (on DRIVE_E_NOMEM *out may
 * be NULL). *out owns all it allocates. DRIVE_OK, DRIVE_E_INPUT, DRIVE_E_NOMEM. */
int drive_ctx_create(const drive_params *p, drive_ctx **out);
/* Free the context and everything it owns (NULL-safe); sets *ctx = NULL. */
void drive_ctx_free(drive_ctx **ctx);
/* Handler called on every failure (code, function, message); NULL: store only. */
int drive_ctx_set_err_handler(drive_ctx *ctx, drive_err_handler fn, void *user);
/* The message of the last failure ("" if none); owned by ctx, valid until the next failure. */
const char *drive_ctx_errmsg(const drive_ctx *ctx);

/* Converter frequency schedule: piecewise linear through (t_s[i], f_Hz[i]), t non-decreasing;
 * two points at one time make a step. Before t_s[0] and after the last point f is held. Copied.
 * Frequencies must be 0 (off) or within [vfd_f_min_Hz, vfd_f_max_Hz]. May be called at any time;
 * a change applies from the next advance. DRIVE_OK or DRIVE_E_INPUT. */
int drive_set_schedule(drive_ctx *ctx, size_t n, const double *t_s, const double *f_Hz);
/* A constant resisting torque on the head shaft (N m, >= 0 brakes), e.g. an analytic material
 * load; held until changed. */
int drive_set_head_load(drive_ctx *ctx, double torque_N_m);
/* Resisting torques on the head and the boot drum about their axes (N m, > 0 brakes), from a
 * load found outside the drive, e.g. the particles a DEM finds on the drums' surfaces (which
 * stand for the belt wrapped on them); held until changed. The head one acts with the head
 * load on the head shaft, the boot one on the boot drum's rotation (which the belt's wrap
 * friction couples to the belt); their work is counted in drive_energy.external_J, as the
 * bucket loads'. May be called at any time. DRIVE_OK or DRIVE_E_INPUT (not finite). */
int drive_set_drum_loads(drive_ctx *ctx, double head_N_m, double boot_N_m);
/* Loads on the belt's free spans from outside the drive, e.g. the particles a DEM finds on the
 * belt between the drums; held until changed. along_N[leg] (leg 0 up, 1 down): the force along
 * the belt, > 0 brakes (against the running direction), spread evenly over the nodes on that
 * leg. normal_N (NULL: none): 2 * n_span_points transverse forces (+x, N) at the interior grid
 * points 1..M of the up leg, then of the down leg (drive_get_span_state). Their work is
 * counted in drive_energy.external_J. DRIVE_E_INPUT before init or on a non-finite value. */
int drive_set_span_loads(drive_ctx *ctx, const double along_N[2], const double *normal_N);
/* The free span of leg (0 up, 1 down) at its M + 2 grid points g = 0 .. M + 1 (g = 0 at the
 * boot tangent point z = 0, g = M + 1 at the head, both fixed): height z_m, transverse
 * deflection w_m (+x) and its rate wd_m_s; *v_along_m_s the mean speed of the belt nodes on that
 * leg. Read from the state (no model evaluation). Any pointer may be NULL. DRIVE_E_INPUT. */
int drive_get_span_state(const drive_ctx *ctx, int leg, double *z_m, double *w_m,
                         double *wd_m_s, double *v_along_m_s);
/* The drums' angular velocities (rad/s, head = motor speed / gear ratio) and the take-up travel
 * (m, positive down) of the present state, read from the state vector (no model evaluation:
 * cheap enough for every DEM step). Any pointer may be NULL. DRIVE_OK, DRIVE_E_INPUT before
 * init. */
int drive_get_drum_state(const drive_ctx *ctx, double *w_head_rad_s, double *w_boot_rad_s,
                         double *takeup_m);
/* Start with the belt running at speed v_m_s and the motor at the matching speed (no start-up
 * transient); call before drive_ctx_init. Default 0 (at rest). */
int drive_set_initial_speed(drive_ctx *ctx, double v_m_s);

/* Build the initial state (belt at rest on its path, uniform pre-strain, take-up at the travel
 * matching the take-up force) and the integrator. After init only loads, schedule, effects'
 * parameters and the head load may change. DRIVE_OK, DRIVE_E_INPUT, DRIVE_E_NOMEM. */
int drive_ctx_init(drive_ctx *ctx);

/* Load on bucket k (0-based) for the next interval, world frame: force F_N (x, y, z) at the
 * bucket's attachment point and moment M_N_m about it. The x-z components act on the belt (y
 * goes into the drum bearings and is ignored); held constant until changed. */
int drive_set_bucket_load(drive_ctx *ctx, int k, const double F_N[3], const double M_N_m[3]);
/* Integrate to t_s (> current time; the stop time is set before every CVODE call). On an
 * integrator failure returns DRIVE_E_NOCONV with a message naming time, state summary and the
 * CVODE flag; the state stays at the last good time. */
int drive_advance_to(drive_ctx *ctx, double t_s);
/* Limit on CVODE internal steps per drive_advance_to call (default 200000); exceeding it is an
 * integrator failure (CV_TOO_MUCH_WORK). */
int drive_set_max_steps(drive_ctx *ctx, long n);
/* Current time of the state. */
double drive_get_time(const drive_ctx *ctx);

/* Pose and velocity of bucket k: attachment point on the pitch line pos_m (x, y=0, z), tangent
 * angle_rad of the belt direction from +x towards +z, velocity vel_m_s, angular velocity
 * omega_rad_s about +y. Any out pointer may be NULL. */
int drive_get_bucket_pose(const drive_ctx *ctx, int k, double pos_m[3], double *angle_rad,
                          double vel_m_s[3], double *omega_rad_s);
/* Number of buckets. */
int drive_get_n_buckets(const drive_ctx *ctx);
/* All scalar outputs at the current time. */
int drive_get_outputs(drive_ctx *ctx, drive_outputs *out);
/* Belt tension along the loop: for each node i < n (n = n_nodes), the path position s_m[i] from
 * the head-drum top in the running direction and the tension T_N[i] of the element that starts
 * there. Either array may be NULL. Returns the node count through n_out. */
int drive_get_tension(const drive_ctx *ctx, double *s_m, double *T_N, int *n_out);
/* Transverse deflection (x) of the up (leg 0) or down (leg 1) span at height z_m. */
int drive_get_deflection(const drive_ctx *ctx, int leg, double z_m, double *w_m);
/* Along-belt displacement (m) and velocity (m/s) of belt node i (for verification). */
int drive_get_node(const drive_ctx *ctx, int i, double *s_m, double *v_m_s);
/* Energy account since init. */
int drive_get_energy(drive_ctx *ctx, drive_energy *out);
/* Integrator counters: steps, rhs evaluations, failures. */
int drive_get_stats(const drive_ctx *ctx, long *steps, long *rhs_evals, long *fails);
/* Integrator counters since init (drive_get_solver_stats): what a benchmark or a tuning run
 * needs to see where the time goes. */
typedef struct {
    long steps;            /* CVODE internal steps */
    long rhs_evals;        /* right-hand-side evaluations, all callers (Jacobian, quadratures) */
    long newton_iters;     /* nonlinear (Newton) iterations */
    long newton_fails;     /* nonlinear convergence failures */
    long error_test_fails; /* local error test failures */
    long linear_iters;     /* Krylov iterations (0 for direct solvers) */
    long jac_evals;        /* Jacobian (direct) or preconditioner (Krylov) evaluations */
    long lin_setups;       /* linear solver setups (factorisations) */
    int last_order;        /* BDF order of the last step */
    double last_step_s;    /* size of the last step */
    long jac_nnz;          /* klu: entries of the sparse Jacobian's fixed pattern (else 0) */
    long jac_capacity;     /* klu: entries allocated for it (the count is computed exactly) */
} drive_solver_stats;
/* Fill *out with the integrator counters. DRIVE_OK, or DRIVE_E_INPUT before drive_ctx_init. */
int drive_get_solver_stats(const drive_ctx *ctx, drive_solver_stats *out);
/* The parameters in use (after create). */
const drive_params *drive_get_params(const drive_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
