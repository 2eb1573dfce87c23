/* STL input: a cube written by this test in ASCII and in binary (to the build directory; no
 * binary fixtures are committed) loads to the same triangles, bit for bit, as the coordinates
 * written (scale 1e-3: the file is in mm); a sphere resting on the loaded cube feels m g within
 * 0.5 % through one merged contact (it sits on the diagonal edge of the top face). Broken files
 * give DEM_E_INPUT naming the file and the triangle: truncated binary, truncated ASCII, NaN
 * vertex (ASCII, with its line; binary), an edge shared by three triangles, a flipped
 * triangle, a degenerate triangle; a missing file is DEM_E_IO, a directory is named as one.
 * ASCII numbers are read whole at any length (a 130-zero mantissa) and refused when a word is
 * not a decimal number (hex, trailing letters after 130 zeros). */
#include <dem/dem.h>
#include <dem/part.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "parts_common.h"

#define MAXT 16
typedef struct {
    float v[MAXT][9];
    int n;
} mesh;

/* Cube [0, 20]^3 mm, outward counter-clockwise triangles. */
static mesh cube(void)
{
    static const int F[12][3] = {{1, 3, 7}, {1, 7, 5}, {0, 4, 6}, {0, 6, 2}, {2, 6, 7}, {2, 7, 3},
                                 {0, 1, 5}, {0, 5, 4}, {4, 5, 7}, {4, 7, 6}, {0, 2, 3}, {0, 3, 1}};
    mesh m = {.n = 12};
    for (int t = 0; t < 12; t++)
        for (int c = 0; c < 3; c++) {
            int v = F[t][c];
            m.v[t][3 * c] = (v & 1) ? 20.f : 0.f;
            m.v[t][3 * c + 1] = (v & 2) ? 20.f : 0.f;
            m.v[t][3 * c + 2] = (v & 4) ? 20.f : 0.f;
        }
    return m;
}

static void write_ascii(const char *path, const mesh *m, int nan_tri)
{
    FILE *f = fopen(path, "w");
    fprintf(f, "solid cube\n");
    for (int t = 0; t < m->n; t++) {
        fprintf(f, "  facet normal 0 0 0\n    outer loop\n");
        for (int c = 0; c < 3; c++) {
            if (t == nan_tri && c == 1)
                fprintf(f, "      vertex %.9g nan %.9g\n", m->v[t][3 * c], m->v[t][3 * c + 2]);
            else
                fprintf(f, "      vertex %.9g %.9g %.9g\n", m->v[t][3 * c], m->v[t][3 * c + 1],
                        m->v[t][3 * c + 2]);
        }
        fprintf(f, "    endloop\n  endfacet\n");
    }
    fprintf(f, "endsolid cube\n");
    fclose(f);
}

/* The ASCII cube with the x of triangle 0's first vertex (20 mm) written as `word`. */
static void write_ascii_x0(const char *path, const mesh *m, const char *word)
{
    write_ascii(path, m, -1);
    FILE *f = fopen(path, "rb");
    char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    char *v = strstr(buf, "vertex 20 ");
    f = fopen(path, "wb");
    fwrite(buf, 1, (size_t)(v - buf) + 7, f);
    fputs(word, f);
    fputs(v + 9, f);
    fclose(f);
}

static void put_le32(unsigned char *b, uint32_t u)
{
    for (int k = 0; k < 4; k++) b[k] = (unsigned char)(u >> (8 * k));
}

static void write_binary(const char *path, const mesh *m, long cut_bytes, int nan_tri)
{
    unsigned char buf[84 + 50 * MAXT];
    memset(buf, 0, sizeof buf);
    memcpy(buf, "binary cube written by tests/dem/parts/stl.c", 45);
    put_le32(buf + 80, (uint32_t)m->n);
    for (int t = 0; t < m->n; t++) {
        unsigned char *r = buf + 84 + 50 * t;
        for (int k = 0; k < 9; k++) {
            float x = (t == nan_tri && k == 4) ? NAN : m->v[t][k];
            uint32_t u;
            memcpy(&u, &x, sizeof u);
            put_le32(r + 12 + 4 * k, u);
        }
    }
    FILE *f = fopen(path, "wb");
    fwrite(buf, 1, (size_t)(84 + 50 * m->n - cut_bytes), f);
    fclose(f);
}

