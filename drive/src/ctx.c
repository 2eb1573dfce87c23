/* drive_ctx: lifecycle, setters, getters and the CVODE integration (BDF, Newton; linear solver
 * sparse direct KLU with the coloured Jacobian of jac.c, or SPGMR with a banded
 * difference-quotient preconditioner).
 *
 * Why no banded direct solver: the belt nodes are ordered so that loop neighbours are close in
 * the state (bandwidth 5), but the drum speeds couple, through the stiff regularised friction,
 * to whichever nodes are on the wraps at the moment - rows and columns far outside any band. A
 * banded direct solve drops those couplings, and Newton then does not converge in practice (the
 * stuck belt and its drum move as one, and the dropped entries are what says so): 0.2 s of
 * start-up does not finish in 60 s. GMRES on the band-preconditioned
 * system recovers them in a few iterations (the preconditioned operator is the identity plus a
 * low-rank part from the few drum/take-up states); KLU holds them in its pattern. */
#include "drive_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_sparse.h>

/* CVodeGetReturnFlagName returns a malloc'ed string (SUNDIALS 6): copy it and free it. */
static const char *flag_name(int fl, char *buf, size_t len)
{
    char *nm = CVodeGetReturnFlagName(fl);
    snprintf(buf, len, "%s", nm ? nm : "?");
    free(nm);
    return buf;
}

void drive_params_default(drive_params *p)
{
    double nan = __builtin_nan("");
    double *d[] = {&p->gravity_m_s2, &p->drum_radius_m, &p->head_height_m, &p->head_inertia_kg_m2,
                   &p->boot_inertia_kg_m2, &p->belt_mass_kg_m, &p->belt_EA_N,
                   &p->belt_retardation_s, &p->belt_length_m, &p->belt_drum_friction,
                   &p->bucket_mass_kg, &p->takeup_force_N, &p->takeup_mass_kg,
                   &p->takeup_travel_min_m, &p->takeup_travel_max_m, &p->takeup_stiffness_N_m,
                   &p->takeup_preload_N, &p->motor_Rs_ohm, &p->motor_Rr_ohm, &p->motor_Xls_ohm,
                   &p->motor_Xlr_ohm, &p->motor_Xm_ohm, &p->motor_Rfe_ohm, &p->motor_f_rated_Hz,
                   &p->motor_inertia_kg_m2, &p->gear_ratio, &p->gear_efficiency, &p->vfd_f_min_Hz,
                   &p->vfd_f_max_Hz, &p->vfd_V_rated_V, &p->vfd_f_rated_Hz};
    for (size_t i = 0; i < sizeof d / sizeof d[0]; i++) *d[i] = nan;
    p->n_buckets = -1;
    p->motor_poles = -1;
    p->takeup = NULL;
    for (int k = 0; k < DRIVE_TAKEUP_MAX_PARAMS; k++) p->takeup_par[k] = 0.0;
    p->vfd_boost_V = 0;
    p->belt_transverse_damping_N_s_m2 = 0;
    p->slip_velocity_m_s = 1e-2; /* creep below 1e-4 m/s at the empty elevator's traction */
    p->takeup_stop_stiffness_N_m = 1e6;
    p->n_nodes = 200;
    p->n_span_points = 24;
    p->rtol = 1e-5;
    p->atol_m = 1e-7;
    p->max_step_s = 0;
    p->linsol = DRIVE_LS_KLU;
    p->motor_model = DRIVE_MOTOR_QUASI_STATIC;
    p->bucket_height_m = 0;
    p->bucket_frontal_area_m2 = 0;
    p->span_drum_stiffness_N_m = 1e5;
    p->deflection_probe_z_m = __builtin_nan("");
}

/* Range check of one parameter: finite and in [lo, hi]. */
#define CHK(field, lo, hi)                                                                      \
    do {                                                                                        \
        double v_ = (double)p->field;                                                           \
        if (!(v_ >= (lo) && v_ <= (hi)))                                                        \
            return drive_fail(tmp, DRIVE_E_INPUT, "drive_ctx_create",                           \
                              "parameter " #field " = %g: must be in [%g, %g]", v_, (double)(lo), \
                              (double)(hi));                                                    \
    } while (0)

