/* The insertion grid (grid.h). */
#include <math.h>
#include <stdlib.h>

#include "grid.h"

static int grid_cell(const dem_insert_grid *g, const double x[3], int c[3])
{
    for (int a = 0; a < 3; a++) {
        double q = floor((x[a] - g->lo[a]) / g->cell);
        if (q < 0 || q >= g->nc[a]) return 0;
        c[a] = (int)q;
    }
    return 1;
}

static size_t grid_index(const dem_insert_grid *g, const int c[3])
{
    return ((size_t)c[2] * (size_t)g->nc[1] + (size_t)c[1]) * (size_t)g->nc[0] + (size_t)c[0];
}

/* Make room for store index k in next[] (geometric growth: insertion may allocate). */
int dem_insert_grid_reserve(dem_insert_grid *g, size_t n)
{
    if (n <= g->cap_next) return DEM_OK;
    size_t nc = g->cap_next ? g->cap_next : 1024;
    while (nc < n) nc *= 2;
    long *p = realloc(g->next, nc * sizeof *p);
    if (!p) return DEM_E_NOMEM;
    g->next = p;
    g->cap_next = nc;
    return DEM_OK;
}

void dem_insert_grid_add(dem_insert_grid *g, const dem_store *s, size_t k)
{
    const double x[3] = {s->x[k], s->y[k], s->z[k]};
    int c[3];
    if (!grid_cell(g, x, c)) return;
    size_t q = grid_index(g, c);
    g->next[k] = g->head[q];
    g->head[q] = (long)k;
}

int dem_insert_grid_build(dem_insert_grid *g, const dem_store *s, const double lo[3],
                          const double hi[3], double reach, size_t n_extra)
{
    /* A large region holding few particles must not clear a huge grid at every insertion:
     * size the grid by the particles it will hold (~1 per cell at most 8 cells each), growing
     * the cell edge beyond `reach` -- which only puts more particles in the 27 cells searched. */
    size_t n_in = 0;
    for (size_t k = 0; k < s->n; k++)
        n_in += s->x[k] >= lo[0] - reach && s->x[k] <= hi[0] + reach && s->y[k] >= lo[1] - reach &&
                s->y[k] <= hi[1] + reach && s->z[k] >= lo[2] - reach && s->z[k] <= hi[2] + reach;
    const size_t target = 8 * (n_in + n_extra) > 4096 ? 8 * (n_in + n_extra) : 4096;
    double cell = reach;
    for (;;) {
        double ncell = 1;
        for (int a = 0; a < 3; a++) ncell *= floor((hi[a] - lo[a] + 2.0 * reach) / cell) + 1;
        if (ncell <= (double)target) break;
        cell *= 1.25;
    }
    g->ncell = 1;
    for (int a = 0; a < 3; a++) {
        g->lo[a] = lo[a] - reach;
        g->nc[a] = (int)floor((hi[a] - lo[a] + 2.0 * reach) / cell) + 1;
        g->ncell *= (size_t)g->nc[a];
    }
    g->cell = cell;
    if (g->ncell > g->cap_cells) {
        long *h = realloc(g->head, g->ncell * sizeof *h);
        if (!h) return DEM_E_NOMEM;
        g->head = h;
        g->cap_cells = g->ncell;
    }
    for (size_t q = 0; q < g->ncell; q++) g->head[q] = -1;
    if (dem_insert_grid_reserve(g, s->n + n_extra + 1)) return DEM_E_NOMEM;
    for (size_t k = 0; k < s->n; k++) dem_insert_grid_add(g, s, k);
    return DEM_OK;
}

/* 1 if a sphere (x, rad) overlaps a particle in the grid. */
int dem_insert_grid_overlaps(const dem_insert_grid *g, const dem_store *s, const double x[3],
                             double rad)
{
    int c[3];
    for (int a = 0; a < 3; a++) c[a] = (int)floor((x[a] - g->lo[a]) / g->cell);
    for (int dz = -1; dz <= 1; dz++) {
        int z = c[2] + dz;
        if (z < 0 || z >= g->nc[2]) continue;
        for (int dy = -1; dy <= 1; dy++) {
            int y = c[1] + dy;
            if (y < 0 || y >= g->nc[1]) continue;
            for (int dx = -1; dx <= 1; dx++) {
                int xx = c[0] + dx;
                if (xx < 0 || xx >= g->nc[0]) continue;
                const int cc[3] = {xx, y, z};
                for (long k = g->head[grid_index(g, cc)]; k >= 0; k = g->next[k]) {
                    const double ddx = s->x[k] - x[0], ddy = s->y[k] - x[1], ddz = s->z[k] - x[2];
                    const double rr = s->r[k] + rad;
                    if (ddx * ddx + ddy * ddy + ddz * ddz < rr * rr) return 1;
                }
            }
        }
    }
    return 0;
}

void dem_insert_grid_free(dem_insert_grid *g)
{
    free(g->head);
    free(g->next);
    g->head = g->next = NULL;
    g->cap_cells = g->cap_next = 0;
}
