/* Recordings in the `elevsim-measurement v1` CSV format (docs/calibrate.md, "Recordings").
 * The reader parses into private buffers and hands out a recording only when the whole file is
 * valid, so a caller never sees a half-read file. */
#include <mdl/recording.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <mdl/cfg.h>
#include <mdl/machine.h>

typedef struct {
    const char *quantity, *unit;
    mdl_rec_kind kind;
} col_def;

/* The format's columns, in the order of the format's table. */
static const col_def cols_known[] = {
    {"time", "s", MDL_REC_TIME},
    {"vfd_frequency", "Hz", MDL_REC_INPUT},
    {"feed_rate", "kg_s", MDL_REC_INPUT},
    {"takeup_force", "N", MDL_REC_INPUT},
    {"motor_power", "W", MDL_REC_OUTPUT},
    {"motor_current", "A", MDL_REC_OUTPUT},
    {"drum_speed", "rpm", MDL_REC_OUTPUT},
    {"belt_speed", "m_s", MDL_REC_OUTPUT},
    {"shaft_torque", "Nm", MDL_REC_OUTPUT},
    {"takeup_position", "m", MDL_REC_OUTPUT},
    {"belt_deflection", "m", MDL_REC_OUTPUT},
    {"bucket_force", "N", MDL_REC_OUTPUT},
    {"discharged_mass", "kg", MDL_REC_OUTPUT},
};
#define NCK (sizeof cols_known / sizeof cols_known[0])

static const char *const col_names[] = {
    "time_s", "vfd_frequency_Hz", "feed_rate_kg_s", "takeup_force_N", "motor_power_W",
    "motor_current_A", "drum_speed_rpm", "belt_speed_m_s", "shaft_torque_Nm", "takeup_position_m",
    "belt_deflection_m", "bucket_force_N", "discharged_mass_kg", NULL};

struct mdl_recording {
    char path[1024];
    mdl_recording_header h;
    int ncol;
    char names[MDL_REC_MAX_COLS][40];
    size_t nrow;
    double *data[MDL_REC_MAX_COLS];
    int *row_line; /* file line of each row, for the checks against the machine */
    int names_line;
};

const char *const *mdl_recording_col_names(void) { return col_names; }

int mdl_recording_col_kind(const char *name)
{
    for (size_t i = 0; col_names[i]; i++)
        if (!strcmp(col_names[i], name)) return (int)cols_known[i].kind;
    return -1;
}

/* Why a column name is rejected: a known quantity with the wrong unit, or unknown. */
static void col_reason(const char *name, char *buf, size_t len)
{
    for (size_t i = 0; i < NCK; i++) {
        size_t q = strlen(cols_known[i].quantity);
        if (!strncmp(name, cols_known[i].quantity, q) && name[q] == '_') {
            snprintf(buf, len, "wrong unit suffix '%s' (want %s_%s)", name + q + 1,
                     cols_known[i].quantity, cols_known[i].unit);
            return;
        }
    }
    snprintf(buf, len, "unknown column (known: time_s, vfd_frequency_Hz, feed_rate_kg_s, "
                       "takeup_force_N, motor_power_W, motor_current_A, drum_speed_rpm, "
                       "belt_speed_m_s, shaft_torque_Nm, takeup_position_m, belt_deflection_m, "
                       "bucket_force_N, discharged_mass_kg)");
}

static char *trim(char *s)
{
    while (*s && isspace((unsigned char)*s)) s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1])) *--e = 0;
    return s;
}

/* A complete, finite number ("" is missing: *missing = 1). 0 on success. */
static int parse_num(const char *s, double *v, int *missing)
{
    while (*s == ' ' || *s == '\t') s++;
    *missing = 0;
    if (!*s) {
        *missing = 1;
        *v = NAN;
        return 0;
    }
    char num[64];
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t')) n--;
    if (n >= sizeof num) return -1; /* no sensor value needs 63 digits */
    memcpy(num, s, n);
    num[n] = '\0';
    if (!mdl_text_is_decimal(num, 0)) return -1; /* strtod would take hex, inf and nan too */
    errno = 0;
    double x = strtod(num, NULL);
    if (errno == ERANGE || !isfinite(x)) return -1;
    *v = x;
    return 0;
}