static int check_params(drive_ctx *tmp, const drive_params *p)
{
    CHK(gravity_m_s2, 0, 100);
    CHK(drum_radius_m, 1e-3, 10);
    CHK(head_height_m, 0.05, 1000);
    CHK(head_inertia_kg_m2, 1e-9, 1e6);
    CHK(boot_inertia_kg_m2, 1e-9, 1e6);
    CHK(belt_mass_kg_m, 1e-6, 1e3);
    CHK(belt_EA_N, 1, 1e12);
    CHK(belt_retardation_s, 0, 10);
    CHK(belt_length_m, 0.5 * (2 * p->head_height_m + 2 * M_PI * p->drum_radius_m),
        2 * (2 * p->head_height_m + 2 * M_PI * p->drum_radius_m));
    CHK(belt_transverse_damping_N_s_m2, 0, 1e6);
    CHK(belt_drum_friction, 0, 5);
    CHK(slip_velocity_m_s, 1e-7, 1);
    CHK(n_buckets, 0, 10000);
    CHK(bucket_mass_kg, 0, 1e4);
    CHK(takeup_mass_kg, 1e-6, 1e6);
    CHK(takeup_travel_min_m, -100, 0);
    CHK(takeup_travel_max_m, 0, 100);
    CHK(takeup_stop_stiffness_N_m, 1, 1e12);
    CHK(bucket_frontal_area_m2, 0, 100);
    char why[256];
    if (drive_takeup_resolve(p, &tmp->takeup, why, sizeof why))
        return drive_fail(tmp, DRIVE_E_INPUT, "drive_ctx_create", "%s", why);
    CHK(motor_poles, 2, 64);
    if (p->motor_poles % 2)
        return drive_fail(tmp, DRIVE_E_INPUT, "drive_ctx_create",
                          "parameter motor_poles = %d: must be even (poles come in pairs)",
                          p->motor_poles);
    CHK(motor_Rs_ohm, 0, 1e6);
    CHK(motor_Rr_ohm, 1e-6, 1e6);
    CHK(motor_Xls_ohm, 0, 1e6);
    CHK(motor_Xlr_ohm, 0, 1e6);
    CHK(motor_Xm_ohm, 1e-6, 1e9);
    CHK(motor_Rfe_ohm, 1e-6, 1e12);
    CHK(motor_f_rated_Hz, 1, 1e4);
    CHK(motor_inertia_kg_m2, 1e-9, 1e6);
    CHK(gear_ratio, 1e-3, 1e5);
    CHK(gear_efficiency, 0.01, 1);
    CHK(vfd_f_min_Hz, 0, 1e4);
    CHK(vfd_f_max_Hz, p->vfd_f_min_Hz, 1e4);
    CHK(vfd_V_rated_V, 0, 1e5);
    if (!isnan(p->deflection_probe_z_m)) CHK(deflection_probe_z_m, 0, p->head_height_m);
    CHK(vfd_f_rated_Hz, 1, 1e4);
    CHK(vfd_boost_V, -0.1 * p->vfd_V_rated_V, p->vfd_V_rated_V);
    CHK(n_nodes, 8, 100000);
    CHK(n_span_points, 2, 10000);
    CHK(rtol, 1e-14, 1e-1);
    CHK(atol_m, 1e-16, 1);
    CHK(max_step_s, 0, 1e6);
    CHK(linsol, 0, DRIVE_LS_COUNT - 1);
    CHK(motor_model, 0, DRIVE_MOTOR_MODEL_COUNT - 1);
    CHK(bucket_height_m, 0, p->head_height_m);
    CHK(span_drum_stiffness_N_m, 0, 1e9);
    if (p->motor_model == DRIVE_MOTOR_DQ && !(p->motor_Xls_ohm > 0 && p->motor_Xlr_ohm > 0))
        return drive_fail(tmp, DRIVE_E_INPUT, "drive_ctx_create",
                          "motor model dq needs motor_Xls_ohm > 0 and motor_Xlr_ohm > 0 (got %g, %g)",
                          p->motor_Xls_ohm, p->motor_Xlr_ohm);
    if (p->n_buckets > p->n_nodes)
        return drive_fail(tmp, DRIVE_E_INPUT, "drive_ctx_create",
                          "n_buckets = %d > n_nodes = %d: each bucket needs a node", p->n_buckets,
                          p->n_nodes);
    return DRIVE_OK;
}

