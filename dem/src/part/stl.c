/* STL reader (ASCII and binary) for mesh parts.
 *
 * Binary STL: 80-byte header, little-endian uint32 triangle count n, then n records of 50
 * bytes (normal and three vertices as little-endian float32, 2 attribute bytes). ASCII STL:
 * "solid name", then "facet normal nx ny nz / outer loop / vertex x y z (x3) / endloop /
 * endfacet" blocks, then "endsolid". Detection: a file whose size is exactly 84 + 50 n for the
 * count in its header is binary (some exporters begin binary headers with "solid" too), else a
 * file starting with "solid" is ASCII, else it is a binary file of the wrong size. The stored
 * normals are ignored: the orientation comes from the vertex order (counter-clockwise from
 * outside), which the mesh check requires to be consistent. */
#include <dem/part.h>

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "part/part_impl.h"

static uint32_t le32(const unsigned char *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static double lefloat(const unsigned char *b)
{
    uint32_t u = le32(b);
    float f;
    memcpy(&f, &u, sizeof f);
    return (double)f;
}

typedef struct {
    double *v;   /* 9 per triangle */
    long *line;  /* ASCII: line of the facet */
    size_t n, cap;
} tri_buf;

static int push_tri(tri_buf *b, const double v[9], long line)
{
    if (b->n == b->cap) {
        size_t nc = b->cap ? 2 * b->cap : 256;
        double *nv = realloc(b->v, 9 * nc * sizeof *nv);
        if (!nv) return DEM_E_NOMEM;
        b->v = nv;
        long *nl = realloc(b->line, nc * sizeof *nl);
        if (!nl) return DEM_E_NOMEM;
        b->line = nl;
        b->cap = nc;
    }
    memcpy(b->v + 9 * b->n, v, 9 * sizeof *v);
    b->line[b->n++] = line;
    return DEM_OK;
}

/* ASCII tokeniser: whitespace-separated words with line numbers. A word points into the file's
 * text (which ends in a NUL the reader adds), so a number of any length is parsed whole. */
typedef struct {
    const char *p, *end;
    long line;
    const char *tok;
    size_t len;
    long tok_line;
} lexer;

static int next_tok(lexer *L)
{
    while (L->p < L->end && isspace((unsigned char)*L->p)) {
        if (*L->p == '\n') L->line++;
        L->p++;
    }
    if (L->p >= L->end) return 0;
    L->tok = L->p;
    L->tok_line = L->line;
    while (L->p < L->end && !isspace((unsigned char)*L->p)) L->p++;
    L->len = (size_t)(L->p - L->tok);
    return 1;
}

static int tok_is(const lexer *L, const char *word)
{
    return L->len == strlen(word) && !memcmp(L->tok, word, L->len);
}

/* Length of the word as printed in messages: a hostile file's word can be megabytes long. */
static int tok_shown(const lexer *L) { return L->len > 40 ? 40 : (int)L->len; }

/* A decimal number filling the whole word: [+-] digits [. digits] [(e|E) [+-] digits] (or the
 * mantissa starting with '.'). strtod alone would also take hex floats, "inf" and "nan". */
static int decimal_word(const char *s, size_t len)
{
    const char *p = s, *end = s + len;
    if (p < end && (*p == '+' || *p == '-')) p++;
    size_t mant = 0;
    while (p < end && *p >= '0' && *p <= '9') p++, mant++;
    if (p < end && *p == '.') {
        p++;
        while (p < end && *p >= '0' && *p <= '9') p++, mant++;
    }
    if (!mant) return 0;
    if (p < end && (*p == 'e' || *p == 'E')) {
        p++;
        if (p < end && (*p == '+' || *p == '-')) p++;
        size_t ex = 0;
        while (p < end && *p >= '0' && *p <= '9') p++, ex++;
        if (!ex) return 0;
    }
    return p == end;
}

static int non_finite_word(const char *s, size_t len)
{
    if (len && (*s == '+' || *s == '-')) s++, len--;
    return (len == 3 && (!strncasecmp(s, "nan", 3) || !strncasecmp(s, "inf", 3))) ||
           (len == 8 && !strncasecmp(s, "infinity", 8));
}

static void skip_line(lexer *L)
{
    while (L->p < L->end && *L->p != '\n') L->p++;
}

static int parse_ascii(dem_ctx *ctx, const char *path, const char *data, size_t size, double scale,
                       tri_buf *b)
{
    lexer L = {.p = data, .end = data + size, .line = 1};
    int in_solid = 0;
    while (next_tok(&L)) {
        if (!in_solid) {
            if (!tok_is(&L, "solid"))
                return DEM_FAIL(ctx, DEM_E_INPUT, "%s:%ld: expected 'solid', found '%.*s'", path,
                                L.tok_line, tok_shown(&L), L.tok);
            skip_line(&L); /* the solid's name */
            in_solid = 1;
            continue;
        }
        if (tok_is(&L, "endsolid")) {
            skip_line(&L);
            in_solid = 0;
            continue;
        }
        const size_t t = b->n;
        const long fline = L.tok_line;
        if (!tok_is(&L, "facet"))
            return DEM_FAIL(ctx, DEM_E_INPUT,
                            "%s:%ld: triangle %zu: expected 'facet' or 'endsolid', found '%.*s'",
                            path, L.tok_line, t, tok_shown(&L), L.tok);
        static const char *const seq[] = {"normal", "#", "#", "#", "outer", "loop",
                                          "vertex", "#", "#", "#", "vertex", "#",
                                          "#", "#", "vertex", "#", "#", "#",
                                          "endloop", "endfacet"};
        double v[9];
        int nv = 0;
        for (size_t k = 0; k < sizeof seq / sizeof seq[0]; k++) {
            /* the file ending, or ending inside a word, is a truncated file */
            if (!next_tok(&L) || (L.p >= L.end && seq[k][0] != '#' && !tok_is(&L, seq[k])))
                return DEM_FAIL(ctx, DEM_E_INPUT,
                                "%s:%ld: triangle %zu: file ends inside the facet (truncated)",
                                path, L.line, t);
            if (seq[k][0] == '#') {
                char *e = NULL;
                /* the text ends in a NUL and the word in a blank or that NUL: strtod stops
                 * there at the latest. NaN and inf words are read as such for the mesh check,
                 * which names them "not finite" with the triangle. */
                const int ok = decimal_word(L.tok, L.len) || non_finite_word(L.tok, L.len);
                double x = ok ? strtod(L.tok, &e) : 0;
                if (!ok || e != L.tok + L.len)
                    return DEM_FAIL(ctx, DEM_E_INPUT,
                                    "%s:%ld: triangle %zu: '%.*s%s' is not a number", path,
                                    L.tok_line, t, tok_shown(&L), L.tok,
                                    L.len > 40 ? "..." : "");
                if (k >= 6) v[nv++] = x * scale; /* the three before are the normal */
            } else if (!tok_is(&L, seq[k])) {
                return DEM_FAIL(ctx, DEM_E_INPUT,
                                "%s:%ld: triangle %zu: expected '%s', found '%.*s'", path,
                                L.tok_line, t, seq[k], tok_shown(&L), L.tok);
            }
        }
        if (push_tri(b, v, fline)) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    }
    if (in_solid && b->n == 0)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s:%ld: file ends before 'endsolid' (truncated)",
                        path, L.line);
    if (in_solid)
        return DEM_FAIL(ctx, DEM_E_INPUT,
                        "%s:%ld: after triangle %zu: file ends before 'endsolid' (truncated)",
                        path, L.line, b->n - 1);
    return DEM_OK;
}

