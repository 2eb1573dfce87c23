/* grid.h: the insertion grid -- a cell grid of the store's particles near a region, for the
 * overlap test of a trial sphere (random sequential addition, insert.c and clump_insert.c).
 * Private to dem/src.
 *
 * The grid covers the region's bounding box grown by `reach`, the largest contact distance
 * r_trial + r_particle; its cell edge is >= reach, so the 27 cells around a trial centre hold
 * every particle it could touch. It is built from the store when an insertion is due (O(n),
 * only on steps that insert) and extended by each particle placed. */
#ifndef ELEVSIM_DEM_INSERT_GRID_H
#define ELEVSIM_DEM_INSERT_GRID_H

#include <stddef.h>

#include "dem_impl.h"

typedef struct {
    double lo[3], cell;
    int nc[3];
    size_t ncell;
    long *head;           /* first particle (store index) per cell, -1 if none */
    long *next;           /* next particle in the same cell, by store index */
    size_t cap_cells, cap_next;
} dem_insert_grid;

/* (Re)build g over [lo, hi] grown by reach from the store s, with room for n_extra more
 * particles. DEM_OK or DEM_E_NOMEM. */
int dem_insert_grid_build(dem_insert_grid *g, const dem_store *s, const double lo[3],
                          const double hi[3], double reach, size_t n_extra);
/* Make room for store indices below n. */
int dem_insert_grid_reserve(dem_insert_grid *g, size_t n);
/* Add store particle k (ignored outside the grid; room reserved). */
void dem_insert_grid_add(dem_insert_grid *g, const dem_store *s, size_t k);
/* 1 if the sphere (x, rad) overlaps a particle of the grid (rad + r_particle <= reach). */
int dem_insert_grid_overlaps(const dem_insert_grid *g, const dem_store *s, const double x[3],
                             double rad);
void dem_insert_grid_free(dem_insert_grid *g);

#endif
