/* The drive train's state for checkpoints (drive/state.h). Layout of the flat array:
 *   [0] layout version, [1] n_state, [2] n_buckets, [3] 2 M (span grid points), [4] t,
 *   [5] E0, [6] right-hand-side evaluations, [7] Jacobian evaluations, [8] head load,
 *   [9..10] drum loads, [11..12] span loads along, then 2 M span loads across,
 *   3 n_buckets bucket forces, 3 n_buckets bucket moments, n_state CVODE states. */
#include <drive/state.h>

#include "drive_impl.h"

#include <math.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

enum { LAYOUT = 1, HEAD = 13 };

static size_t state_len(const drive_ctx *c)
{
    return HEAD + 2 * (size_t)c->M + 6 * (size_t)c->p.n_buckets + (size_t)c->n_state;
}

int drive_state_size(const drive_ctx *ctx, size_t *n)
{
    if (!ctx->initialised) return DRIVE_FAIL((drive_ctx *)ctx, DRIVE_E_INPUT, "state before drive_ctx_init");
    *n = state_len(ctx);
    return DRIVE_OK;
}

int drive_state_get(const drive_ctx *ctx, double *b, size_t n)
{
    const drive_ctx *c = ctx;
    size_t need = 0;
    int rc = drive_state_size(c, &need);
    if (rc) return rc;
    if (n < need)
        return DRIVE_FAIL((drive_ctx *)c, DRIVE_E_INPUT, "state buffer of %zu doubles: needs %zu", n, need);
    const int nb = c->p.n_buckets, m2 = 2 * c->M;
    const double head[HEAD] = {LAYOUT, c->n_state, nb, m2, c->t, c->E0, (double)c->n_rhs,
                               (double)c->n_jac, c->head_load_N_m, c->drum_load_N_m[0],
                               c->drum_load_N_m[1], c->span_along_N[0], c->span_along_N[1]};
    memcpy(b, head, sizeof head);
    double *p = b + HEAD;
    for (int j = 0; j < m2; j++) *p++ = c->span_normal_N ? c->span_normal_N[j] : 0;
    for (int k = 0; k < nb; k++)
        for (int q = 0; q < 3; q++) *p++ = c->bucket_F[k][q];
    for (int k = 0; k < nb; k++)
        for (int q = 0; q < 3; q++) *p++ = c->bucket_M[k][q];
    memcpy(p, N_VGetArrayPointer(c->y), (size_t)c->n_state * sizeof *p);
    return DRIVE_OK;
}

/* The header of b against this context: layout, sizes; every value finite. */
static int state_check(drive_ctx *c, const double *b, size_t n)
{
    if (n < HEAD || b[0] != LAYOUT)
        return DRIVE_FAIL(c, DRIVE_E_INPUT, "drive state: layout %g, this build reads %d",
                          n < 1 ? -1.0 : b[0], LAYOUT);
    const double want[3] = {c->n_state, c->p.n_buckets, 2 * c->M};
    const char *what[3] = {"state size", "bucket count", "span grid points"};
    for (int i = 0; i < 3; i++)
        if (b[1 + i] != want[i])
            return DRIVE_FAIL(c, DRIVE_E_INPUT, "drive state: %s %g, this machine has %g "
                              "(another machine file or belt discretisation)", what[i], b[1 + i], want[i]);
    if (n != state_len(c))
        return DRIVE_FAIL(c, DRIVE_E_INPUT, "drive state: %zu doubles, expected %zu", n, state_len(c));
    for (size_t i = 0; i < n; i++)
        if (!isfinite(b[i]))
            return DRIVE_FAIL(c, DRIVE_E_INPUT, "drive state: entry %zu is %g", i, b[i]);
    return DRIVE_OK;
}

int drive_state_set(drive_ctx *ctx, const double *b, size_t n)
{
    drive_ctx *c = ctx;
    if (!c->initialised) return DRIVE_FAIL(c, DRIVE_E_INPUT, "state before drive_ctx_init");
    int rc = state_check(c, b, n);
    if (rc) return rc;
    const int nb = c->p.n_buckets, m2 = 2 * c->M;
    c->t = b[4], c->E0 = b[5], c->n_rhs = (long)b[6], c->n_jac = (long)b[7];
    c->head_load_N_m = b[8];
    c->drum_load_N_m[0] = b[9], c->drum_load_N_m[1] = b[10];
    c->span_along_N[0] = b[11], c->span_along_N[1] = b[12];
    const double *p = b + HEAD;
    for (int j = 0; j < m2; j++, p++)
        if (c->span_normal_N) c->span_normal_N[j] = *p;
    for (int k = 0; k < nb; k++)
        for (int q = 0; q < 3; q++) c->bucket_F[k][q] = *p++;
    for (int k = 0; k < nb; k++)
        for (int q = 0; q < 3; q++) c->bucket_M[k][q] = *p++;
    memcpy(N_VGetArrayPointer(c->y), p, (size_t)c->n_state * sizeof *p);
    return drive_restart_history(c);
}

int drive_restart_history(drive_ctx *ctx)
{
    drive_ctx *c = ctx;
    if (!c->initialised) return DRIVE_FAIL(c, DRIVE_E_INPUT, "restart before drive_ctx_init");
    /* a fresh factorisation (KLU's analysis and pivoting at this state, not a refactor with
     * the old pivot order) and a fresh Jacobian: what a newly initialised context does */
    if (c->A && SUNLinSol_KLUReInit(c->LS, c->A, SM_NNZ_S(c->A), SUNKLU_REINIT_PARTIAL))
        return DRIVE_FAIL(c, DRIVE_E_INTERNAL, "SUNLinSol_KLUReInit failed");
    drive_jac_forget(c);
    if (CVodeReInit(c->cv, c->t, c->y))
        return DRIVE_FAIL(c, DRIVE_E_INTERNAL, "CVodeReInit at t = %g s failed", c->t);
    return DRIVE_OK;
}
