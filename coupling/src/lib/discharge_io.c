/* HDF5 export of the discharge speed field (cpl/discharge.h), for comparison with PIV data:
 * one file, datasets named with their units, written to path.tmp and renamed (atomic), and an
 * XDMF sidecar for ParaView: one grid per bucket angle (the angle in degrees as the grid's Time,
 * so the time slider steps through the angles), a one-cell-thick 3DCoRectMesh in the x-z plane
 * whose cells carry speed_m_s, vx_m_s, vz_m_s and samples of that angle from the groups
 * angle_NNN, which repeat each angle's slice of the [angle][z][x] datasets (ParaView's Xdmf3
 * readers give no values for HyperSlab items, so the XDMF refers to whole datasets). */
#include <cpl/discharge.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>
#include "atomic_file.h"
#include "xdmf_text.h"

static int ds(hid_t f, const char *name, hid_t type, int rank, const hsize_t *dims,
              const void *data)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    if (sp < 0) return -1;
    hid_t d = H5Dcreate2(f, name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t e = d < 0 ? -1 : H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    return e < 0 || d < 0 ? -1 : 0;
}

static void cells(FILE *o, const char *h5, const char *ds, int j, int nz, int nx,
                  const char *type, int prec)
{
    fprintf(o, "        <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
               "          <DataItem Dimensions=\"%d 1 %d\" NumberType=\"%s\" Precision=\"%d\" "
               "Format=\"HDF\">", ds, nz, nx, type, prec);
    xdmf_text_escaped(o, h5);
    fprintf(o, ":/angle_%03d/%s</DataItem>\n        </Attribute>\n", j, ds);
}

/* <path without .h5>.xdmf beside the HDF5 file written to `path`. */
static int write_field_xdmf(const char *path, const cpl_discharge_field *F)
{
    const cpl_discharge_field_spec *s = F->spec;
    const int na = s->n_angles, nz = F->nz, nx = F->nx;
    char xp[4200], tmp[4210];
    size_t n = strlen(path);
    if (n > 3 && !strcmp(path + n - 3, ".h5")) n -= 3;
    snprintf(xp, sizeof xp, "%.*s.xdmf", (int)n, path);
    snprintf(tmp, sizeof tmp, "%s.tmp", xp);
    const char *sl = strrchr(path, '/'), *h5 = sl ? sl + 1 : path;
    FILE *o = fopen(tmp, "w");
    if (!o) return CPL_E_IO;
    xdmf_text_begin(o, "discharge_field", "Temporal");
    for (int j = 0; j < na; j++) {
        const double a = s->angle0_deg + j * s->angle_step_deg, c = s->cell_m;
        fprintf(o, "      <Grid Name=\"angle %.6g deg\" GridType=\"Uniform\">\n"
                   "        <Time Value=\"%.17g\"/>\n"
                   "        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"%d 2 %d\"/>\n"
                   "        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
                   "          <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
                   "Format=\"XML\">%.17g %.17g %.17g</DataItem>\n"
                   "          <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
                   "Format=\"XML\">%.17g %.17g %.17g</DataItem>\n"
                   "        </Geometry>\n",
                a, a, nz + 1, nx + 1, s->z0_m, -0.5 * c, s->x0_m, c, c, c);
        cells(o, h5, "speed_m_s", j, nz, nx, "Float", 8);
        cells(o, h5, "vx_m_s", j, nz, nx, "Float", 8);
        cells(o, h5, "vz_m_s", j, nz, nx, "Float", 8);
        cells(o, h5, "samples", j, nz, nx, "Int", (int)sizeof(long));
        fprintf(o, "      </Grid>\n");
    }
    xdmf_text_end(o);
    const int bad = ferror(o);
    if (fclose(o) || bad || atomic_file_commit(tmp, xp, NULL, 0)) {
        remove(tmp);
        return CPL_E_IO;
    }
    return CPL_OK;
}

