/* The sparse Jacobian df/dy for the direct solver (KLU, linear_solver "klu").
 *
 * Structure of the right-hand side (model.c), by blocks of the state:
 *  - belt node i (s_i, v_i): its rows depend on nodes i-1, i, i+1 (the two elements meeting at
 *    the node, the friction's normal force, a bucket between two nodes) and on the scalars;
 *  - span point j of a leg (w_j, w_j'): on its neighbours j-1, j+1 (a tridiagonal string
 *    operator, linear in w, written out below), on the scalars, and on the span's end tensions
 *    T1..T4, which tension_at interpolates between two elements at each drum tangent point;
 *  - the scalars (motor speed, boot speed, take-up travel and speed, reference position): the drum
 *    and take-up rows see the belt only through sums over nodes - friction torques on the head and
 *    boot wraps, take-up force of the boot-window elements - and every row depends on the scalars.
 * The pattern is fixed: node columns hold their 4 node rows and the motor, boot and take-up rows
 * (which nodes are on a wrap changes as the belt runs, so those rows are dense); the scalar
 * columns are dense. KLU's symbolic analysis is done once.
 *
 * Left out of the pattern: the span rows' dependence on the tangent-point nodes (through T1..T4).
 * Which nodes those are changes every node passage (~20 ms at 1 m/s), and a pattern that follows
 * them needs a new symbolic analysis and full factorisation each time: that made the empty run 3x
 * slower and saved nothing in a loaded one (examples/drive-loaded.yaml: 1762 against 1786 steps
 * per second). The span rows still see the scalars exactly (full columns). Also left out (weak,
 * and only the Newton iteration sees them): the mean belt speed's 1/N share in the span rows and
 * in the effects, and the motion of a side load's grid weights with the bucket.
 *
 * How the entries are formed (Curtis, Powell & Reid 1974, J. Inst. Maths Applics 13, "On the
 * estimation of sparse Jacobian matrices": difference quotients with structurally orthogonal
 * column groups):
 *  - node columns in groups of nodes at least 3 apart on the loop (greedy ring colouring, 3-5
 *    colours per component): one rhs evaluation per group gives the node rows exactly, since a
 *    node row sees only one perturbed node. The drum/take-up rows see the sum over the group, so
 *    they are formed from the per-node shares the rhs leaves behind (c_head, c_boot, c_fu: each
 *    changes only through the one perturbed node within distance 1), times the sensitivity of the
 *    row to the sum (1/J_boot, 1/m_carriage, and d(w_m')/dB from the gear solve);
 *  - the five scalar columns one at a time (full columns);
 *  - the span block analytically (it is linear in w).
 * That is 1 + 6..10 + 5 rhs evaluations per Jacobian (16 for the band preconditioner) and no
 * Krylov iterations. When to re-evaluate: drive_jac_linsys. */
#include "drive_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

struct drive_jac {
    int n, nnz, cap;       /* state size; entries; allocated */
    int ncol;              /* node colours */
    int *colour;           /* [N] */
    int *colptr, *rowind;  /* pattern (CSC), fixed */
    double *val;           /* J at the last evaluation */
    int have_J;
    double X_J, t_J;       /* belt reference position and time at the last evaluation */
    double *f0, *ch0, *cb0, *cf0, *inc;
    double Tsp[2][2], vbar, dwm_dB;
};

void drive_jac_free(drive_ctx *ctx)
{
    struct drive_jac *j = ctx->jac;
    if (!j) return;
    free(j->colour);
    free(j->colptr);
    free(j->rowind);
    free(j->val);
    free(j->f0);
    free(j->ch0);
    free(j->cb0);
    free(j->cf0);
    free(j->inc);
    free(j);
    ctx->jac = NULL;
}

void drive_jac_forget(drive_ctx *ctx)
{
    if (ctx->jac) ctx->jac->have_J = 0;
}

static int ring_dist(int a, int b, int N)
{
    int d = abs(a - b);
    return d < N - d ? d : N - d;
}

static int build_pattern(const drive_ctx *c, struct drive_jac *j);