int drive_ctx_create(const drive_params *p, drive_ctx **out)
{
    *out = NULL;
    drive_ctx *c = calloc(1, sizeof *c);
    if (!c) return DRIVE_E_NOMEM;
    c->p = *p;
    int rc = check_params(c, p);
    if (rc) {
        /* hand the context back anyway so that the caller can read the message, then free it */
        *out = c;
        return rc;
    }
    c->max_steps = 200000;
    c->n_eff_types = 0;
    const drive_effect_type *const *ty = drive_effect_types();
    for (int e = 0; ty[e] && e < DRIVE_MAX_EFFECTS; e++) {
        c->n_eff_types++;
        for (int k = 0; k < ty[e]->n_params; k++) c->eff_par[e][k] = ty[e]->params[k].def;
    }
    drive_path_setup(&c->path, p->drum_radius_m, p->head_height_m);
    c->N = p->n_nodes;
    c->M = p->n_span_points;
    c->l_ref = c->path.L / c->N;
    c->l0 = p->belt_length_m / c->N;
    int nb = p->n_buckets > 0 ? p->n_buckets : 1;
    c->m_node = calloc((size_t)c->N, sizeof(double));
    c->bucket_j = calloc((size_t)nb, sizeof(int));
    c->bucket_a = calloc((size_t)nb, sizeof(double));
    c->bucket_F = calloc((size_t)nb, sizeof *c->bucket_F);
    c->bucket_M = calloc((size_t)nb, sizeof *c->bucket_M);
    size_t N = (size_t)c->N;
    c->T_el = calloc(N, sizeof(double));
    c->T_tot = calloc(N, sizeof(double));
    c->Phi = calloc(N, sizeof(double));
    c->dPhi = calloc(N, sizeof(double));
    c->fx = calloc(N, sizeof(double));
    c->fz = calloc(N, sizeof(double));
    c->fq = calloc(2 * (size_t)c->M, sizeof(double));
    c->span_normal_N = calloc(2 * (size_t)c->M, sizeof(double));
    c->c_head = calloc(N, sizeof(double));
    c->c_boot = calloc(N, sizeof(double));
    c->c_fu = calloc(N, sizeof(double));
    if (!c->c_head || !c->c_boot || !c->c_fu || !c->m_node || !c->bucket_j || !c->bucket_a || !c->bucket_F || !c->bucket_M || !c->T_el ||
        !c->T_tot || !c->Phi || !c->dPhi || !c->fx || !c->fz || !c->fq) {
        drive_ctx_free(&c);
        return DRIVE_E_NOMEM;
    }
    /* lumped masses: belt share l0 rho' per node; bucket k at material position k N / n_b
     * (in node units), its mass split linearly between the two nodes around it */
    for (int i = 0; i < c->N; i++) c->m_node[i] = p->belt_mass_kg_m * c->l0;
    for (int k = 0; k < p->n_buckets; k++) {
        double xi = (double)k * c->N / p->n_buckets;
        int j = (int)floor(xi);
        double a = xi - j;
        c->bucket_j[k] = j;
        c->bucket_a[k] = a;
        c->m_node[j] += (1 - a) * p->bucket_mass_kg;
        c->m_node[(j + 1) % c->N] += a * p->bucket_mass_kg;
    }
    c->rho_t = p->belt_mass_kg_m + p->n_buckets * p->bucket_mass_kg / p->belt_length_m;
    c->off_w = 2 * c->N;
    c->off_s = c->off_w + 4 * c->M;
    c->off_m = c->off_s + N_SCALARS;
    c->n_m = p->motor_model == DRIVE_MOTOR_DQ ? DRIVE_MOTOR_DQ_STATES : 0;
    c->off_q = c->off_m + c->n_m;
    c->n_state = c->off_q + NQ;
    *out = c;
    return DRIVE_OK;
}

void drive_ctx_free(drive_ctx **ctx)
{
    if (!ctx || !*ctx) return;
    drive_ctx *c = *ctx;
    if (c->cv) CVodeFree(&c->cv);
    if (c->LS) SUNLinSolFree(c->LS);
    if (c->pc_ls) SUNLinSolFree(c->pc_ls);
    if (c->J) SUNMatDestroy(c->J);
    if (c->P) SUNMatDestroy(c->P);
    if (c->pc_tmp) N_VDestroy(c->pc_tmp);
    free(c->pc_inc);
    if (c->A) SUNMatDestroy(c->A);
    if (c->y) N_VDestroy(c->y);
    if (c->atol) N_VDestroy(c->atol);
    if (c->sun) SUNContext_Free(&c->sun);
    free(c->m_node);
    free(c->bucket_j);
    free(c->bucket_a);
    free(c->bucket_F);
    free(c->bucket_M);
    free(c->T_el);
    free(c->T_tot);
    free(c->Phi);
    free(c->dPhi);
    free(c->fx);
    free(c->fz);
    free(c->fq);
    free(c->span_normal_N);
    free(c->c_head);
    free(c->c_boot);
    free(c->c_fu);
    drive_jac_free(c);
    free(c->sch_t);
    free(c->sch_f);
    free(c);
    *ctx = NULL;
}


const drive_params *drive_get_params(const drive_ctx *ctx) { return &ctx->p; }

int drive_set_schedule(drive_ctx *ctx, size_t n, const double *t_s, const double *f_Hz)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(t_s[i]) || (i > 0 && t_s[i] < t_s[i - 1]))
            return DRIVE_FAIL(ctx, DRIVE_E_INPUT,
                              "schedule point %zu: time_s = %g must be finite and >= the previous",
                              i, t_s[i]);
        if (!(f_Hz[i] == 0 || (f_Hz[i] >= ctx->p.vfd_f_min_Hz && f_Hz[i] <= ctx->p.vfd_f_max_Hz)))
            return DRIVE_FAIL(ctx, DRIVE_E_INPUT,
                              "schedule point %zu: frequency_Hz = %g outside the converter range "
                              "[%g, %g] (0 = off)",
                              i, f_Hz[i], ctx->p.vfd_f_min_Hz, ctx->p.vfd_f_max_Hz);
    }
    double *t = malloc((n ? n : 1) * sizeof *t), *f = malloc((n ? n : 1) * sizeof *f);
    if (!t || !f) {
        free(t);
        free(f);
        return DRIVE_FAIL(ctx, DRIVE_E_NOMEM, "schedule of %zu points", n);
    }
    if (n) {
        memcpy(t, t_s, n * sizeof *t);
        memcpy(f, f_Hz, n * sizeof *f);
    }
    free(ctx->sch_t);
    free(ctx->sch_f);
    ctx->sch_t = t;
    ctx->sch_f = f;
    ctx->sch_n = n;
    return DRIVE_OK;
}

