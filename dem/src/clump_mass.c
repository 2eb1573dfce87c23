/* Mass properties of a union of spheres: volume, centre of mass, inertia tensor, principal axes.
 *
 * Why not the sum of the sphere inertias: overlapping members would count the lens-shaped
 * intersections twice (the sum of the spheres overestimates the volume of grit_5x5x8 by 8 %
 * and of a cube8 with r = 0.35 a by 103 %). The union is integrated instead, by columns: on an n x n grid of (x, y) column
 * centres over the union's bounding box, each column meets the members in chords
 * [z_c - s, z_c + s], s = sqrt(r^2 - rho^2); the chords are merged (union along the column) and
 * the moments int dz, int z dz, int z^2 dz of the merged intervals are exact. The remaining
 * error is that of the midpoint rule in x and y over a function with square-root edges at the
 * rims, O(h^1.5) (h the grid step). The estimate reported is the largest relative change of
 * volume and principal moments against the grid at half the resolution, which bounds the
 * error of the fine grid for any convergence order >= 1 (docs/clumps.md gives the figures:
 * default n = 400, rel_error 2e-5 .. 2e-4 for the presets, the true error 3 to 10 times
 * smaller where it is known).
 *
 * Principal axes: eigenvectors of the inertia tensor (GSL, symmetric QR), ascending moments,
 * made right-handed. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>

#include "dem_impl.h"

typedef struct {
    double V, S[3], C[3][3]; /* volume, first moments, second moments int x_a x_b dV */
} moments;

/* Integrate the union on an n x n grid of columns over [lo, hi] in x and y. */
static void integrate(size_t nm, const double (*c)[3], const double *r, const double lo[3],
                      const double hi[3], int n, moments *out)
{
    const double hx = (hi[0] - lo[0]) / n, hy = (hi[1] - lo[1]) / n, dA = hx * hy;
    double V = 0, Sx = 0, Sy = 0, Sz = 0, Cxx = 0, Cyy = 0, Czz = 0, Cxy = 0, Cxz = 0, Cyz = 0;
    double a[DEM_CLUMP_MAX_MEMBERS], b[DEM_CLUMP_MAX_MEMBERS];
    for (int ix = 0; ix < n; ix++) {
        const double x = lo[0] + (ix + 0.5) * hx;
        for (int iy = 0; iy < n; iy++) {
            const double y = lo[1] + (iy + 0.5) * hy;
            int k = 0;
            for (size_t m = 0; m < nm; m++) {
                const double dx = x - c[m][0], dy = y - c[m][1];
                const double q = r[m] * r[m] - dx * dx - dy * dy;
                if (q <= 0) continue;
                const double s = sqrt(q), za = c[m][2] - s, zb = c[m][2] + s;
                /* insertion by start: at most 64 chords */
                int p = k++;
                while (p > 0 && a[p - 1] > za) {
                    a[p] = a[p - 1];
                    b[p] = b[p - 1];
                    p--;
                }
                a[p] = za;
                b[p] = zb;
            }
            if (!k) continue;
            double L0 = 0, L1 = 0, L2 = 0, ca = a[0], cb = b[0];
            for (int p = 1; p <= k; p++) {
                if (p < k && a[p] <= cb) { /* overlapping chord: extend */
                    if (b[p] > cb) cb = b[p];
                    continue;
                }
                L0 += cb - ca;
                L1 += 0.5 * (cb * cb - ca * ca);
                L2 += (cb * cb * cb - ca * ca * ca) / 3.0;
                if (p < k) {
                    ca = a[p];
                    cb = b[p];
                }
            }
            /* the x^2 and y^2 moments get the cell's own spread, h^2/12 per unit length */
            V += L0;
            Sx += x * L0;
            Sy += y * L0;
            Sz += L1;
            Cxx += (x * x + hx * hx / 12.0) * L0;
            Cyy += (y * y + hy * hy / 12.0) * L0;
            Czz += L2;
            Cxy += x * y * L0;
            Cxz += x * L1;
            Cyz += y * L1;
        }
    }
    out->V = V * dA;
    out->S[0] = Sx * dA;
    out->S[1] = Sy * dA;
    out->S[2] = Sz * dA;
    out->C[0][0] = Cxx * dA;
    out->C[1][1] = Cyy * dA;
    out->C[2][2] = Czz * dA;
    out->C[0][1] = out->C[1][0] = Cxy * dA;
    out->C[0][2] = out->C[2][0] = Cxz * dA;
    out->C[1][2] = out->C[2][1] = Cyz * dA;
}