int drive_jac_create(drive_ctx *ctx)
{
    int N = ctx->N, n = ctx->n_state;
    struct drive_jac *j = calloc(1, sizeof *j);
    if (!j) return DRIVE_E_NOMEM;
    ctx->jac = j;
    j->n = n;
    /* The pattern's entry count, exactly (build_pattern; N >= 3 and M >= 2, which
     * drive_ctx_create enforces with N >= 8):
     *  - 2N node columns of 7: s_i, v_{i-1}, v_i, v_{i+1} and the 3 scalar rows (the s column's
     *    own row is s_i, the v column's is v_i);
     *  - 4M span columns, per leg and component 4 rows in the interior (w_j or w_j' row, and the
     *    accelerations of j-1, j, j+1) and 3 at the two ends: 4 (4M - 2) = 16M - 8;
     *  - scalar (and dq motor) columns: every row but the energy flows; energy columns: diagonal.
     * Earlier estimates (8M for the span columns) overran the allocation for N < 4M - 4, i.e.
     * at N = 40..80 with the default 24 span points. build_pattern checks the count. */
    j->cap = 14 * N + 16 * ctx->M - 8 + (ctx->off_q - ctx->off_s) * ctx->off_q + NQ;
    j->colour = calloc((size_t)N, sizeof(int));
    j->colptr = calloc((size_t)n + 1, sizeof(int));
    j->rowind = malloc((size_t)j->cap * sizeof(int));
    j->val = malloc((size_t)j->cap * sizeof(double));
    j->f0 = malloc((size_t)n * sizeof(double));
    j->inc = calloc((size_t)n, sizeof(double));
    j->ch0 = malloc((size_t)N * sizeof(double));
    j->cb0 = malloc((size_t)N * sizeof(double));
    j->cf0 = malloc((size_t)N * sizeof(double));
    if (!j->colour || !j->colptr || !j->rowind || !j->val || !j->f0 || !j->inc ||
        !j->ch0 || !j->cb0 || !j->cf0)
        return DRIVE_E_NOMEM;
    /* greedy colouring of the ring: nodes of one colour at least 3 apart */
    j->ncol = 0;
    for (int i = 0; i < N; i++) {
        for (int cc = 0;; cc++) {
            int ok = 1;
            for (int k = 0; k < i && ok; k++)
                if (j->colour[k] == cc && ring_dist(i, k, N) < 3) ok = 0;
            if (ok) {
                j->colour[i] = cc;
                if (cc + 1 > j->ncol) j->ncol = cc + 1;
                break;
            }
        }
    }
    if (build_pattern(ctx, j)) return DRIVE_E_INTERNAL; /* a capacity bug, not an input error */
    return DRIVE_OK;
}

static void sort_ints(int *a, int n)
{
    for (int i = 1; i < n; i++) {
        int v = a[i], k = i - 1;
        while (k >= 0 && a[k] > v) {
            a[k + 1] = a[k];
            k--;
        }
        a[k + 1] = v;
    }
}

/* Append row r to the column being built unless it is there already; 1 if the allocation is
 * full (the entry is then not written). */
static int add_row(struct drive_jac *j, int c0, int r)
{
    for (int k = c0; k < j->nnz; k++)
        if (j->rowind[k] == r) return 0;
    if (j->nnz >= j->cap) return 1;
    j->rowind[j->nnz++] = r;
    return 0;
}

/* The fixed CSC pattern. 0, or 1 if it does not fit j->cap (then drive_jac_create fails rather
 * than writing past the arrays). */
static int build_pattern(const drive_ctx *c, struct drive_jac *j)
{
    int full = 0;
    int N = c->N, M = c->M, ow = c->off_w, os = c->off_s, oq = c->off_q;
    j->nnz = 0;
    for (int col = 0; col < j->n; col++) {
        int c0 = j->colptr[col] = j->nnz;
        if (col < ow) {
            int i = drive_slot_node(N, col / 2);
            full |= add_row(j, c0, 2 * drive_slot(N, i));
            full |= add_row(j, c0, col);
            for (int d = -1; d <= 1; d++) full |= add_row(j, c0, 2 * drive_slot(N, (i + d + N) % N) + 1);
            full |= add_row(j, c0, os + S_WM);
            full |= add_row(j, c0, os + S_WB);
            full |= add_row(j, c0, os + S_UD);
        } else if (col < os) {
            int idx = (col - ow) / 2, jj = idx % M;
            full |= add_row(j, c0, ow + 2 * idx);
            for (int d = -1; d <= 1; d++)
                if (jj + d >= 0 && jj + d < M) full |= add_row(j, c0, ow + 2 * (idx + d) + 1);
        } else if (col < oq) {
            if (j->nnz + oq > j->cap) return 1;
            for (int r = 0; r < oq; r++) j->rowind[j->nnz++] = r;
        } else
            full |= add_row(j, c0, col);
        if (full) return 1;
        sort_ints(j->rowind + c0, j->nnz - c0);
    }
    j->colptr[j->n] = j->nnz;
    return 0;
}