static int parse_binary(dem_ctx *ctx, const char *path, const unsigned char *d, size_t size,
                        double scale, tri_buf *b)
{
    if (size < 84)
        return DEM_FAIL(ctx, DEM_E_INPUT,
                        "%s: truncated: %zu bytes, shorter than the 84-byte binary STL header "
                        "(and not ASCII: no 'solid')", path, size);
    const uint32_t n = le32(d + 80);
    const size_t need = 84 + 50 * (size_t)n;
    if (size < need)
        return DEM_FAIL(ctx, DEM_E_INPUT,
                        "%s: triangle %zu: truncated binary STL (header: %u triangles = %zu bytes, "
                        "file: %zu bytes)",
                        path, (size - 84) / 50, n, need, size);
    if (size > need)
        return DEM_FAIL(ctx, DEM_E_INPUT,
                        "%s: after triangle %u: %zu bytes beyond the %u triangles of the binary "
                        "STL header",
                        path, n ? n - 1 : 0, size - need, n);
    for (uint32_t t = 0; t < n; t++) {
        const unsigned char *r = d + 84 + 50 * (size_t)t + 12;
        double v[9];
        for (int k = 0; k < 9; k++) v[k] = lefloat(r + 4 * k) * scale;
        if (push_tri(b, v, 0)) return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
    }
    return DEM_OK;
}