int drive_set_head_load(drive_ctx *ctx, double torque_N_m)
{
    if (!isfinite(torque_N_m))
        return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "head load torque_N_m = %g: must be finite", torque_N_m);
    ctx->head_load_N_m = torque_N_m;
    return DRIVE_OK;
}

int drive_set_drum_loads(drive_ctx *ctx, double head_N_m, double boot_N_m)
{
    if (!isfinite(head_N_m) || !isfinite(boot_N_m))
        return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "drum loads head %g, boot %g N m: must be finite",
                          head_N_m, boot_N_m);
    ctx->drum_load_N_m[0] = head_N_m;
    ctx->drum_load_N_m[1] = boot_N_m;
    return DRIVE_OK;
}

int drive_set_span_loads(drive_ctx *ctx, const double along_N[2], const double *normal_N)
{
    if (!ctx->initialised || !ctx->span_normal_N)
        return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "span loads before drive_ctx_init");
    const int n = 2 * ctx->M;
    for (int k = 0; k < 2; k++)
        if (!isfinite(along_N[k]))
            return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "span load along leg %d = %g N: must be finite",
                              k, along_N[k]);
    for (int j = 0; normal_N && j < n; j++)
        if (!isfinite(normal_N[j]))
            return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "span load on leg %d at grid point %d = %g N: "
                              "must be finite", j / ctx->M, j % ctx->M + 1, normal_N[j]);
    ctx->span_along_N[0] = along_N[0];
    ctx->span_along_N[1] = along_N[1];
    for (int j = 0; j < n; j++) ctx->span_normal_N[j] = normal_N ? normal_N[j] : 0;
    return DRIVE_OK;
}

int drive_set_initial_speed(drive_ctx *ctx, double v_m_s)
{
    if (ctx->initialised || !isfinite(v_m_s))
        return DRIVE_FAIL(ctx, DRIVE_E_INPUT,
                          "initial speed %g m/s: must be finite and set before drive_ctx_init", v_m_s);
    ctx->v_init = v_m_s;
    return DRIVE_OK;
}

int drive_set_max_steps(drive_ctx *ctx, long n)
{
    if (n < 1) return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "max steps %ld: must be >= 1", n);
    ctx->max_steps = n;
    if (ctx->cv) CVodeSetMaxNumSteps(ctx->cv, n);
    return DRIVE_OK;
}

static int rhs_cb(sunrealtype t, N_Vector y, N_Vector yd, void *user)
{
    return drive_model_eval(user, t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd), NULL, NULL);
}

/* SUNDIALS prints its errors to stderr by default; a library keeps quiet and keeps the text. */
static void cv_err_cb(int code, const char *module, const char *func, char *msg, void *user)
{
    drive_ctx *c = user;
    (void)code;
    snprintf(c->cvmsg, sizeof c->cvmsg, "%s/%s: %s", module, func, msg);
}

/* Band preconditioner P = I - gamma J_band, J_band by difference quotients. Not CVODE's
 * CVBandPre: that perturbs every (2 bw + 1)-th column together, and a row that depends on a
 * column outside its band (a wrap node on the drum speed, a drum speed on its wrap nodes)
 * then books that column's effect on an in-band column - a wrong, stiff entry. Here the
 * scalar states (drums, take-up, reference) are perturbed one at a time and the node/span
 * groups never write into the scalar rows, so J_band is the true band of J. */
static int pc_setup(sunrealtype t, N_Vector yv, N_Vector fyv, sunbooleantype jok,
                    sunbooleantype *jcur, sunrealtype gamma, void *user)
{
    drive_ctx *c = user;
    int n = c->n_state, bw = c->bw, ns = c->off_s;
    if (!jok) {
        double *y = N_VGetArrayPointer(yv), *fy = N_VGetArrayPointer(fyv);
        double *ft = N_VGetArrayPointer(c->pc_tmp), *at = N_VGetArrayPointer(c->atol);
        double *inc = c->pc_inc;
        SUNMatZero(c->J);
        int width = 2 * bw + 1;
        for (int g = 0; g < width + (c->off_q - ns); g++) {
            int single = g >= width; /* scalar column alone */
            int c0 = single ? ns + (g - width) : g;
            int step = single ? n : width;
            int cmax = single ? c0 + 1 : ns;
            for (int col = c0; col < cmax; col += step) {
                inc[col] = 1e-7 * fmax(fabs(y[col]), 1e4 * at[col]);
                y[col] += inc[col];
            }
            int rc = drive_model_eval(c, t, y, ft, NULL, NULL);
            for (int col = c0; col < cmax; col += step) y[col] -= inc[col];
            if (rc) return 1;
            for (int col = c0; col < cmax; col += step) {
                int r0 = col - bw < 0 ? 0 : col - bw, r1 = col + bw >= n ? n - 1 : col + bw;
                if (!single && r1 >= ns) r1 = ns - 1;
                double *colj = SUNBandMatrix_Column(c->J, col);
                for (int r = r0; r <= r1; r++) SM_COLUMN_ELEMENT_B(colj, r, col) = (ft[r] - fy[r]) / inc[col];
            }
        }
        *jcur = SUNTRUE;
    } else
        *jcur = SUNFALSE;
    /* P = I - gamma J */
    SUNMatCopy(c->J, c->P);
    SUNMatScaleAddI(-gamma, c->P);
    return SUNLinSolSetup(c->pc_ls, c->P) ? 1 : 0;
}

