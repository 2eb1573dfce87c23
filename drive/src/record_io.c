/* Recording of drive outputs: in-memory samples, written as HDF5 (one dataset per channel, the
 * unit in its name; the tension profile as a 2-D dataset) or as CSV in the elevsim-measurement
 * v1 columns. Both are written to <path>.tmp and renamed: a reader never sees half a file. */
#include "atomic_file.h"
#include "drive_impl.h"

#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

static const struct {
    const char *name;
    size_t off;
} chans[] = {
#define C(f) {#f, offsetof(drive_outputs, f)}
    C(time_s), C(vfd_frequency_Hz), C(vfd_voltage_V), C(power_W), C(current_A), C(power_factor),
    C(motor_torque_N_m), C(motor_speed_rad_s), C(motor_slip), C(head_shaft_torque_N_m),
    C(head_speed_rad_s), C(boot_speed_rad_s), C(belt_speed_m_s), C(tension_tight_N),
    C(tension_slack_N), C(takeup_force_N), C(takeup_travel_m), C(deflection_feed_m),
    C(deflection_max_m), C(head_slip_m_s), C(slip_margin), C(power_meas_W), C(current_meas_A),
    C(drum_speed_meas_rpm),
#undef C
};
#define NCH ((int)(sizeof chans / sizeof chans[0]))

struct drive_record {
    int N;
    size_t n, cap;
    double *ch[NCH];
    double *T, *s; /* n x N */
};

int drive_record_n_channels(void) { return NCH; }
const char *drive_record_channel_name(int c) { return c >= 0 && c < NCH ? chans[c].name : NULL; }

int drive_record_create(const drive_ctx *ctx, drive_record **out)
{
    drive_record *r = calloc(1, sizeof *r);
    if (!r) return DRIVE_E_NOMEM;
    r->N = ctx->N;
    *out = r;
    return DRIVE_OK;
}

void drive_record_free(drive_record **rec)
{
    if (!rec || !*rec) return;
    for (int c = 0; c < NCH; c++) free((*rec)->ch[c]);
    free((*rec)->T);
    free((*rec)->s);
    free(*rec);
    *rec = NULL;
}

int drive_record_sample(drive_record *r, drive_ctx *ctx)
{
    if (r->n == r->cap) {
        size_t cap = r->cap ? 2 * r->cap : 256;
        for (int c = 0; c < NCH; c++) {
            double *p = realloc(r->ch[c], cap * sizeof(double));
            if (!p) return DRIVE_FAIL(ctx, DRIVE_E_NOMEM, "record of %zu samples", cap);
            r->ch[c] = p;
        }
        double *T = realloc(r->T, cap * (size_t)r->N * sizeof(double));
        if (!T) return DRIVE_FAIL(ctx, DRIVE_E_NOMEM, "record of %zu samples", cap);
        r->T = T;
        double *s = realloc(r->s, cap * (size_t)r->N * sizeof(double));
        if (!s) return DRIVE_FAIL(ctx, DRIVE_E_NOMEM, "record of %zu samples", cap);
        r->s = s;
        r->cap = cap;
    }
    drive_outputs o;
    int rc = drive_get_outputs(ctx, &o);
    if (rc) return rc;
    for (int c = 0; c < NCH; c++) r->ch[c][r->n] = *(const double *)((const char *)&o + chans[c].off);
    drive_get_tension(ctx, r->s + r->n * (size_t)r->N, r->T + r->n * (size_t)r->N, NULL);
    r->n++;
    return DRIVE_OK;
}

size_t drive_record_len(const drive_record *r) { return r->n; }
const double *drive_record_channel(const drive_record *r, int c)
{
    return c >= 0 && c < NCH ? r->ch[c] : NULL;
}
const double *drive_record_tension(const drive_record *r, size_t i) { return r->T + i * (size_t)r->N; }
const double *drive_record_tension_s(const drive_record *r, size_t i) { return r->s + i * (size_t)r->N; }

static int ch_index(const char *name)
{
    for (int c = 0; c < NCH; c++)
        if (!strcmp(chans[c].name, name)) return c;
    return -1;
}

int drive_record_write_h5(const drive_record *r, const char *path, char *err, size_t errlen)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    hid_t f = -1;
    int ok = 1;
    H5E_BEGIN_TRY
    {
        f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        if (f < 0) ok = 0;
        hsize_t n = r->n;
        for (int c = 0; ok && c < NCH; c++) {
            hid_t sp = H5Screate_simple(1, &n, NULL);
            hid_t d = H5Dcreate2(f, chans[c].name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT,
                                 H5P_DEFAULT);
            if (d < 0 || (n && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r->ch[c]) < 0))
                ok = 0;
            if (d >= 0) H5Dclose(d);
            H5Sclose(sp);
        }
        hsize_t dims[2] = {r->n, (hsize_t)r->N};
        const char *names[2] = {"tension_along_belt_N", "tension_position_m"};
        const double *data[2] = {r->T, r->s};
        for (int k = 0; ok && k < 2; k++) {
            hid_t sp = H5Screate_simple(2, dims, NULL);
            hid_t d = H5Dcreate2(f, names[k], H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            if (d < 0 || (r->n && H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data[k]) < 0))
                ok = 0;
            if (d >= 0) H5Dclose(d);
            H5Sclose(sp);
        }
        if (f >= 0 && H5Fclose(f) < 0) ok = 0;
    }
    H5E_END_TRY;
    if (!ok || atomic_file_commit(tmp, path, NULL, 0) != 0) {
        remove(tmp);
        if (err) snprintf(err, errlen, "cannot write HDF5 file '%s' (via '%s')", path, tmp);
        return DRIVE_E_IO;
    }
    return DRIVE_OK;
}

int drive_record_write_csv(const drive_record *r, const char *path, const char *machine,
                           const char *header_extra, char *err, size_t errlen)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *fp = fopen(tmp, "w");
    if (!fp) {
        if (err) snprintf(err, errlen, "cannot write '%s': %s", tmp, strerror(errno));
        return DRIVE_E_IO;
    }
    fprintf(fp, "# elevsim-measurement v1\n# machine: %s\n%s", machine ? machine : "unknown",
            header_extra ? header_extra : "");
    fprintf(fp, "time_s,vfd_frequency_Hz,motor_power_W,motor_current_A,drum_speed_rpm,"
                "belt_speed_m_s,shaft_torque_Nm,takeup_position_m,belt_deflection_m\n");
    int it = ch_index("time_s"), f = ch_index("vfd_frequency_Hz"), pw = ch_index("power_meas_W"),
        cu = ch_index("current_meas_A"), sp = ch_index("drum_speed_meas_rpm"),
        bv = ch_index("belt_speed_m_s"), tq = ch_index("head_shaft_torque_N_m"),
        tu = ch_index("takeup_travel_m"), de = ch_index("deflection_feed_m");
    for (size_t i = 0; i < r->n; i++)
        fprintf(fp, "%.6f,%.4f,%.5g,%.5g,%.5g,%.5g,%.5g,%.6g,%.6g\n", r->ch[it][i], r->ch[f][i],
                r->ch[pw][i], r->ch[cu][i], r->ch[sp][i], r->ch[bv][i], r->ch[tq][i], r->ch[tu][i],
                r->ch[de][i]);
    int bad = ferror(fp);
    if (fclose(fp) != 0 || bad || atomic_file_commit(tmp, path, NULL, 0) != 0) {
        remove(tmp);
        if (err) snprintf(err, errlen, "cannot write '%s'", path);
        return DRIVE_E_IO;
    }
    return DRIVE_OK;
}