static int load(const char *path, int *part, dem_ctx **out)
{
    setup s = make_ctx(0.3, 0.5);
    *out = s.ctx;
    return dem_part_load_stl(s.ctx, path, 1e-3, s.steel, part);
}

static void expect_broken(const char *path, int code, const char *sub1, const char *sub2,
                          const char *what)
{
    dem_ctx *ctx;
    int part;
    int rc = load(path, &part, &ctx);
    char w[200];
    snprintf(w, sizeof w, "%s: status", what);
    EXPECT_CODE(rc, code, w);
    snprintf(w, sizeof w, "%s: message names the file", what);
    EXPECT_HAS(dem_ctx_errmsg(ctx), path, w);
    if (sub1) {
        snprintf(w, sizeof w, "%s: message names the triangle", what);
        EXPECT_HAS(dem_ctx_errmsg(ctx), sub1, w);
    }
    if (sub2) {
        snprintf(w, sizeof w, "%s: message says what", what);
        EXPECT_HAS(dem_ctx_errmsg(ctx), sub2, w);
    }
    dem_ctx_free(&ctx);
}

int main(void)
{
    mesh m = cube();
    write_ascii("cube_ascii.stl", &m, -1);
    write_binary("cube_binary.stl", &m, 0, -1);

    dem_ctx *ca, *cb;
    int pa, pb;
    EXPECT_CODE(load("cube_ascii.stl", &pa, &ca), DEM_OK, "ASCII cube loads");
    EXPECT_CODE(load("cube_binary.stl", &pb, &cb), DEM_OK, "binary cube loads");
    size_t na = 0, nb = 0;
    dem_part_get_triangle_count(ca, pa, &na);
    dem_part_get_triangle_count(cb, pb, &nb);
    EXPECT_TRUE(na == 12 && nb == 12, "both have 12 triangles");
    double xa[12 * 9], xb[12 * 9];
    double dab = 0, dref = 0;
    if (na == 12 && nb == 12) {
        dem_part_get_triangles(ca, pa, xa, 12);
        dem_part_get_triangles(cb, pb, xb, 12);
        for (int k = 0; k < 12 * 9; k++) {
            dab = fmax(dab, fabs(xa[k] - xb[k]));
            dref = fmax(dref, fabs(xb[k] - (double)m.v[k / 9][k % 9] * 1e-3));
        }
    }
    EXPECT_ABS(dab, 0.0, 0.0, "ASCII and binary triangles identical [m]");
    EXPECT_ABS(dref, 0.0, 0.0, "loaded triangles = written coordinates x 1e-3 [m]");

    /* a sphere resting on the top face, at its centre (the face's diagonal edge) */
    setup s = {.ctx = cb, .abs = 0, .steel = 1};
    dem_particle p = {.x_m = {0.01, 0.01, 0.02 + R_SPHERE}, .radius_m = R_SPHERE,
                      .material = s.abs};
    dem_particle_add(cb, &p, 0, NULL);
    if (dem_ctx_init(cb)) printf("init: %s\n", dem_ctx_errmsg(cb));
    dem_ctx_step(cb, (long)(0.02 / dem_ctx_get_dt(cb)));
    double F[3];
    long nc = 0;
    dem_part_get_load(cb, pb, F, NULL);
    dem_part_get_contacts(cb, pb, &nc);
    const double mg = sphere_mass(R_SPHERE) * DEM_GRAVITY_EARTH_M_S2;
    EXPECT_REL(-F[2], mg, 0.005, "sphere resting on the STL cube: normal force = m g");
    EXPECT_TRUE(nc == 1, "one merged contact on the face diagonal");
    dem_ctx_free(&ca);
    dem_ctx_free(&cb);

    /* broken files */
    write_binary("trunc.stl", &m, 20, -1);
    expect_broken("trunc.stl", DEM_E_INPUT, "triangle 11", "truncated", "truncated binary");
    {
        FILE *f = fopen("cube_ascii.stl", "rb");
        char buf[8192];
        size_t n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        f = fopen("trunc_ascii.stl", "wb");
        fwrite(buf, 1, n * 6 / 10, f);
        fclose(f);
        expect_broken("trunc_ascii.stl", DEM_E_INPUT, "triangle 7", "truncated",
                      "truncated ASCII");
    }
    write_ascii("nan_ascii.stl", &m, 3);
    expect_broken("nan_ascii.stl", DEM_E_INPUT, "triangle 3 (line 23)", "not finite",
                  "NaN vertex, ASCII");
    write_binary("nan_binary.stl", &m, 0, 5);
    expect_broken("nan_binary.stl", DEM_E_INPUT, "triangle 5", "not finite", "NaN vertex, binary");
    mesh nm = m;
    nm.n = 13; /* a fin on the cube's edge (0,0,0)-(20,0,0): three triangles share it */
    const float fin[9] = {0, 0, 0, 20, 0, 0, 10, -10, 5};
    memcpy(nm.v[12], fin, sizeof fin);
    write_binary("nonmanifold.stl", &nm, 0, -1);
    expect_broken("nonmanifold.stl", DEM_E_INPUT, "triangle 12", "non-manifold",
                  "edge shared by 3 triangles");
    mesh fm = m; /* triangle 4 wound clockwise */
    for (int k = 0; k < 3; k++) {
        float t = fm.v[4][3 + k];
        fm.v[4][3 + k] = fm.v[4][6 + k];
        fm.v[4][6 + k] = t;
    }
    write_ascii("flipped.stl", &fm, -1);
    expect_broken("flipped.stl", DEM_E_INPUT, "triangle 4", "orientation",
                  "inconsistent orientation");
    mesh dm = m; /* triangle 9 collapsed: its third vertex equals its first */
    memcpy(&dm.v[9][6], &dm.v[9][0], 3 * sizeof(float));
    write_binary("degenerate.stl", &dm, 0, -1);
    expect_broken("degenerate.stl", DEM_E_INPUT, "triangle 9", "degenerate",
                  "degenerate triangle");
    expect_broken("does_not_exist.stl", DEM_E_IO, NULL, "cannot open", "missing file");
    expect_broken(".", DEM_E_IO, NULL, "is a directory", "a directory");

    /* numbers of any length: 0.(130 zeros)20e132 is 20 exactly; cut at 127 characters it
     * would read as 0 */
    char word[400], zeros[131];
    memset(zeros, '0', 130);
    zeros[130] = '\0';
    snprintf(word, sizeof word, "0.%s20e132", zeros);
    write_ascii_x0("long_number.stl", &m, word);
    dem_ctx *cl;
    int pl;
    EXPECT_CODE(load("long_number.stl", &pl, &cl), DEM_OK, "a 137-character number loads");
    double xl[12 * 9] = {0};
    dem_part_get_triangles(cl, pl, xl, 12);
    EXPECT_TRUE(xl[0] == 20 * 1e-3, "the long number read as exactly 20 mm");
    dem_ctx_free(&cl);
    snprintf(word, sizeof word, "0.02%sabc", zeros);
    write_ascii_x0("long_junk.stl", &m, word);
    expect_broken("long_junk.stl", DEM_E_INPUT, "long_junk.stl:4: triangle 0", "is not a number",
                  "letters after 130 zeros");
    {
        FILE *f = fopen("cube_ascii.stl", "rb");
        char buf[8192];
        size_t n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        f = fopen("bom.stl", "wb");
        fwrite("\xEF\xBB\xBF", 1, 3, f);
        fwrite(buf, 1, n, f);
        fclose(f);
        dem_ctx *cbom;
        int pbom;
        EXPECT_CODE(load("bom.stl", &pbom, &cbom), DEM_OK, "ASCII STL with a UTF-8 BOM loads");
        dem_ctx_free(&cbom);
    }
    write_ascii_x0("hex.stl", &m, "0x14");
    expect_broken("hex.stl", DEM_E_INPUT, "hex.stl:4: triangle 0: '0x14' is not a number", NULL,
                  "hex number");
    return check_summary();
}