static int pc_solve(sunrealtype t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z,
                    sunrealtype gamma, sunrealtype delta, int lr, void *user)
{
    drive_ctx *c = user;
    (void)t, (void)y, (void)fy, (void)gamma, (void)delta, (void)lr;
    N_VScale(1.0, r, z);
    return SUNLinSolSolve(c->pc_ls, c->P, z, r, 0.0) ? 1 : 0;
}

int drive_ctx_init(drive_ctx *ctx)
{
    drive_ctx *c = ctx;
    const drive_params *p = &c->p;
    if (c->initialised) return DRIVE_FAIL(c, DRIVE_E_INPUT, "drive_ctx_init called twice");
    if (SUNContext_Create(NULL, &c->sun)) return DRIVE_FAIL(c, DRIVE_E_NOMEM, "SUNContext_Create");
    c->y = N_VNew_Serial(c->n_state, c->sun);
    c->atol = N_VNew_Serial(c->n_state, c->sun);
    if (!c->y || !c->atol) return DRIVE_FAIL(c, DRIVE_E_NOMEM, "state vectors");
    /* compiled vector kernels (the Debian library's are unoptimised); CVODE's clones inherit them */
    drive_nvec_fast(c->y);
    drive_nvec_fast(c->atol);
    double *y = N_VGetArrayPointer(c->y), *at = N_VGetArrayPointer(c->atol);
    memset(y, 0, (size_t)c->n_state * sizeof *y);
    /* initial state: nodes evenly on the reference path, the belt's extra length 2u chosen so
     * that the mean strain matches the take-up force shared by two legs */
    double F0 = c->takeup->force(p, 0.0);
    double e0 = 0.5 * F0 / p->belt_EA_N;
    double u0 = 0.5 * (p->belt_length_m * (1 + e0) - c->path.L);
    if (u0 > p->takeup_travel_max_m || u0 < p->takeup_travel_min_m)
        return DRIVE_FAIL(c, DRIVE_E_INPUT,
                          "belt_length_m = %g with take-up force %g N needs take-up travel %g m, "
                          "outside [%g, %g] m",
                          p->belt_length_m, F0, u0, p->takeup_travel_min_m, p->takeup_travel_max_m);
    double v0 = c->v_init, r = p->drum_radius_m;
    for (int i = 0; i < c->N; i++) y[2 * drive_slot(c->N, i) + 1] = v0;
    /* uniform strain e0 everywhere: element lengths D_i = l0 (1 + e0). D_i is the difference
     * of the real arc lengths q = s + 2u Phi(s) of the element's ends (model.c), so node i sits
     * where q_i = i l0 (1 + e0): one root per node (drive_path_material_at), the seam closing by
     * N l0 (1 + e0) = L + 2 u0. Not a march of d_{i+1} from d_i: that carries each node's error
     * on to every later one, and a few sweeps of it are far off once 2 u0 > ~l_ref (F > ~EA / N;
     * tensions of 1e5 - 1e7 N at the seam from 1000 N on the validation elevator). */
    for (int i = 0; i < c->N; i++) {
        double s = 0;
        if (drive_path_material_at(&c->path, i * c->l0 * (1 + e0), u0, &s))
            return DRIVE_FAIL(c, DRIVE_E_INPUT,
                              "take-up travel %g m (belt_length_m = %g, take-up force %g N) folds "
                              "the belt back on itself in the boot window (needs u > %g m)",
                              u0, p->belt_length_m, F0,
                              -0.5 / drive_phi_slope_max(&c->path));
        y[2 * drive_slot(c->N, i)] = s - i * c->l_ref;
    }
    double *sc = y + c->off_s;
    sc[S_WM] = p->gear_ratio * v0 / r;
    sc[S_WB] = v0 / r;
    sc[S_U] = u0;
    /* tolerances: positions atol_m; velocities atol_m x 100 s^-1; speeds via the radius */
    double av = 100 * p->atol_m;
    for (int i = 0; i < c->n_state; i++) at[i] = (i < c->off_s && (i & 1)) ? av : p->atol_m;
    at[c->off_s + S_WM] = av / r * p->gear_ratio;
    at[c->off_s + S_WB] = av / r;
    at[c->off_s + S_U] = p->atol_m;
    at[c->off_s + S_UD] = av;
    at[c->off_s + S_X] = p->atol_m;
    /* energy flows: out of the error test (as CVODES quadratures are by default); their
     * accuracy follows from the state's */
    for (int k = 0; k < NQ; k++) at[c->off_q + k] = 1e30;
    /* dq motor: flux linkages ~1 Wb (V / w); they start at zero (the motor is switched on) */
    for (int k = 0; k < c->n_m; k++) at[c->off_m + k] = 1e-6;
    c->cv = CVodeCreate(CV_BDF, c->sun);
    if (!c->cv) return DRIVE_FAIL(c, DRIVE_E_NOMEM, "CVodeCreate");
    int fl = CVodeInit(c->cv, rhs_cb, 0.0, c->y);
    if (!fl) fl = CVodeSetUserData(c->cv, c);
    if (!fl) fl = CVodeSetErrHandlerFn(c->cv, cv_err_cb, c);
    if (!fl) fl = CVodeSVtolerances(c->cv, p->rtol, c->atol);
    if (!fl) fl = CVodeSetMaxNumSteps(c->cv, c->max_steps);
    if (!fl && p->max_step_s > 0) fl = CVodeSetMaxStep(c->cv, p->max_step_s);
    char fb[64];
    if (fl) return DRIVE_FAIL(c, DRIVE_E_INTERNAL, "CVODE setup: %s", flag_name(fl, fb, sizeof fb));
    int bw = 5; /* folded node order: neighbours within 2 slots of (s, v) pairs */
    if (p->linsol == DRIVE_LS_GMRES_BANDPRE) {
        c->LS = SUNLinSol_SPGMR(c->y, SUN_PREC_LEFT, 20, c->sun);
        if (!c->LS) return DRIVE_FAIL(c, DRIVE_E_NOMEM, "SPGMR");
        /* classical Gram-Schmidt: one fused dot-product sweep per iteration instead of k */
        SUNLinSol_SPGMRSetGSType(c->LS, SUN_CLASSICAL_GS);
        fl = CVodeSetLinearSolver(c->cv, c->LS, NULL);
        c->bw = bw;
        c->J = SUNBandMatrix(c->n_state, bw, bw, c->sun);
        c->P = SUNBandMatrix(c->n_state, bw, bw, c->sun);
        c->pc_ls = c->P ? SUNLinSol_Band(c->y, c->P, c->sun) : NULL;
        c->pc_tmp = N_VNew_Serial(c->n_state, c->sun);
        c->pc_inc = calloc((size_t)c->n_state, sizeof(double));
        if (!c->J || !c->P || !c->pc_ls || !c->pc_tmp || !c->pc_inc)
            return DRIVE_FAIL(c, DRIVE_E_NOMEM, "band preconditioner");
        if (!fl) fl = CVodeSetPreconditioner(c->cv, pc_setup, pc_solve);
    } else { /* DRIVE_LS_KLU */
        int jrc = drive_jac_create(c);
        if (jrc)
            return DRIVE_FAIL(c, jrc, jrc == DRIVE_E_NOMEM ? "sparse Jacobian workspace"
                                                           : "sparse Jacobian pattern exceeds its computed size");
        c->A = SUNSparseMatrix(c->n_state, c->n_state, 16 * (sunindextype)c->n_state, CSC_MAT, c->sun);
        c->LS = c->A ? SUNLinSol_KLU(c->y, c->A, c->sun) : NULL;
        if (!c->A || !c->LS) return DRIVE_FAIL(c, DRIVE_E_NOMEM, "sparse matrix/KLU");
        fl = CVodeSetLinearSolver(c->cv, c->LS, c->A);
        if (!fl) fl = CVodeSetLinSysFn(c->cv, drive_jac_linsys);
        /* setups every 10 steps (CVODE: 20), and J when the belt has moved (drive_jac_linsys)
         * or CVODE asks after a failure; CVODE's own step count for J (51) is only a backstop */
        if (!fl) fl = CVodeSetLSetupFrequency(c->cv, 10);
        if (!fl) fl = CVodeSetJacEvalFrequency(c->cv, 1000);
    }
    if (fl) return DRIVE_FAIL(c, DRIVE_E_INTERNAL, "CVODE linear solver: %s", flag_name(fl, fb, sizeof fb));
    double K, U, E;
    drive_model_energy(c, y, &K, &U, &E);
    c->E0 = K + U + E;
    c->t = 0;
    c->initialised = 1;
    return DRIVE_OK;
}