static int is_machine_key(const char *k)
{
    for (size_t i = 0; i < mdl_machine_n_keys(); i++)
        if (!strcmp(mdl_machine_key(i), k)) return 1;
    return 0;
}

static void rec_free(mdl_recording *r)
{
    if (!r) return;
    for (int c = 0; c < MDL_REC_MAX_COLS; c++) free(r->data[c]);
    free(r->row_line);
    free(r);
}

void mdl_recording_close(mdl_recording **rec)
{
    if (!rec) return;
    rec_free(*rec);
    *rec = NULL;
}

/* Header line "# key: value" (after the version line). */
static int header_line(mdl_ctx *ctx, const char *path, int line, char *s, mdl_recording_header *h,
                       int *have_machine)
{
    char *colon = strchr(s, ':');
    if (!colon)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:1: header line must be '# key: value'", path, line);
    *colon = 0;
    char *key = trim(s), *val = trim(colon + 1);
    if (!*key) return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:1: empty header key", path, line);
    if (!strcmp(key, "machine")) {
        if (!*val || strlen(val) >= sizeof h->machine)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: machine: empty or too long", path, line);
        strcpy(h->machine, val);
        *have_machine = 1;
    } else if (!strcmp(key, "material")) {
        if (strlen(val) >= sizeof h->material)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: material: too long", path, line);
        strcpy(h->material, val);
    } else if (!strcmp(key, "note")) {
        snprintf(h->note, sizeof h->note, "%s", val);
    } else if (!strcmp(key, "filling")) {
        /* the first word; the format's example allows a parenthesised remark after it */
        char w[32] = "";
        sscanf(val, "%31s", w);
        if (strcmp(w, "none") && strcmp(w, "direct-flow") && strcmp(w, "scooping") &&
            strcmp(w, "bucket-discharge"))
            return MDL_FAIL(ctx, MDL_E_INPUT,
                            "%s:%d: filling = '%s': must be none, direct-flow, scooping or "
                            "bucket-discharge", path, line, w);
        strcpy(h->filling, w);
    } else if (!strcmp(key, "boot_fill_particles")) {
        char *end;
        errno = 0;
        long n = strtol(val, &end, 10);
        if (end == val || *trim(end) || errno || n < 0)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: boot_fill_particles = '%s': must be a count >= 0",
                            path, line, val);
        h->boot_fill_particles = n;
    } else {
        if (!is_machine_key(key))
            return MDL_FAIL(ctx, MDL_E_INPUT,
                            "%s:%d: unknown header key '%s' (machine, material, filling, "
                            "boot_fill_particles, note, or a machine parameter such as "
                            "takeup_force_N, belt_EA_N, gear_efficiency)", path, line, key);
        double v;
        int miss;
        if (parse_num(val, &v, &miss) || miss)
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s = '%s': not a number", path, line, key, val);
        for (int i = 0; i < h->n_overrides; i++)
            if (!strcmp(h->override_key[i], key))
                return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: %s given twice (first on line %d)", path,
                                line, key, h->override_line[i]);
        if (h->n_overrides >= MDL_REC_MAX_OVERRIDES || strlen(key) >= sizeof h->override_key[0])
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: too many overrides or key too long", path, line);
        int k = h->n_overrides++;
        strcpy(h->override_key[k], key);
        h->override_value[k] = v;
        h->override_line[k] = line;
    }
    return MDL_OK;
}

/* Read one line of any length into *buf (grown). Returns length, or -1 at end of file. */
static long read_line(FILE *f, char **buf, size_t *cap)
{
    size_t n = 0;
    int c;
    while ((c = fgetc(f)) != EOF) {
        if (n + 2 > *cap) {
            size_t nc = *cap ? 2 * *cap : 256;
            char *b = realloc(*buf, nc);
            if (!b) return -2;
            *buf = b;
            *cap = nc;
        }
        if (c == '\n') break;
        (*buf)[n++] = (char)c;
    }
    if (c == EOF && n == 0) return -1;
    if (n > 0 && (*buf)[n - 1] == '\r') n--;
    (*buf)[n] = 0;
    return (long)n;
}

