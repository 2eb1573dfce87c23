/* The discharge speed field (the rig's camera raster, cpl/discharge.h) on a case whose answer is
 * known: one sphere riding in a bucket over the head at 0.39 m/s (prescribed rigid path, the
 * coupling fixture). Up to 60 deg gravity holds the sphere against the rear wall (r omega^2 =
 * 1.5 m/s^2 outward against g sin(theta) = 4.9-8.5 m/s^2 inward), so it moves with the bucket and
 * in every angle bin 30-60 deg the mean speed of the cells it visits must be the bucket's rigid
 * speed at the sphere's mean radius in that bin, omega * r (1 %: the sphere rattles in its
 * corner); every frame of a bin puts the
 * sphere in exactly one cell (samples = frames while it is in the raster); the HDF5 export reads
 * back bit-identical, with the documented shapes; the image at 60 deg is taken with the bucket's
 * cavity outline starting at its rear bottom corner on the pitch circle. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <hdf5.h>

#include "lab_bucket.h"
#include "check.h"
#include "lab_casing.h"
#include "../coupling/cpl_fixture.h"

#include <cpl/discharge.h>
#include <dem/particle.h>

int main(void)
{
    fix_opts o = fix_defaults();
    o.v0_m_s = 0.39, o.f_Hz = 20, o.n_particles = 1, o.prescribed = 1, o.fill_bucket = 16;
    cpl_sim *sim = NULL;
    if (fix_sim(&o, &sim)) return 1;
    const double r = 0.125, H = 1.60, w = o.v0_m_s / r;
    const mdl_bucket b = lab_bucket();
    cpl_discharge_geom geo;
    cpl_discharge *ob = NULL;
    const int k = o.fill_bucket;
    mdl_casing cas;
    EXPECT_CODE(lab_casing(&cas), 0, "the lab casing");
    cpl_discharge_geom_default(&b, &cas, r, H, 9.80665, &geo);
    EXPECT_CODE(cpl_discharge_create(&geo, &ob), CPL_OK, "create");
    cpl_discharge_set_buckets(ob, 1, &k);
    cpl_discharge_field_spec fs = cpl_discharge_field_default(r, H);
    fs.bucket = k;
    EXPECT_CODE(cpl_discharge_set_field(ob, &fs), CPL_OK, "field on");
    const double ang[1] = {60};
    cpl_discharge_set_image_angles(ob, 1, ang);
    cpl_discharge_field_spec bad = fs;
    bad.cell_m = 0;
    EXPECT_CODE(cpl_discharge_set_field(ob, &bad), CPL_E_INPUT, "zero cell size refused");
    EXPECT_HAS(cpl_discharge_errmsg(ob), "cell 0 m", "message names the cell size");
    /* follow the sphere's radius from the drum axis while it is in the bucket */
    double rad_sum[4] = {0}, rad_n[4] = {0};
    for (int i = 0; i < 6000 && !cpl_discharge_done(ob); i++) {
        if (cpl_sim_advance_to(sim, cpl_sim_get_time(sim) + 5e-4) || cpl_discharge_observe(ob, sim))
            break;
        dem_particle_view pv;
        dem_particle_get_view(cpl_sim_get_dem(sim), &pv);
        const cpl_discharge_sample *s = NULL;
        size_t ns = 0;
        if (cpl_discharge_count(ob) > 0) cpl_discharge_get_trajectory(ob, 0, &s, &ns);
        const int j = ns ? (int)floor((s[ns - 1].angle_deg - 25) / 10) : -1;
        if (j >= 0 && j < 4 && s[ns - 1].in_bucket_kg > 0)
            rad_sum[j] += hypot(pv.x[0], pv.z[0] - H), rad_n[j]++;
    }
    cpl_discharge_field F;
    EXPECT_CODE(cpl_discharge_get_field(ob, &F), CPL_OK, "field");
    /* angle bins 30..60 deg: the sphere is still in the bucket (it leaves past the top) */
    for (int j = 0; j < 4; j++) {
        const double rr = rad_n[j] > 0 ? rad_sum[j] / rad_n[j] : NAN;
        long samples = 0;
        double sum = 0;
        for (int c = 0; c < F.nx * F.nz; c++) {
            const size_t q = (size_t)j * F.nx * F.nz + c;
            samples += F.samples[q];
            if (F.samples[q]) sum += F.speed_m_s[q] * F.samples[q];
        }
        char what[96];
        snprintf(what, sizeof what, "bin %.0f deg: one sample per frame", fs.angle0_deg + 10 * j);
        EXPECT_TRUE(samples == F.frames[j] && samples > 0, what);
        snprintf(what, sizeof what, "bin %.0f deg: mean speed vs omega r (r = %.4f m)",
                 fs.angle0_deg + 10 * j, rr);
        EXPECT_REL(sum / samples, w * rr, 0.01, what);
    }
    cpl_discharge_image im;
    EXPECT_CODE(cpl_discharge_get_image(ob, 0, &im), CPL_OK, "image");
    EXPECT_TRUE(im.taken && im.n == 1, "image at 60 deg taken with the sphere");
    EXPECT_ABS(hypot(im.outline_m[0], im.outline_m[1] - H), r + b.rear_offset_m, 1e-3,
               "outline starts at the rear bottom corner (pitch circle + rear offset)");
    /* HDF5 round trip */
    const char *path = "discharge_field_io.h5";
    EXPECT_CODE(cpl_discharge_write_field_h5(ob, path), CPL_OK, "write HDF5");
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_TRUE(f >= 0, "HDF5 opens");
    if (f >= 0) {
        hid_t d = H5Dopen2(f, "speed_m_s", H5P_DEFAULT);
        hid_t sp = H5Dget_space(d);
        hsize_t dims[3] = {0, 0, 0};
        H5Sget_simple_extent_dims(sp, dims, NULL);
        EXPECT_TRUE(dims[0] == (hsize_t)fs.n_angles && dims[1] == (hsize_t)F.nz &&
                    dims[2] == (hsize_t)F.nx, "speed_m_s is [angle][z][x]");
        const size_t nc = (size_t)fs.n_angles * F.nz * F.nx;
        double *buf = malloc(nc * sizeof *buf);
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
        size_t same = 0;
        for (size_t c = 0; c < nc; c++)
            same += (isnan(buf[c]) && isnan(F.speed_m_s[c])) || buf[c] == F.speed_m_s[c];
        EXPECT_TRUE(same == nc, "speed field reads back bit-identical");
        free(buf);
        H5Sclose(sp);
        H5Dclose(d);
        H5Fclose(f);
    }
    EXPECT_CODE(cpl_discharge_write_field_csv(ob, "discharge_field_io.csv",
                                              "discharge_field_io_windows.csv"), CPL_OK, "CSV");
    cpl_discharge_free(&ob);
    cpl_sim_free(&sim);
    return check_summary();
}