int drive_set_bucket_load(drive_ctx *ctx, int k, const double F_N[3], const double M_N_m[3])
{
    if (k < 0 || k >= ctx->p.n_buckets)
        return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "bucket %d: must be in [0, %d)", k, ctx->p.n_buckets);
    for (int i = 0; i < 3; i++)
        if (!isfinite(F_N[i]) || !isfinite(M_N_m[i]))
            return DRIVE_FAIL(ctx, DRIVE_E_INPUT,
                              "bucket %d load F_N = (%g, %g, %g), M_N_m = (%g, %g, %g): not finite", k,
                              F_N[0], F_N[1], F_N[2], M_N_m[0], M_N_m[1], M_N_m[2]);
    memcpy(ctx->bucket_F[k], F_N, 3 * sizeof(double));
    memcpy(ctx->bucket_M[k], M_N_m, 3 * sizeof(double));
    return DRIVE_OK;
}

double drive_get_time(const drive_ctx *ctx) { return ctx->t; }

int drive_advance_to(drive_ctx *ctx, double t_s)
{
    drive_ctx *c = ctx;
    if (!c->initialised) return DRIVE_FAIL(c, DRIVE_E_INPUT, "drive_advance_to before drive_ctx_init");
    int erc = drive_effects_check(c);
    if (erc) return erc;
    if (!isfinite(t_s) || t_s < c->t)
        return DRIVE_FAIL(c, DRIVE_E_INPUT, "advance to t = %g s: before the current time %g s", t_s, c->t);
    while (c->t < t_s) {
        /* stop at the next schedule break point: the right-hand side has a kink or jump there */
        double next = t_s;
        int brk = 0;
        for (size_t i = 0; i < c->sch_n; i++)
            if (c->sch_t[i] > c->t && c->sch_t[i] < next) {
                next = c->sch_t[i];
                brk = 1;
            }
        sunrealtype tret;
        CVodeSetStopTime(c->cv, next); /* SUNDIALS 6.4 forgets the stop time after each return */
        int fl = CVode(c->cv, next, c->y, &tret, CV_NORMAL);
        if (fl < 0) {
            /* restore the last good state: CVODE leaves y at the last successful step */
            sunrealtype tcur = 0;
            CVodeGetCurrentTime(c->cv, &tcur);
            drive_outputs o;
            const double *y = N_VGetArrayPointer(c->y);
            drive_model_eval(c, tcur, y, NULL, NULL, &o);
            long ns = 0;
            CVodeGetNumSteps(c->cv, &ns);
            double hl = 0;
            CVodeGetLastStep(c->cv, &hl);
            char fb[64];
            return DRIVE_FAIL(c, DRIVE_E_NOCONV,
                              "CVODE failed at t = %.9g s (advancing to %.9g s): %s after %ld steps, "
                              "last step %g s; state: belt speed %g m/s, motor %g rad/s, tensions "
                              "%g / %g N, take-up travel %g m (%s)",
                              (double)tcur, t_s, flag_name(fl, fb, sizeof fb), ns, hl,
                              o.belt_speed_m_s, o.motor_speed_rad_s, o.tension_tight_N,
                              o.tension_slack_N, o.takeup_travel_m, c->cvmsg);
        }
        c->t = tret;
        if (brk && c->t >= next) {
            /* restart the multistep history after a kink: BDF would otherwise step across it */
            CVodeReInit(c->cv, c->t, c->y);
        }
    }
    return DRIVE_OK;
}