int dem_part_load_stl(dem_ctx *ctx, const char *path, double scale, int material, int *part)
{
    if (!path) return DEM_FAIL(ctx, DEM_E_INPUT, "STL path is NULL");
    if (!(scale > 0) || !isfinite(scale))
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: scale = %g: must be > 0", path, scale);
    if (material < 0 || material >= ctx->nmat)
        return DEM_FAIL(ctx, DEM_E_INPUT, "%s: part material %d does not exist (%d materials)",
                        path, material, ctx->nmat);
    FILE *f = fopen(path, "rb");
    if (!f) return DEM_FAIL(ctx, DEM_E_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        return DEM_FAIL(ctx, DEM_E_IO, "%s: is a directory, not an STL file", path);
    }
    size_t cap = 1 << 16, size = 0;
    unsigned char *data = malloc(cap);
    for (;;) {
        if (!data) {
            fclose(f);
            return DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        }
        size += fread(data + size, 1, cap - 1 - size, f); /* room for the final NUL */
        if (size < cap - 1) break;
        cap *= 2;
        unsigned char *q = realloc(data, cap);
        if (!q) free(data);
        data = q;
    }
    int rerr = ferror(f) ? errno : 0;
    fclose(f);
    if (rerr) {
        free(data);
        return DEM_FAIL(ctx, DEM_E_IO, "%s: read error: %s", path, strerror(rerr));
    }
    data[size] = '\0';
    int binary = size >= 84 && 84 + 50 * (size_t)le32(data + 80) == size;
    /* an ASCII file may begin with a UTF-8 byte-order mark, as the YAML files may */
    size_t bom = !binary && size >= 3 && !memcmp(data, "\xEF\xBB\xBF", 3) ? 3 : 0, k = bom;
    while (k < size && isspace(data[k])) k++;
    int ascii = !binary && size - k >= 5 && !memcmp(data + k, "solid", 5);
    tri_buf b = {0};
    int rc = ascii ? parse_ascii(ctx, path, (const char *)data + bom, size - bom, scale, &b)
                   : parse_binary(ctx, path, data, size, scale, &b);
    free(data);
    if (rc == DEM_OK) {
        int *tri = malloc((b.n ? 3 * b.n : 1) * sizeof *tri);
        if (!tri) {
            rc = DEM_FAIL(ctx, DEM_E_NOMEM, "%s: out of memory", path);
        } else {
            for (size_t t = 0; t < 3 * b.n; t++) tri[t] = (int)t;
            if (3 * b.n > 0x7fffffffu)
                rc = DEM_FAIL(ctx, DEM_E_INPUT, "%s: %zu triangles: too many", path, b.n);
            else
                rc = dem_part_create_trimesh_checked(ctx, path, b.v, 3 * b.n, tri, b.n,
                                                     ascii ? b.line : NULL, material, part);
            free(tri);
        }
    }
    free(b.v);
    free(b.line);
    return rc;
}
