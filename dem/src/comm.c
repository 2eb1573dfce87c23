/* comm.c: the ranks of a distributed run (dem/comm.h). With MPI (ELEVSIM_HAVE_MPI, the CMake
 * option ELEVSIM_MPI) a duplicate of MPI_COMM_WORLD; without, one rank. The agreement on errors
 * is one MPI_Allreduce (MPI_MIN over the failing ranks) and, when one failed, one MPI_Bcast of
 * its code and message from the lowest failing rank: deterministic whichever ranks fail. */
#include <dem/comm.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef ELEVSIM_HAVE_MPI
#include <mpi.h>
#endif

#include "dem_impl.h"

struct dem_comm {
    int rank, size;
#ifdef ELEVSIM_HAVE_MPI
    MPI_Comm comm;
#endif
};

int dem_comm_have_mpi(void)
{
#ifdef ELEVSIM_HAVE_MPI
    return 1;
#else
    return 0;
#endif
}

int dem_comm_create_world(dem_ctx *ctx, dem_comm **out)
{
    *out = NULL;
    dem_comm *c = calloc(1, sizeof *c);
    if (!c) return DEM_FAIL(ctx, DEM_E_NOMEM, "communicator: out of memory");
    c->rank = 0, c->size = 1;
#ifdef ELEVSIM_HAVE_MPI
    int up = 0;
    MPI_Initialized(&up);
    if (!up) {
        free(c);
        return DEM_FAIL(ctx, DEM_E_INPUT, "communicator: MPI is not initialised (the command "
                        "calls MPI_Init first)");
    }
    if (MPI_Comm_dup(MPI_COMM_WORLD, &c->comm) != MPI_SUCCESS) {
        free(c);
        return DEM_FAIL(ctx, DEM_E_INTERNAL, "communicator: MPI_Comm_dup failed");
    }
    MPI_Comm_rank(c->comm, &c->rank);
    MPI_Comm_size(c->comm, &c->size);
#endif
    *out = c;
    return DEM_OK;
}

void dem_comm_free(dem_comm **c)
{
    if (!c || !*c) return;
#ifdef ELEVSIM_HAVE_MPI
    int down = 0;
    MPI_Finalized(&down);
    if (!down) MPI_Comm_free(&(*c)->comm);
#endif
    free(*c);
    *c = NULL;
}

#ifdef ELEVSIM_HAVE_MPI
/* transport.c's access to the communicator (not in a header: mpi.h stays out of dem_impl.h) */
MPI_Comm dem_comm_mpi_of(const dem_comm *c);
MPI_Comm dem_comm_mpi_of(const dem_comm *c) { return c->comm; }
#endif

int dem_ctx_set_comm(dem_ctx *ctx, dem_comm *c)
{
    if (ctx->initialised)
        return DEM_FAIL(ctx, DEM_E_INPUT, "dem_ctx_set_comm after dem_ctx_init");
    ctx->comm = c;
    return DEM_OK;
}

size_t dem_ctx_get_ghost_count(const dem_ctx *ctx) { return ctx->ng; }

int dem_comm_sum(dem_comm *c, double *v, int n)
{
    if (!c || c->size == 1 || n <= 0 || !v) return DEM_OK;
#ifdef ELEVSIM_HAVE_MPI
    /* every rank's values, then the sum in rank order: the same bits on every rank and in every
     * run (MPI_Allreduce may order its sum by the network's shape) */
    double *all = malloc((size_t)n * (size_t)c->size * sizeof *all);
    if (!all) return DEM_E_NOMEM;
    MPI_Allgather(v, n, MPI_DOUBLE, all, n, MPI_DOUBLE, c->comm);
    for (int k = 0; k < n; k++) {
        double a = 0.0;
        for (int r = 0; r < c->size; r++) a += all[(size_t)r * (size_t)n + (size_t)k];
        v[k] = a;
    }
    free(all);
#endif
    return DEM_OK;
}

int dem_comm_rank(const dem_comm *c) { return c->rank; }
int dem_comm_size(const dem_comm *c) { return c->size; }

int dem_comm_agree(dem_comm *c, dem_ctx *ctx, int rc)
{
    char msg[sizeof ctx->msg];
    int first = rc != DEM_OK ? c->rank : c->size, code = rc;
#ifdef ELEVSIM_HAVE_MPI
    int mine = first;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, c->comm);
    if (first == c->size) return DEM_OK;
    snprintf(msg, sizeof msg, "%s", ctx->msg);
    MPI_Bcast(&code, 1, MPI_INT, first, c->comm);
    MPI_Bcast(msg, (int)sizeof msg, MPI_CHAR, first, c->comm);
#else
    if (first == c->size) return DEM_OK;
    snprintf(msg, sizeof msg, "%s", ctx->msg);
#endif
    /* every rank: the failing rank's code and message, the rank named */
    return dem_fail(ctx, code, __func__, "rank %d: %.*s", first, (int)sizeof msg - 16, msg);
}
