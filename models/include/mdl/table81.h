/* mdl/table81.h: Table 8.1 of Gelnar & Zegzulka (2019), the empty validation rig at its converter
 * frequencies (drum speed by laser tachometer, belt speed), with the discharge regime the book
 * observed at each speed (ch. 10). The table is the data file table-8.1.yaml in the data
 * directory (mdl/data.h; docs/analyses.md, "Table 8.1"). */
#ifndef ELEVSIM_MDL_TABLE81_H
#define ELEVSIM_MDL_TABLE81_H

#include <mdl/ctx.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { MDL_TABLE81_MAX_ROWS = 32 };

/* Discharge regimes (book 4.1.1-4.1.3); the same numbers as CPL_REGIME_* of cpl/discharge.h. */
enum { MDL_REGIME_GRAVITY = 1, MDL_REGIME_MIXED = 2, MDL_REGIME_CENTRIFUGAL = 3 };

typedef struct {
    double frequency_Hz;   /* converter frequency */
    double drum_speed_rpm; /* head drum, laser tachometer */
    double belt_speed_m_s; /* the belt speed of that drum speed */
    int regime;            /* MDL_REGIME_*: the discharge the book observed at that speed */
} mdl_table81_row;

/* The rows in the file's order, which is by rising speed. */
typedef struct {
    int n;
    mdl_table81_row row[MDL_TABLE81_MAX_ROWS];
    int n_check;                        /* rows of the default check (check_speeds_m_s) */
    int check_row[MDL_TABLE81_MAX_ROWS]; /* their indices in row[] */
} mdl_table81;

/* Read the table from path (NULL: the shipped table-8.1.yaml in the data directory), with its
 * optional check_speeds_m_s (the rows a quick check runs, one per regime; each must be a row's
 * belt speed within 5 mm/s). MDL_OK, or MDL_E_INPUT / MDL_E_IO naming file, line and key
 * (speeds not rising are refused too). */
int mdl_table81_load(mdl_ctx *ctx, const char *path, mdl_table81 *out);

/* The row whose belt speed is within tol_m_s of v_m_s, or -1. */
int mdl_table81_find_speed(const mdl_table81 *t, double v_m_s, double tol_m_s);

/* The regime the book observed at belt speed v_m_s: that of the nearest measured speed, so a
 * boundary between two regimes lies halfway between the measured speeds either side of it. */
int mdl_table81_regime(const mdl_table81 *t, double v_m_s);

/* The boundary from `regime` to the next one as a belt speed: halfway between the last row of
 * `regime` and the row after it; NaN when there is no such pair of rows. */
double mdl_table81_regime_end(const mdl_table81 *t, int regime);

#ifdef __cplusplus
}
#endif
#endif
