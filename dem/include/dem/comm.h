/* dem/comm.h: the ranks of a distributed run and their agreement on errors (docs/design.md,
 * "Distributed runs"). Built with ELEVSIM_MPI (CMake option) the communicator is MPI's world,
 * which the command initialises (MPI_Init) before it creates one; built without, it is one rank,
 * and every call below is what that rank alone would do. A context given one with
 * dem_ctx_set_comm runs its DEM over the ranks (slabs along z, ghosts, migration: transport.c).
 *
 *   dem_comm *cm;
 *   if (dem_comm_create_world(ctx, &cm)) ...;
 *   rc = dem_comm_agree(cm, ctx, rc);      // every rank: the first failing rank's code + message
 *   dem_comm_free(&cm);
 *
 * The agreement is collective: every rank calls it at the same point. An error on one rank then
 * stops all of them with that rank's message ("rank 1: ..."), instead of one rank leaving and
 * the others waiting for it in their next exchange. */
#ifndef ELEVSIM_DEM_COMM_H
#define ELEVSIM_DEM_COMM_H

#include <stddef.h>

#include <dem/ctx.h>
#include <dem/status.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct dem_comm dem_comm;

/* The world: MPI_COMM_WORLD (duplicated, so that elevsim's messages never meet the caller's), or
 * one rank without MPI. DEM_OK, DEM_E_INPUT when built with MPI and MPI is not initialised,
 * DEM_E_NOMEM. */
int dem_comm_create_world(dem_ctx *ctx, dem_comm **out);
void dem_comm_free(dem_comm **c);
int dem_comm_rank(const dem_comm *c);
int dem_comm_size(const dem_comm *c);
/* 1 when built with MPI. */
int dem_comm_have_mpi(void);

/* Agree on a status (collective). Each rank passes its own rc (and, when rc is a failure, its
 * message is ctx's). All ranks return the code of the lowest failing rank, and when that is a
 * failure ctx's message becomes "rank r: <its message>" on every rank. DEM_OK when no rank
 * failed. */
int dem_comm_agree(dem_comm *c, dem_ctx *ctx, int rc);

/* Values summed over the ranks, v[0..n) in place, in rank order: every rank gets the same bits,
 * in every run with this rank count (collective). DEM_OK, DEM_E_NOMEM. */
int dem_comm_sum(dem_comm *c, double *v, int n);

/* Run ctx over the ranks of c (before dem_ctx_init; c is borrowed and must outlive ctx). With
 * more than one rank the DEM is split into slabs along z over the domain (dem_ctx_set_domain:
 * required), each rank owns the particles in its slab and holds those within the list's cut-off
 * beyond its faces as ghosts; every rank must have added the same particles and parts before
 * dem_ctx_init, which keeps the owned ones. The particle calls (dem_particle_count, _get,
 * _get_view) then see this rank's particles; dem_ctx_get_energy, _momentum, _contacts, _lost
 * and the part loads are sums over the ranks and are collective. DEM_OK, or DEM_E_INPUT after
 * init. */
int dem_ctx_set_comm(dem_ctx *ctx, dem_comm *c);
/* Ghosts this rank holds now (0 on one rank). */
size_t dem_ctx_get_ghost_count(const dem_ctx *ctx);

#ifdef __cplusplus
}
#endif
#endif