int drive_get_n_buckets(const drive_ctx *ctx) { return ctx->p.n_buckets; }

int drive_get_outputs(drive_ctx *ctx, drive_outputs *out)
{
    if (!ctx->initialised) return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "outputs before drive_ctx_init");
    drive_model_eval(ctx, ctx->t, N_VGetArrayPointer(ctx->y), NULL, NULL, out);
    return DRIVE_OK;
}

int drive_get_tension(const drive_ctx *ctx, double *s_m, double *T_N, int *n_out)
{
    drive_ctx *c = (drive_ctx *)ctx; /* the tension scratch is refreshed; no state changes */
    if (!c->initialised) return DRIVE_FAIL(c, DRIVE_E_INPUT, "tension before drive_ctx_init");
    const double *y = N_VGetArrayPointer(c->y);
    drive_model_eval(c, c->t, y, NULL, NULL, NULL);
    double X = y[c->off_s + S_X], L = c->path.L;
    for (int i = 0; i < c->N; i++) {
        if (s_m) {
            double s = fmod(X + i * c->l_ref + y[2 * drive_slot(c->N, i)], L);
            s_m[i] = s < 0 ? s + L : s;
        }
        if (T_N) T_N[i] = c->T_tot[i];
    }
    if (n_out) *n_out = c->N;
    return DRIVE_OK;
}

int drive_get_node(const drive_ctx *ctx, int i, double *s_m, double *v_m_s)
{
    if (i < 0 || i >= ctx->N)
        return drive_fail((drive_ctx *)ctx, DRIVE_E_INPUT, __func__, "node %d: must be in [0, %d)", i, ctx->N);
    const double *y = N_VGetArrayPointer(ctx->y);
    if (s_m) *s_m = y[ctx->off_s + S_X] + i * ctx->l_ref + y[2 * drive_slot(ctx->N, i)];
    if (v_m_s) *v_m_s = y[2 * drive_slot(ctx->N, i) + 1];
    return DRIVE_OK;
}

int drive_get_drum_state(const drive_ctx *ctx, double *w_head_rad_s, double *w_boot_rad_s,
                         double *takeup_m)
{
    if (!ctx->initialised)
        return drive_fail((drive_ctx *)ctx, DRIVE_E_INPUT, __func__, "drum state before init");
    const double *sc = N_VGetArrayPointer(ctx->y) + ctx->off_s;
    if (w_head_rad_s) *w_head_rad_s = sc[S_WM] / ctx->p.gear_ratio;
    if (w_boot_rad_s) *w_boot_rad_s = sc[S_WB];
    if (takeup_m) *takeup_m = sc[S_U];
    return DRIVE_OK;
}

