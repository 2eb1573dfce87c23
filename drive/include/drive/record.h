/* drive/record.h: time-series recording of a drive run - HDF5 (datasets named with their unit,
 * written to <file>.tmp and renamed on close, so nothing half-written is left under the name)
 * and CSV in the columns of the elevsim-measurement v1 format. */
#ifndef ELEVSIM_DRIVE_RECORD_H
#define ELEVSIM_DRIVE_RECORD_H

#include <drive/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct drive_record drive_record;

/* Create an in-memory recorder for ctx's layout (node count). *out owns its buffers. */
int drive_record_create(const drive_ctx *ctx, drive_record **out);
/* Free (NULL-safe); sets *rec = NULL. */
void drive_record_free(drive_record **rec);
/* Append one sample of ctx's current outputs and tension profile. */
int drive_record_sample(drive_record *rec, drive_ctx *ctx);
/* Number of samples and access to one channel by index (see drive_record_channel_name). */
size_t drive_record_len(const drive_record *rec);
int drive_record_n_channels(void);
const char *drive_record_channel_name(int ch);
const double *drive_record_channel(const drive_record *rec, int ch);
/* Tension profile of sample i (n_nodes values, N) and the node path positions (m). */
const double *drive_record_tension(const drive_record *rec, size_t i);
const double *drive_record_tension_s(const drive_record *rec, size_t i);
/* Write all samples to an HDF5 file (path.tmp, then rename). DRIVE_E_IO with the path. The
 * header lines `attrs` (key=value, may be NULL) are stored as root attributes. */
int drive_record_write_h5(const drive_record *rec, const char *path, char *err, size_t errlen);
/* Write a CSV in elevsim-measurement v1 columns; machine: the `# machine:` header line, the
 * name or path of the machine file the recording belongs to (NULL: "unknown", which no replay
 * accepts); header_extra: extra "# key: value" lines (may be NULL). Written atomically as the
 * HDF5 file. */
int drive_record_write_csv(const drive_record *rec, const char *path, const char *machine,
                           const char *header_extra, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