/* Inertia tensor about the centre of mass per unit density, from the moments. */
static void inertia(const moments *mo, double com[3], double J[3][3])
{
    for (int a = 0; a < 3; a++) com[a] = mo->S[a] / mo->V;
    double Cc[3][3];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) Cc[a][b] = mo->C[a][b] - mo->V * com[a] * com[b];
    const double tr = Cc[0][0] + Cc[1][1] + Cc[2][2];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) J[a][b] = (a == b ? tr : 0.0) - Cc[a][b];
}

static int eigen(double J[3][3], double val[3], double vec[3][3])
{
    double data[9];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) data[3 * a + b] = J[a][b];
    gsl_matrix_view mv = gsl_matrix_view_array(data, 3, 3);
    gsl_vector *ev = gsl_vector_alloc(3);
    gsl_matrix *evec = gsl_matrix_alloc(3, 3);
    gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(3);
    int rc = (ev && evec && w) ? gsl_eigen_symmv(&mv.matrix, ev, evec, w) : GSL_ENOMEM;
    if (!rc) rc = gsl_eigen_symmv_sort(ev, evec, GSL_EIGEN_SORT_VAL_ASC);
    if (!rc)
        for (int k = 0; k < 3; k++) {
            val[k] = gsl_vector_get(ev, (size_t)k);
            for (int a = 0; a < 3; a++) vec[k][a] = gsl_matrix_get(evec, (size_t)a, (size_t)k);
        }
    gsl_eigen_symmv_free(w);
    gsl_matrix_free(evec);
    gsl_vector_free(ev);
    return rc ? DEM_E_NOCONV : DEM_OK;
}

int dem_clump_mass_props(size_t n, const double (*c)[3], const double *r, double rho, int grid,
                         dem_clump_props *out)
{
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t m = 0; m < n; m++)
        for (int a = 0; a < 3; a++) {
            if (c[m][a] - r[m] < lo[a]) lo[a] = c[m][a] - r[m];
            if (c[m][a] + r[m] > hi[a]) hi[a] = c[m][a] + r[m];
        }
    if (grid < 16) grid = 400;
    moments fine, coarse;
    integrate(n, c, r, lo, hi, grid, &fine);
    integrate(n, c, r, lo, hi, grid / 2, &coarse);
    double com[3], J[3][3], comc[3], Jc[3][3], val[3], vec[3][3], valc[3], vecc[3][3];
    inertia(&fine, com, J);
    inertia(&coarse, comc, Jc);
    int rc = eigen(J, val, vec);
    if (!rc) rc = eigen(Jc, valc, vecc);
    if (rc) return rc;
    /* right-handed axes: axes[2] = axes[0] x axes[1] */
    const double *e0 = vec[0], *e1 = vec[1];
    const double x[3] = {e0[1] * e1[2] - e0[2] * e1[1], e0[2] * e1[0] - e0[0] * e1[2],
                         e0[0] * e1[1] - e0[1] * e1[0]};
    if (x[0] * vec[2][0] + x[1] * vec[2][1] + x[2] * vec[2][2] < 0)
        for (int a = 0; a < 3; a++) vec[2][a] = -vec[2][a];
    memset(out, 0, sizeof *out);
    out->volume_m3 = fine.V;
    out->mass_kg = rho * fine.V;
    double err = fabs(fine.V - coarse.V) / fine.V;
    for (int k = 0; k < 3; k++) {
        out->com_m[k] = com[k];
        out->inertia_kg_m2[k] = rho * val[k];
        const double e = fabs(val[k] - valc[k]) / val[2];
        if (e > err) err = e;
        for (int a = 0; a < 3; a++) out->axes[k][a] = vec[k][a];
    }
    out->rel_error = err;
    double br = 0;
    for (size_t m = 0; m < n; m++) {
        const double dx = c[m][0] - com[0], dy = c[m][1] - com[1], dz = c[m][2] - com[2];
        const double d = sqrt(dx * dx + dy * dy + dz * dz) + r[m];
        if (d > br) br = d;
    }
    out->bounding_radius_m = br;
    return DEM_OK;
}