int drive_get_energy(drive_ctx *ctx, drive_energy *e)
{
    if (!ctx->initialised) return DRIVE_FAIL(ctx, DRIVE_E_INPUT, "energy before drive_ctx_init");
    const double *q = N_VGetArrayPointer(ctx->y) + ctx->off_q;
    drive_model_energy(ctx, N_VGetArrayPointer(ctx->y), &e->kinetic_J, &e->potential_J, &e->elastic_J);
    e->stored_initial_J = ctx->E0;
    e->electric_J = q[Q_ELEC];
    e->external_J = q[Q_EXT];
    e->motor_loss_J = q[Q_MOTOR];
    e->gear_loss_J = q[Q_GEAR];
    e->belt_damping_J = q[Q_DAMP];
    e->slip_J = q[Q_SLIP];
    e->effects_J = q[Q_EFF];
    e->stop_J = q[Q_STOP];
    return DRIVE_OK;
}

int drive_get_stats(const drive_ctx *ctx, long *steps, long *rhs_evals, long *fails)
{
    long ns = 0, ne = 0, nf = 0;
    if (ctx->cv) {
        CVodeGetNumSteps(ctx->cv, &ns);
        CVodeGetNumErrTestFails(ctx->cv, &ne);
        long ncf = 0;
        CVodeGetNumNonlinSolvConvFails(ctx->cv, &ncf);
        nf = ne + ncf;
    }
    if (steps) *steps = ns;
    if (rhs_evals) *rhs_evals = ctx->n_rhs;
    if (fails) *fails = nf;
    return DRIVE_OK;
}

int drive_get_solver_stats(const drive_ctx *ctx, drive_solver_stats *o)
{
    *o = (drive_solver_stats){0};
    if (!ctx->initialised)
        return drive_fail((drive_ctx *)ctx, DRIVE_E_INPUT, __func__, "solver stats before drive_ctx_init");
    void *cv = ctx->cv;
    CVodeGetNumSteps(cv, &o->steps);
    o->rhs_evals = ctx->n_rhs;
    CVodeGetNumNonlinSolvIters(cv, &o->newton_iters);
    CVodeGetNumNonlinSolvConvFails(cv, &o->newton_fails);
    CVodeGetNumErrTestFails(cv, &o->error_test_fails);
    CVodeGetNumLinIters(cv, &o->linear_iters);
    long nj = 0;
    if (ctx->p.linsol == DRIVE_LS_GMRES_BANDPRE) CVodeGetNumPrecEvals(cv, &nj);
    else nj = ctx->n_jac; /* klu */
    o->jac_evals = nj;
    CVodeGetNumLinSolvSetups(cv, &o->lin_setups);
    CVodeGetLastOrder(cv, &o->last_order);
    sunrealtype h = 0;
    CVodeGetLastStep(cv, &h);
    o->last_step_s = h;
    drive_jac_size(ctx, &o->jac_nnz, &o->jac_capacity);
    return DRIVE_OK;
}

static const char *const linsol_names[] = {
#define DRIVE_LINSOL_NAME(tag, name, summary) name,
    DRIVE_LINSOL_LIST(DRIVE_LINSOL_NAME)
#undef DRIVE_LINSOL_NAME
};
static const char *const linsol_summaries[] = {
#define DRIVE_LINSOL_SUMMARY(tag, name, summary) summary,
    DRIVE_LINSOL_LIST(DRIVE_LINSOL_SUMMARY)
#undef DRIVE_LINSOL_SUMMARY
};

const char *drive_linsol_name(drive_linsol ls)
{
    return (int)ls >= 0 && ls < DRIVE_LS_COUNT ? linsol_names[ls] : "?";
}

const char *drive_linsol_summary(drive_linsol ls)
{
    return (int)ls >= 0 && ls < DRIVE_LS_COUNT ? linsol_summaries[ls] : "";
}

int drive_linsol_find(const char *name, drive_linsol *out)
{
    for (int i = 0; i < DRIVE_LS_COUNT; i++)
        if (name && !strcmp(name, linsol_names[i])) {
            *out = (drive_linsol)i;
            return DRIVE_OK;
        }
    return DRIVE_E_INPUT;
}

static const char *const motor_names[] = {
#define DRIVE_MOTOR_MODEL_NAME(tag, name, summary) name,
    DRIVE_MOTOR_MODEL_LIST(DRIVE_MOTOR_MODEL_NAME)
#undef DRIVE_MOTOR_MODEL_NAME
};

const char *drive_motor_model_name(drive_motor_model m)
{
    return (int)m >= 0 && m < DRIVE_MOTOR_MODEL_COUNT ? motor_names[m] : "?";
}

int drive_motor_model_find(const char *name, drive_motor_model *out)
{
    for (int i = 0; i < DRIVE_MOTOR_MODEL_COUNT; i++)
        if (name && !strcmp(name, motor_names[i])) {
            *out = (drive_motor_model)i;
            return DRIVE_OK;
        }
    return DRIVE_E_INPUT;
}