int mdl_recording_open(mdl_ctx *ctx, const char *path, mdl_recording **out)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    if (!f) return MDL_FAIL(ctx, MDL_E_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        return MDL_FAIL(ctx, MDL_E_IO, "%s: is a directory, not a recording", path);
    }
    mdl_recording *r = calloc(1, sizeof *r);
    char *buf = NULL;
    size_t cap = 0, rcap = 0;
    int rc = MDL_OK, line = 0, have_machine = 0;
    if (!r) {
        fclose(f);
        return MDL_FAIL(ctx, MDL_E_NOMEM, "%s: out of memory", path);
    }
    snprintf(r->path, sizeof r->path, "%s", path);
    strcpy(r->h.filling, "none");
    long n;
    /* version line */
    n = read_line(f, &buf, &cap);
    line = 1;
    /* a UTF-8 byte-order mark is accepted, as by the YAML readers */
    if (n >= 3 && !memcmp(buf, "\xEF\xBB\xBF", 3)) memmove(buf, buf + 3, (size_t)n - 2);
    if (n < 0 || strcmp(trim(buf), "# elevsim-measurement v1")) {
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:1:1: first line must be '# elevsim-measurement v1'", path);
        goto done;
    }
    /* header, then the column names */
    for (;;) {
        n = read_line(f, &buf, &cap);
        line++;
        if (n == -2) { rc = MDL_FAIL(ctx, MDL_E_NOMEM, "%s: out of memory", path); goto done; }
        if (n < 0) { rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: no column-name line", path, line); goto done; }
        char *s = trim(buf);
        if (!*s) continue;
        if (*s != '#') break;
        rc = header_line(ctx, path, line, s + 1, &r->h, &have_machine);
        if (rc) goto done;
    }
    if (!have_machine) {
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: header has no 'machine' key (required)", path, line);
        goto done;
    }
    {
        int nin = 0, nout = 0;
        r->names_line = line;
        char *s = buf, *tok;
        int c = 0;
        for (;;) {
            tok = s;
            char *comma = strchr(s, ',');
            if (comma) *comma = 0;
            tok = trim(tok);
            if (c >= MDL_REC_MAX_COLS) {
                rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d: more than %d columns", path, line, c + 1,
                              MDL_REC_MAX_COLS);
                goto done;
            }
            int kind = mdl_recording_col_kind(tok);
            if (kind < 0) {
                char why[400];
                col_reason(tok, why, sizeof why);
                rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d: column '%s': %s", path, line, c + 1, tok, why);
                goto done;
            }
            for (int k = 0; k < c; k++)
                if (!strcmp(r->names[k], tok)) {
                    rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d: column '%s' given twice", path, line,
                                  c + 1, tok);
                    goto done;
                }
            if (kind == MDL_REC_TIME && c != 0) {
                rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d: time_s must be the first column", path, line, c + 1);
                goto done;
            }
            nin += kind == MDL_REC_INPUT;
            nout += kind == MDL_REC_OUTPUT;
            strcpy(r->names[c++], tok);
            if (!comma) break;
            s = comma + 1;
        }
        r->ncol = c;
        if (strcmp(r->names[0], "time_s")) {
            rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:1: the first column must be time_s", path, line);
            goto done;
        }
        if (!nin || !nout) {
            rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: need at least one input and one output column "
                          "(have %d inputs, %d outputs)", path, line, nin, nout);
            goto done;
        }
    }
    /* rows */
    for (;;) {
        n = read_line(f, &buf, &cap);
        line++;
        if (n == -2) { rc = MDL_FAIL(ctx, MDL_E_NOMEM, "%s: out of memory", path); goto done; }
        if (n < 0) break;
        char *s = buf;
        if (!*trim(s)) continue;
        if (r->nrow == rcap) {
            size_t nc = rcap ? 2 * rcap : 1024;
            for (int c = 0; c < r->ncol; c++) {
                double *d = realloc(r->data[c], nc * sizeof *d);
                if (!d) { rc = MDL_FAIL(ctx, MDL_E_NOMEM, "%s: out of memory", path); goto done; }
                r->data[c] = d;
            }
            int *rl = realloc(r->row_line, nc * sizeof *rl);
            if (!rl) { rc = MDL_FAIL(ctx, MDL_E_NOMEM, "%s: out of memory", path); goto done; }
            r->row_line = rl;
            rcap = nc;
        }
        int c = 0;
        for (;;) {
            char *comma = strchr(s, ',');
            if (comma) *comma = 0;
            if (c >= r->ncol) {
                rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d: more fields than the %d columns", path,
                              line, c + 1, r->ncol);
                goto done;
            }
            double v;
            int miss;
            if (parse_num(s, &v, &miss)) {
                const char *txt = trim(s);
                rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d (%s): bad number '%.40s%s'", path, line,
                              c + 1, r->names[c], txt, strlen(txt) > 40 ? "..." : "");
                goto done;
            }
            if (c == 0) {
                if (miss) {
                    rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:1 (time_s): time missing", path, line);
                    goto done;
                }
                if (r->nrow > 0 && !(v > r->data[0][r->nrow - 1])) {
                    rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:1 (time_s): time %.9g not after %.9g "
                                  "(must increase strictly)", path, line, v, r->data[0][r->nrow - 1]);
                    goto done;
                }
            }
            r->data[c][r->nrow] = v;
            c++;
            if (!comma) break;
            s = comma + 1;
        }
        if (c < r->ncol) {
            rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d (%s): row has %d fields, want %d (missing "
                          "samples are empty fields)", path, line, c + 1, r->names[c], c, r->ncol);
            goto done;
        }
        r->row_line[r->nrow++] = line;
    }
    if (r->nrow < 2) {
        rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d: fewer than two rows", path, line);
        goto done;
    }
    /* A replay steps through the whole span at the model's step: a span of 1e9 s would run
     * for ever. */
    {
        const double t0 = r->data[0][0], t1 = r->data[0][r->nrow - 1];
        if (t1 - t0 > MDL_REC_MAX_SPAN_S) {
            rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:1 (time_s): the recording spans %.9g s (%.9g to "
                          "%.9g s), more than %g s (24 h)", path, r->row_line[r->nrow - 1],
                          t1 - t0, t0, t1, (double)MDL_REC_MAX_SPAN_S);
            goto done;
        }
    }
    /* A column without one sample gives no residual: its statistics would be NaN and read as
     * a fit. */
    for (int c = 1; c < r->ncol; c++) {
        size_t k = 0;
        while (k < r->nrow && isnan(r->data[c][k])) k++;
        if (k == r->nrow) {
            rc = MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d: column '%s' has no samples (every field "
                          "empty): remove it or give its values", path, r->names_line, c + 1,
                          r->names[c]);
            goto done;
        }
    }