void drive_jac_size(const drive_ctx *ctx, long *nnz, long *cap)
{
    const struct drive_jac *j = ctx->jac;
    *nnz = j ? j->nnz : 0;
    *cap = j ? j->cap : 0;
}

/* Position of entry (r, col) in the pattern (it must be there). */
static double *entry(struct drive_jac *j, int r, int col)
{
    int a = j->colptr[col], b = j->colptr[col + 1];
    while (a < b) { /* rows are sorted */
        int m = (a + b) / 2;
        if (j->rowind[m] < r) a = m + 1;
        else b = m;
    }
    return &j->val[a];
}

/* Evaluate J = df/dy at (t, y) into the pattern and values of c->jac. 0, or 1 if the rhs failed. */
static int jac_eval(drive_ctx *c, double t, N_Vector yv, N_Vector t1)
{
    struct drive_jac *j = c->jac;
    const drive_params *P = &c->p;
    int N = c->N, M = c->M, ow = c->off_w, os = c->off_s, oq = c->off_q;
    double *y = N_VGetArrayPointer(yv), *ft = N_VGetArrayPointer(t1);
    const double *at = N_VGetArrayPointer(c->atol);
    double *f0 = j->f0, *inc = j->inc;

    /* base point, and the by-products the attribution needs */
    if (drive_model_eval(c, t, y, f0, NULL, NULL)) return 1;
    memcpy(j->ch0, c->c_head, (size_t)N * sizeof(double));
    memcpy(j->cb0, c->c_boot, (size_t)N * sizeof(double));
    memcpy(j->cf0, c->c_fu, (size_t)N * sizeof(double));
    memcpy(j->Tsp, c->Tsp, sizeof j->Tsp);
    j->vbar = c->vbar;
    j->dwm_dB = c->dwm_dB;
    memset(j->val, 0, (size_t)j->nnz * sizeof(double));

    /* span block, analytic (model.c, transverse spans) */
    double H = c->path.H, h = H / (M + 1), rho = P->belt_mass_kg_m, rt = c->rho_t;
    double ct = P->belt_transverse_damping_N_s_m2;
    for (int leg = 0; leg < 2; leg++) {
        double Vz = leg == 0 ? j->vbar : -j->vbar, Tb = j->Tsp[leg][0], Tt = j->Tsp[leg][1];
        for (int jj = 0; jj < M; jj++) {
            int idx = leg * M + jj, rw = ow + 2 * idx, ra = rw + 1;
            double zl = (jj + 0.5) * h, zr = (jj + 1.5) * h;
            double Tl = Tb + (Tt - Tb) * zl / H, Tr = Tb + (Tt - Tb) * zr / H;
            *entry(j, rw, rw + 1) = 1;
            *entry(j, ra, rw) = (-(Tr + Tl) + 2 * rho * Vz * Vz) / (h * h * rt);
            *entry(j, ra, rw + 1) = -ct / rt;
            double fw, fu, e, dfw; /* the drum under the span (model.c) */
            if (drive_span_drum_contact(c, leg, jj, y[rw], y[os + S_U], &fw, &fu, &e, &dfw))
                *entry(j, ra, rw) += dfw / (h * rt);
            if (jj > 0) {
                *entry(j, ra, rw - 2) = (Tl - rho * Vz * Vz) / (h * h * rt);
                *entry(j, ra, rw - 1) = rho * Vz / (h * rt);
            }
            if (jj < M - 1) {
                *entry(j, ra, rw + 2) = (Tr - rho * Vz * Vz) / (h * h * rt);
                *entry(j, ra, rw + 3) = -rho * Vz / (h * rt);
            }
        }
    }

    /* node columns, coloured */
    for (int cc = 0; cc < j->ncol; cc++)
        for (int comp = 0; comp < 2; comp++) {
            for (int i = 0; i < N; i++)
                if (j->colour[i] == cc) {
                    int col = 2 * drive_slot(N, i) + comp;
                    inc[col] = 1e-7 * fmax(fabs(y[col]), 1e4 * at[col]);
                    y[col] += inc[col];
                }
            int rc = drive_model_eval(c, t, y, ft, NULL, NULL);
            for (int i = 0; i < N; i++)
                if (j->colour[i] == cc) y[2 * drive_slot(N, i) + comp] -= inc[2 * drive_slot(N, i) + comp];
            if (rc) return 1;
            for (int i = 0; i < N; i++) {
                if (j->colour[i] != cc) continue;
                int col = 2 * drive_slot(N, i) + comp, im = (i + N - 1) % N, ip = (i + 1) % N;
                double di = 1 / inc[col];
                int rs = 2 * drive_slot(N, i);
                *entry(j, rs, col) = (ft[rs] - f0[rs]) * di;
                for (int d = -1; d <= 1; d++) {
                    int r = 2 * drive_slot(N, (i + d + N) % N) + 1;
                    *entry(j, r, col) = (ft[r] - f0[r]) * di;
                }
                double dh = (c->c_head[im] - j->ch0[im]) + (c->c_head[i] - j->ch0[i]) + (c->c_head[ip] - j->ch0[ip]);
                double db = (c->c_boot[im] - j->cb0[im]) + (c->c_boot[i] - j->cb0[i]) + (c->c_boot[ip] - j->cb0[ip]);
                double df = (c->c_fu[im] - j->cf0[im]) + (c->c_fu[i] - j->cf0[i]);
                *entry(j, os + S_WM, col) = j->dwm_dB * dh * di;
                *entry(j, os + S_WB, col) = db * di / P->boot_inertia_kg_m2;
                *entry(j, os + S_UD, col) = df * di / P->takeup_mass_kg;
            }
        }

    /* scalar columns (and the dq motor's), one at a time */
    for (int col = os; col < oq; col++) {
        double d = 1e-7 * fmax(fabs(y[col]), 1e4 * at[col]);
        y[col] += d;
        int rc = drive_model_eval(c, t, y, ft, NULL, NULL);
        y[col] -= d;
        if (rc) return 1;
        double *v = &j->val[j->colptr[col]]; /* rows 0 .. off_q - 1, in order */
        for (int r = 0; r < oq; r++) v[r] = (ft[r] - f0[r]) / d;
    }

    return 0;
}

