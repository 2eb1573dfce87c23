/* drive_impl.h: private layout of drive_ctx, shared by the drive/ sources only. */
#ifndef ELEVSIM_DRIVE_IMPL_H
#define ELEVSIM_DRIVE_IMPL_H

#include <drive/drive.h>

#include <math.h>
#include <stdarg.h>

#ifndef M_PI /* not in strict C11 <math.h> */
#define M_PI 3.14159265358979323846
#endif

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

_Static_assert(sizeof(sunrealtype) == sizeof(double), "SUNDIALS must be built in double");

#define DRIVE_MAX_EFFECTS 16
/* The scalar states, in this order at off_s. */
enum { S_WM, S_WB, S_U, S_UD, S_X, N_SCALARS };
/* Energy flows, integrated as states after the scalars (drive_energy). */
enum { Q_ELEC, Q_EXT, Q_MOTOR, Q_GEAR, Q_DAMP, Q_SLIP, Q_EFF, Q_STOP, NQ };

/* Path on the fixed reference geometry (take-up at nominal): arc length p in [0, L) from the
 * head-drum top in the running direction: head wrap (first half), down leg, boot wrap, up leg,
 * head wrap (second half). */
typedef struct {
    double r, H, L;      /* radius, leg length, loop length 2H + 2 pi r */
    double a1, a2, a3, a4; /* ends of: head half-wrap, down leg, boot wrap, up leg */
} drive_path;

typedef struct {
    double x, z;         /* position (reference geometry) */
    double tx, tz;       /* unit tangent, running direction */
    double nx, nz;       /* outward normal (from the drum centre) on wraps, +x on legs */
    int region;          /* 0 head wrap, 1 down leg, 2 boot wrap, 3 up leg */
    double dzds, dzdu;   /* partial derivatives of z (drive_path_eval_u) */
} drive_path_pt;

struct drive_ctx {
    drive_params p;
    const drive_takeup_type *takeup; /* p.takeup's type (drive/takeup.h) */
    drive_err_handler err_fn;
    void *err_user;
    char errmsg[1024];
    char cvmsg[512];      /* last CVODE message, for our own */
    /* derived */
    drive_path path;
    int N, M;             /* belt nodes, transverse points per span */
    int n_state;
    int off_w, off_s;     /* offsets: transverse block, scalars */
    int off_m, n_m;       /* offset and count of the motor's electrical states (dq model) */
    int off_q;            /* offset of the energy flows (NQ integrals, after the motor) */
    double l_ref, l0;     /* node spacing on the reference path, unstretched element length */
    double *m_node;       /* lumped node mass */
    int *bucket_j;        /* bucket k sits between node bucket_j[k] and the next */
    double *bucket_a;     /* ... at fraction bucket_a[k] */
    double (*bucket_F)[3], (*bucket_M)[3];
    double rho_t;         /* transverse mass per length (belt + smeared buckets) */
    /* schedule */
    double *sch_t, *sch_f;
    size_t sch_n;
    double head_load_N_m;
    double drum_load_N_m[2]; /* drive_set_drum_loads: [0] head drum, [1] boot drum; > 0 brakes */
    double span_along_N[2];  /* drive_set_span_loads: along each leg (0 up, 1 down); > 0 brakes */
    double *span_normal_N;   /* ... and +x at the 2 M interior grid points (allocated at init) */
    double v_init;
    long max_steps;
    /* effects */
    int eff_on[DRIVE_MAX_EFFECTS];
    double eff_par[DRIVE_MAX_EFFECTS][DRIVE_EFFECT_MAX_PARAMS];
    int n_eff_types;
    /* scratch (allocated at init; the rhs allocates nothing) */
    double *T_el, *T_tot, *Phi, *dPhi, *fx, *fz, *fq;
    /* by-products of the last rhs evaluation, read by the sparse Jacobian (jac.c): per-node
     * shares of the aggregates through which the scalar rows see the belt */
    double *c_head, *c_boot, *c_fu; /* friction torque on head/boot of node i; take-up force of
                                       element i + gravity share of node i */
    int tk_e[4][2];       /* T1..T4: the two elements tension_at interpolates between ... */
    double tk_w[4][2];    /* ... and their weights */
    double Tsp[2][2];     /* span end tensions [leg][bottom, top] */
    double vbar;          /* mean belt speed */
    double dwm_dB;        /* d(motor acceleration)/d(belt torque on the head drum) */
    /* sparse direct solver (jac.c) */
    struct drive_jac *jac;
    /* integrator */
    SUNContext sun;
    void *cv;
    N_Vector y, atol;
    SUNMatrix A;
    SUNLinearSolver LS;
    /* own band preconditioner */
    int bw;
    SUNMatrix J, P;
    SUNLinearSolver pc_ls;
    N_Vector pc_tmp;
    double *pc_inc;
    double t;
    int initialised;
    double E0;            /* stored energy at init */
    long n_rhs;
    long n_jac;           /* Jacobian evaluations (klu) */
};