done:
    free(buf);
    fclose(f);
    if (rc) rec_free(r);
    else *out = r;
    return rc;
}

int mdl_recording_check_machine(mdl_ctx *ctx, const mdl_recording *rec)
{
    char mpath[4096], where[1100];
    drive_params p;
    int rc = mdl_machine_path(ctx, rec->h.machine, mpath, sizeof mpath);
    if (!rc) rc = mdl_machine_load(ctx, mpath, &p);
    for (int i = 0; !rc && i < rec->h.n_overrides; i++) {
        snprintf(where, sizeof where, "%s:%d", rec->path, rec->h.override_line[i]);
        rc = mdl_machine_override(ctx, &p, rec->h.override_key[i], rec->h.override_value[i],
                                  where);
    }
    if (rc) return rc;
    /* what the machine can be given: the converter's range and non-negative feed and force */
    const struct {
        const char *col, *what;
        double lo, hi;
    } lim[] = {{"vfd_frequency_Hz", "the converter's range vfd.f_min_Hz..f_max_Hz", p.vfd_f_min_Hz,
                p.vfd_f_max_Hz},
               {"feed_rate_kg_s", "a feed rate >= 0", 0, INFINITY},
               {"takeup_force_N", "a take-up force >= 0", 0, INFINITY}};
    for (size_t i = 0; i < sizeof lim / sizeof *lim; i++)
        for (int c = 1; c < rec->ncol; c++) {
            if (strcmp(rec->names[c], lim[i].col)) continue;
            for (size_t k = 0; k < rec->nrow; k++) {
                const double v = rec->data[c][k];
                if (!isnan(v) && (v < lim[i].lo || v > lim[i].hi))
                    return MDL_FAIL(ctx, MDL_E_INPUT, "%s:%d:%d (%s): %.9g outside %s [%g, %g] "
                                    "of machine %s", rec->path, rec->row_line[k], c + 1,
                                    lim[i].col, v, lim[i].what, lim[i].lo, lim[i].hi, mpath);
            }
        }
    return MDL_OK;
}