/* CVODE's linear-system callback (CVodeSetLinSysFn): A = I - gamma J. J is re-evaluated when
 * CVODE asks (jok false: first setup, a convergence failure) and when the belt has run half a node
 * spacing since the last evaluation: the nodes move through the wraps, and a node that entered
 * a wrap since J was formed has a friction stiffness (mu N / v_reg / m ~ 3e4 1/s here) that J
 * lacks, which makes the modified Newton iteration diverge. Counting belt travel rather than steps
 * suits both callers: stand-alone runs take steps of a few ms (J at most setups), the coupled run
 * steps of one DEM interval (~5e-5 s: J every ~10 ms, once per ~200 calls). Forming A here rather
 * than letting CVODE copy a saved J spares two matrix copies per setup. */
int drive_jac_linsys(double t, N_Vector yv, N_Vector fyv, SUNMatrix Am, sunbooleantype jok,
                     sunbooleantype *jcur, double gamma, void *user, N_Vector t1, N_Vector t2,
                     N_Vector t3)
{
    (void)fyv, (void)t2, (void)t3;
    drive_ctx *c = user;
    struct drive_jac *j = c->jac;
    const double X = N_VGetArrayPointer(yv)[c->off_s + S_X];
    *jcur = SUNFALSE;
    if (!jok || !j->have_J || fabs(X - j->X_J) > 0.5 * c->l_ref || fabs(t - j->t_J) > 0.02) {
        int rc = jac_eval(c, t, yv, t1);
        if (rc) return rc;
        j->have_J = 1;
        j->X_J = X;
        j->t_J = t;
        *jcur = SUNTRUE;
        c->n_jac++;
    }
    if (j->nnz > SM_NNZ_S(Am) && SUNSparseMatrix_Reallocate(Am, j->nnz)) return -1;
    sunindextype *cp = SM_INDEXPTRS_S(Am), *ri = SM_INDEXVALS_S(Am);
    double *dv = SM_DATA_S(Am);
    for (int col = 0; col < j->n; col++) {
        cp[col] = j->colptr[col];
        for (int k = j->colptr[col]; k < j->colptr[col + 1]; k++) {
            ri[k] = j->rowind[k];
            dv[k] = -gamma * j->val[k] + (j->rowind[k] == col ? 1.0 : 0.0);
        }
    }
    cp[j->n] = j->nnz;
    return 0;
}
