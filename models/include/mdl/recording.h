/* mdl/recording.h: test-rig recordings in the `elevsim-measurement v1` CSV format
 * (docs/calibrate.md, "Recordings"): a header of `# key: value` lines, one line of column names
 * `quantity_unit`, then rows. Reading validates everything before anything is returned: a bad
 * file gives MDL_E_INPUT naming file, line and column, and no recording (nothing half-read).
 *
 * Object model (docs/style.md §1): mdl_recording_open reads and owns a recording; getters borrow
 * from it; mdl_recording_close frees it. Missing samples (empty fields) are NaN. */
#ifndef ELEVSIM_MDL_RECORDING_H
#define ELEVSIM_MDL_RECORDING_H

#include <stddef.h>
#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MDL_REC_MAX_OVERRIDES 32
#define MDL_REC_MAX_COLS 16
/* Longest time span of a recording [s]: a replay steps through all of it. */
#define MDL_REC_MAX_SPAN_S 86400

/* Column kinds: time, inputs (what the rig imposed), outputs (what it measured). */
typedef enum { MDL_REC_TIME = 0, MDL_REC_INPUT = 1, MDL_REC_OUTPUT = 2 } mdl_rec_kind;

/* The header of a recording (a plain value struct: filled by the reader, or by the caller for
 * mdl_recording_write). Keys the header does not give keep the machine sheet's default: empty
 * strings, boot_fill_particles = 0, filling "none". */
typedef struct {
    char machine[128];     /* required: a machine name or path (mdl_machine_path) */
    char material[128];    /* "" = the machine's default material */
    char filling[32];      /* none | direct-flow | scooping | bucket-discharge */
    long boot_fill_particles;
    char note[256];
    /* every other key: an override of a machine or run parameter by its flat name with the
     * unit in it (mdl_machine_override), and the header line it came from (0 when written) */
    int n_overrides;
    char override_key[MDL_REC_MAX_OVERRIDES][64];
    double override_value[MDL_REC_MAX_OVERRIDES];
    int override_line[MDL_REC_MAX_OVERRIDES];
} mdl_recording_header;

typedef struct mdl_recording mdl_recording;

/* Read and validate the CSV recording at path. Checks: first line `# elevsim-measurement v1`,
 * known header keys (machine required; overrides must be flat parameter names known to
 * mdl_machine_override and numeric), known column names with the right unit, time_s present,
 * at least one input and one output, the same field count on every row, numbers that parse
 * completely and are finite, time never missing and strictly increasing, at least two rows,
 * a span of at most MDL_REC_MAX_SPAN_S, at least one sample in every column.
 * MDL_OK; MDL_E_IO (file cannot be read); MDL_E_INPUT with "file:line:column: ..." (column is
 * the 1-based field number, with its name); MDL_E_NOMEM. On failure *out is NULL. */
int mdl_recording_open(mdl_ctx *ctx, const char *path, mdl_recording **out);
/* Check the inputs against the machine the header names (with the header's overrides applied):
 * vfd_frequency_Hz within the converter's [vfd.f_min_Hz, f_max_Hz], feed rate and take-up
 * force >= 0. MDL_E_INPUT with "file:line:column (name): value outside ..." for the first
 * sample outside; the machine's own errors as mdl_machine_load gives them. */
int mdl_recording_check_machine(mdl_ctx *ctx, const mdl_recording *rec);
/* Free a recording (NULL-safe); sets *rec = NULL. */
void mdl_recording_close(mdl_recording **rec);

/* The header (borrowed; valid until close). */
const mdl_recording_header *mdl_recording_get_header(const mdl_recording *rec);
/* The path it was read from (borrowed). */
const char *mdl_recording_get_path(const mdl_recording *rec);
/* Number of rows (samples). */
size_t mdl_recording_get_n_rows(const mdl_recording *rec);
/* Number of columns and the name of column i (0-based; time_s included), NULL if out of range. */
int mdl_recording_get_n_cols(const mdl_recording *rec);
const char *mdl_recording_get_col_name(const mdl_recording *rec, int i);
/* The samples of column `name` (n_rows values, NaN where missing; borrowed), or NULL when the
 * recording has no such column. */
const double *mdl_recording_get_column(const mdl_recording *rec, const char *name);

/* Kind of a column name known to the format: MDL_REC_TIME/INPUT/OUTPUT, or -1 when the name is
 * not a column of the format. */
int mdl_recording_col_kind(const char *name);
/* The known column names of the format (NULL-terminated, fixed order). */
const char *const *mdl_recording_col_names(void);

/* Write a recording: header h, ncol columns named names[] (the first must be time_s), nrow rows
 * of column-major data cols[c][r] (NaN is written as an empty field). Values are written with
 * 9 significant digits unless the column's `digits` entry (may be NULL) gives the decimals to
 * round to (quantisation of a sensor). The file is validated as mdl_recording_open would before
 * it is written. MDL_OK, MDL_E_INPUT, MDL_E_IO. */
int mdl_recording_write(mdl_ctx *ctx, const char *path, const mdl_recording_header *h, int ncol,
                        const char *const *names, size_t nrow, const double *const *cols,
                        const int *digits);

#ifdef __cplusplus
}
#endif
#endif