/* Store a message, call the handler, return code. */
int drive_fail(drive_ctx *ctx, int code, const char *func, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
#define DRIVE_FAIL(ctx, code, ...) drive_fail((ctx), (code), __func__, __VA_ARGS__)

/* model.c */
void drive_path_setup(drive_path *pa, double r, double H);
void drive_path_eval(const drive_path *pa, double p, drive_path_pt *o);
/* The actual path with take-up travel u: the belt's extra length 2u is fed in at the boot wrap
 * through Phi, so the point at reference arc length s sits at real arc length s + 2u Phi(s) on a
 * loop whose boot drum is lowered by u. Gives position, tangent and dz/ds, dz/du. */
void drive_path_eval_u(const drive_path *pa, double s, double u, drive_path_pt *o);
/* Phi: smooth step (0 -> 1 per lap) where the take-up's extra belt length enters. */
void drive_phi_eval(const drive_path *pa, double s, double *Phi, double *dPhi);
/* The reference arc length s that the map s + 2u Phi(s) of drive_path_eval_u takes to the real
 * arc length q (q in [0, L + 2u]: one lap from s = 0); 0, or 1 if the map is not monotone at
 * this u (1 + 2u Phi' <= 0 somewhere: the boot window would fold the belt back on itself). */
int drive_path_material_at(const drive_path *pa, double q, double u, double *s);
/* The largest slope Phi' of the step (the smootherstep's peak, 1.875 / window). */
double drive_phi_slope_max(const drive_path *pa);
/* Contact of span grid point jj (0-based, z = (jj + 1) h) of leg (0 up, 1 down) at deflection w
 * with the drum beside it (take-up travel u): the penalty's force on w (+x) and on the take-up
 * (+ down), its energy and d(force on w)/dw; all 0 out of contact. Returns 1 in contact. */
int drive_span_drum_contact(const drive_ctx *ctx, int leg, int jj, double w, double u,
                            double *f_w, double *f_u, double *energy, double *dfw_dw);
/* Which free span the reference arc length s lies on: 0 up leg, 1 down leg, -1 a wrap. */
/* DRIVE_OK, or DRIVE_E_INPUT naming the first effect that is on and cannot act (its check). */
int drive_effects_check(drive_ctx *ctx);
int drive_node_leg(const drive_path *pa, double s);
/* The free span the point at reference arc length s lies on with take-up travel u (the real
 * path, drive_path_eval_u): 0 up leg, 1 down leg (its height in *z), -1 a wrap. Used for the
 * leading end of a bucket's back plate, one plate length on from an attachment on a wrap. */
int drive_path_leg_at(const drive_path *pa, double s, double u, double *z);
double drive_frequency_at(const drive_ctx *ctx, double t);
/* The right-hand side; q (may be NULL) receives the energy flows (NQ powers, W) and out (may be
 * NULL) the outputs. Returns 0, or >0 for a recoverable failure (non-finite value). */
int drive_model_eval(drive_ctx *ctx, double t, const double *y, double *ydot, double *q,
                     drive_outputs *out);
/* Stored energy (kinetic, potential, elastic) of state y. */
void drive_model_energy(const drive_ctx *ctx, const double *y, double *kin, double *pot,
                        double *el);
/* Sparse Jacobian for KLU (jac.c): create the workspace at init, the CVODE Jacobian callback,
 * free. */
int drive_jac_create(drive_ctx *ctx);
int drive_jac_linsys(double t, N_Vector y, N_Vector fy, SUNMatrix A, sunbooleantype jok,
                     sunbooleantype *jcur, double gamma, void *user, N_Vector t1, N_Vector t2,
                     N_Vector t3);
void drive_jac_free(drive_ctx *ctx);
/* Drop the last Jacobian: the next linear-system call evaluates it (after a state restore). */
void drive_jac_forget(drive_ctx *ctx);
/* Entries of the sparse Jacobian's pattern and its allocation (0, 0 without the workspace). */
void drive_jac_size(const drive_ctx *ctx, long *nnz, long *cap);
/* Give a serial N_Vector compiled kernels (nvec_fast.c); clones inherit them. */
void drive_nvec_fast(N_Vector v);
/* p reduced to [0, L). fmod is exact but slow (a tenth of the rhs); the floor form rounds like
 * s itself, and callers that already hold a reduced p skip it. */
static inline double drive_path_reduce(const drive_path *pa, double p)
{
    if (p >= 0 && p < pa->L) return p;
    p -= pa->L * floor(p / pa->L);
    if (p >= pa->L) p -= pa->L;
    if (p < 0) p += pa->L;
    return p;
}

/* path.c: share of a node's length l (centred at p) on the head (which 0) or boot (1) wrap. */
double drive_wrap_share(const drive_path *pa, double p, double l, int which);
/* span.c: deflection w, rate w_t, slope w_z and w_tz (wtz may be NULL) of a leg's span at z
 * (yw: the leg's (w, w_t) pairs); a transverse force f at z onto the grid fq[0..M-1]. */
void drive_span_at(const double *yw, int M, double h, double z, double *w, double *wt,
                   double *wz, double *wtz);
void drive_span_spread(double *fq, int M, double h, double z, double f);
/* bucket.c: the bucket loads of ctx onto the node accumulators fx (along the belt), fz (wrap
 * normal) and the span grid fq, for state y (X its reference shift, u the take-up travel). */
void drive_bucket_loads_spread(const drive_ctx *ctx, const double *y, double X, double u,
                               double *fx, double *fz, double *fq);

/* Index of node i's (s, v) pair in the state: folded order keeps loop neighbours close. */
static inline int drive_slot(int N, int i) { return i <= (N - 1) / 2 ? 2 * i : 2 * (N - 1 - i) + 1; }
/* The node in slot k (inverse of drive_slot). */
static inline int drive_slot_node(int N, int k) { return k & 1 ? N - 1 - (k - 1) / 2 : k / 2; }
/* Node i's belt coordinate and velocity in state y. */
#define SV(y, N, i) ((y)[2 * drive_slot((N), (i))])
#define VV(y, N, i) ((y)[2 * drive_slot((N), (i)) + 1])

/* takeup/registry.c: p's take-up type, its parameters checked (reason in err on failure). */
int drive_takeup_resolve(const drive_params *p, const drive_takeup_type **out, char *err,
                         size_t errlen);

#endif