const mdl_recording_header *mdl_recording_get_header(const mdl_recording *rec) { return &rec->h; }
const char *mdl_recording_get_path(const mdl_recording *rec) { return rec->path; }
size_t mdl_recording_get_n_rows(const mdl_recording *rec) { return rec->nrow; }
int mdl_recording_get_n_cols(const mdl_recording *rec) { return rec->ncol; }

const char *mdl_recording_get_col_name(const mdl_recording *rec, int i)
{
    return i >= 0 && i < rec->ncol ? rec->names[i] : NULL;
}

const double *mdl_recording_get_column(const mdl_recording *rec, const char *name)
{
    for (int c = 0; c < rec->ncol; c++)
        if (!strcmp(rec->names[c], name)) return rec->data[c];
    return NULL;
}

int mdl_recording_write(mdl_ctx *ctx, const char *path, const mdl_recording_header *h, int ncol,
                        const char *const *names, size_t nrow, const double *const *cols,
                        const int *digits)
{
    if (!h->machine[0]) return MDL_FAIL(ctx, MDL_E_INPUT, "%s: header has no machine", path);
    if (ncol < 3 || ncol > MDL_REC_MAX_COLS || strcmp(names[0], "time_s"))
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: need time_s first and 2..%d more columns", path,
                        MDL_REC_MAX_COLS - 1);
    int nin = 0, nout = 0;
    for (int c = 0; c < ncol; c++) {
        int k = mdl_recording_col_kind(names[c]);
        if (k < 0 || (k == MDL_REC_TIME && c)) {
            char why[400];
            col_reason(names[c], why, sizeof why);
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s: column %d '%s': %s", path, c + 1, names[c], why);
        }
        nin += k == MDL_REC_INPUT;
        nout += k == MDL_REC_OUTPUT;
    }
    if (!nin || !nout || nrow < 2)
        return MDL_FAIL(ctx, MDL_E_INPUT, "%s: need an input, an output and two rows", path);
    for (size_t r = 0; r < nrow; r++)
        if (!isfinite(cols[0][r]) || (r && !(cols[0][r] > cols[0][r - 1])))
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s: row %zu: time must be finite and increase", path, r);
    for (int i = 0; i < h->n_overrides; i++)
        if (!is_machine_key(h->override_key[i]))
            return MDL_FAIL(ctx, MDL_E_INPUT, "%s: override '%s' is no machine parameter", path,
                            h->override_key[i]);
    FILE *f = fopen(path, "w");
    if (!f) return MDL_FAIL(ctx, MDL_E_IO, "%s: cannot write: %s", path, strerror(errno));
    fprintf(f, "# elevsim-measurement v1\n# machine: %s\n", h->machine);
    if (h->material[0]) fprintf(f, "# material: %s\n", h->material);
    fprintf(f, "# filling: %s\n", h->filling[0] ? h->filling : "none");
    for (int i = 0; i < h->n_overrides; i++)
        fprintf(f, "# %s: %.9g\n", h->override_key[i], h->override_value[i]);
    fprintf(f, "# boot_fill_particles: %ld\n", h->boot_fill_particles);
    if (h->note[0]) fprintf(f, "# note: %s\n", h->note);
    for (int c = 0; c < ncol; c++) fprintf(f, "%s%s", c ? "," : "", names[c]);
    fputc('\n', f);
    for (size_t r = 0; r < nrow; r++) {
        for (int c = 0; c < ncol; c++) {
            double v = cols[c][r];
            if (c) fputc(',', f);
            if (!isfinite(v)) continue; /* missing sample: empty field */
            if (digits && digits[c] >= 0) fprintf(f, "%.*f", digits[c], v);
            else fprintf(f, "%.9g", v);
        }
        fputc('\n', f);
    }
    if (fclose(f)) return MDL_FAIL(ctx, MDL_E_IO, "%s: write failed", path);
    return MDL_OK;
}