int cpl_discharge_write_field_h5(cpl_discharge *o, const char *path)
{
    cpl_discharge_field F;
    if (!o || !path || cpl_discharge_get_field(o, &F)) return CPL_E_INPUT;
    const cpl_discharge_field_spec *s = F.spec;
    const int na = s->n_angles, nw = s->n_windows;
    double *ang = malloc((size_t)na * sizeof *ang), *xs = malloc((size_t)F.nx * sizeof *xs);
    double *zs = malloc((size_t)F.nz * sizeof *zs);
    char *names = calloc((size_t)(nw ? nw : 1), 16);
    if (!ang || !xs || !zs || !names) {
        free(ang), free(xs), free(zs), free(names);
        return CPL_E_NOMEM;
    }
    for (int j = 0; j < na; j++) ang[j] = s->angle0_deg + j * s->angle_step_deg;
    for (int i = 0; i < F.nx; i++) xs[i] = s->x0_m + (i + 0.5) * s->cell_m;
    for (int i = 0; i < F.nz; i++) zs[i] = s->z0_m + (i + 0.5) * s->cell_m;
    for (int w = 0; w < nw; w++) memcpy(names + 16 * w, s->window_name[w], 16);
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    int bad = 0;
    hid_t f;
    H5E_BEGIN_TRY { f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT); }
    H5E_END_TRY;
    if (f < 0) bad = 1;
    else {
        H5E_BEGIN_TRY {
            const hsize_t d3[3] = {(hsize_t)na, (hsize_t)F.nz, (hsize_t)F.nx};
            const hsize_t da = (hsize_t)na, dx = (hsize_t)F.nx, dz = (hsize_t)F.nz;
            bad |= ds(f, "angle_deg", H5T_NATIVE_DOUBLE, 1, &da, ang);
            bad |= ds(f, "x_m", H5T_NATIVE_DOUBLE, 1, &dx, xs);
            bad |= ds(f, "z_m", H5T_NATIVE_DOUBLE, 1, &dz, zs);
            bad |= ds(f, "speed_m_s", H5T_NATIVE_DOUBLE, 3, d3, F.speed_m_s);
            bad |= ds(f, "vx_m_s", H5T_NATIVE_DOUBLE, 3, d3, F.vx_m_s);
            bad |= ds(f, "vz_m_s", H5T_NATIVE_DOUBLE, 3, d3, F.vz_m_s);
            bad |= ds(f, "samples", H5T_NATIVE_LONG, 3, d3, F.samples);
            bad |= ds(f, "frames", H5T_NATIVE_LONG, 1, &da, F.frames);
            const size_t sl = (size_t)F.nz * (size_t)F.nx;
            const hsize_t d2s[2] = {(hsize_t)F.nz, (hsize_t)F.nx};
            for (int j = 0; j < na && !bad; j++) {
                char g[32];
                snprintf(g, sizeof g, "angle_%03d", j);
                hid_t gr = H5Gcreate2(f, g, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
                bad |= gr < 0;
                if (gr < 0) break;
                bad |= ds(gr, "speed_m_s", H5T_NATIVE_DOUBLE, 2, d2s, F.speed_m_s + j * sl);
                bad |= ds(gr, "vx_m_s", H5T_NATIVE_DOUBLE, 2, d2s, F.vx_m_s + j * sl);
                bad |= ds(gr, "vz_m_s", H5T_NATIVE_DOUBLE, 2, d2s, F.vz_m_s + j * sl);
                bad |= ds(gr, "samples", H5T_NATIVE_LONG, 2, d2s, F.samples + j * sl);
                H5Gclose(gr);
            }
            if (nw > 0) {
                const hsize_t dw = (hsize_t)nw, d2[2] = {(hsize_t)nw, 4};
                const hsize_t daw[2] = {(hsize_t)na, (hsize_t)nw};
                hid_t st = H5Tcopy(H5T_C_S1);
                H5Tset_size(st, 16);
                bad |= ds(f, "window_names", st, 1, &dw, names);
                H5Tclose(st);
                bad |= ds(f, "window_bounds_m", H5T_NATIVE_DOUBLE, 2, d2, s->window_m);
                bad |= ds(f, "window_speed_m_s", H5T_NATIVE_DOUBLE, 2, daw, F.window_speed_m_s);
                bad |= ds(f, "window_samples", H5T_NATIVE_LONG, 2, daw, F.window_samples);
            }
        }
        H5E_END_TRY;
        if (H5Fclose(f) < 0) bad = 1;
    }
    free(ang), free(xs), free(zs), free(names);
    if (bad || atomic_file_commit(tmp, path, NULL, 0)) {
        remove(tmp);
        return CPL_E_IO;
    }
    return write_field_xdmf(path, &F);
}
