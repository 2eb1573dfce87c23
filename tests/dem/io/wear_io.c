/* Wear maps (dem_io_wear_write): nine 4 mm spheres slide (0.3 m/s, no spin) over a tessellated
 * steel floor (a mesh part) and one rests on a plane part, both with wear, for 2000 steps.
 * <prefix>_wear.h5 must hold per part with wear a group part_<k> whose vertex_m (nv x 3),
 * triangle (nt x 3) and six per-triangle fields have the right shapes; sliding_work_J,
 * load_distance_N_m, normal_impulse_N_s and worn_volume_m3 equal (==, copies) what
 * dem_part_get_wear returns; area_m2 sums to the floor's area (1e-12: rounding); worn_depth_m
 * = worn_volume_m3 / area_m2. The XDMF is a spatial collection of Triangle grids whose wear
 * fields are Cell-centred, every DataItem names an existing dataset with its Dimensions, and no
 * temporary file is left. A part without wear is not written; with no part with wear the call
 * is refused. Writes expected.txt for the ParaView test (per part: triangles, vertices, sum of
 * sliding work). */
#include <dem/dem.h>
#include <dem/io.h>
#include <dem/part.h>
#include <dem/wear.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "h5read_io.h"

#define DIR "wearmap"
#define PREFIX DIR "/run"
#define R 0.002

static void floor_mesh(int n, double h, double **v, size_t *nv, int **t, size_t *nt)
{
    const int m = n + 1;
    *nv = (size_t)m * m;
    *nt = 2 * (size_t)n * n;
    *v = malloc(3 * *nv * sizeof **v);
    *t = malloc(3 * *nt * sizeof **t);
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++) {
            double *p = *v + 3 * (j * m + i);
            p[0] = i * h, p[1] = j * h, p[2] = 0.0;
        }
    size_t k = 0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            int a = j * m + i, b = a + 1, c = a + m + 1, d = a + m, *q = *t + 3 * k;
            q[0] = a, q[1] = b, q[2] = c, q[3] = a, q[4] = c, q[5] = d;
            k += 2;
        }
}

/* Check each DataItem "file.h5:/path" of the XDMF against the file's dataset dims. */
static void check_items(const char *xml, long *items, long *bad)
{
    for (const char *p = xml; (p = strstr(p, "<DataItem"));) {
        const char *dim = strstr(p, "Dimensions=\""), *gt = strchr(p, '>'),
                   *end = strstr(p, "</DataItem>");
        if (!dim || !gt || !end) break;
        unsigned long long d0 = 0, d1 = 0;
        const int nd = sscanf(dim + 12, "%llu %llu", &d0, &d1);
        char ref[512], file[600];
        size_t len = (size_t)(end - gt - 1);
        if (len >= sizeof ref) len = sizeof ref - 1;
        memcpy(ref, gt + 1, len);
        ref[len] = '\0';
        char *colon = strstr(ref, ":/");
        (*items)++;
        p = end;
        if (!colon) {
            (*bad)++;
            continue;
        }
        *colon = '\0';
        snprintf(file, sizeof file, DIR "/%s", ref);
        hid_t f = h5r_open(file);
        hsize_t dims[3] = {0, 0, 0};
        const int r = f >= 0 ? h5r_dims(f, colon + 1, dims) : -2;
        if (f >= 0) H5Fclose(f);
        if (!(r == (nd == 2 ? 2 : 1) && dims[0] == d0 && (nd < 2 || dims[1] == d1))) {
            (*bad)++;
            printf("     DataItem %s:%s: rank %d dims %llu %llu, XDMF says %llu %llu\n", file,
                   colon + 1, r, (unsigned long long)dims[0], (unsigned long long)dims[1], d0,
                   d1);
        }
    }
}

int main(void)
{
    mkdir(DIR, 0755);
    remove(PREFIX "_wear.h5");
    remove(PREFIX "_wear.xdmf");
    dem_ctx *ctx;
    dem_ctx_create(&ctx);
    int abs, steel;
    dem_material a = {.name = "abs", .density_kg_m3 = 1780, .G_Pa = 8.89e8, .nu = 0.35};
    dem_material b = {.name = "steel", .density_kg_m3 = 7850, .G_Pa = 8.08e10, .nu = 0.30};
    dem_material_add(ctx, &a, &abs);
    dem_material_add(ctx, &b, &steel);
    dem_pair p = dem_pair_default();
    p.restitution = 0.5;
    p.mu_s = 0.4;
    p.mu_r = 0.0;
    p.rolling = "none";
    dem_pair_set(ctx, abs, steel, &p);
    dem_pair_set(ctx, abs, abs, &p);
    dem_pair_set(ctx, steel, steel, &p);
    dem_ctx_set_max_impact_speed(ctx, 1.0);
    double *v;
    int *t;
    size_t nv, nt;
    const int ncell = 6;
    const double h = 0.01;
    floor_mesh(ncell, h, &v, &nv, &t, &nt);
    int mesh, plane, bare;
    dem_part_create_trimesh(ctx, v, nv, t, nt, steel, &mesh);
    free(v);
    free(t);
    const double p0[3] = {0.1, 0, 0}, nx[3] = {-1, 0, 0}, p1[3] = {0, 0, -0.5}, nz[3] = {0, 0, 1};
    dem_part_create_plane(ctx, p0, nx, steel, &plane); /* wall at x = 0.1 */
    dem_part_create_plane(ctx, p1, nz, steel, &bare);  /* far below, no wear */
    EXPECT_CODE(dem_io_wear_write(ctx, PREFIX), DEM_E_INPUT, "no part with wear: refused");
    dem_part_set_wear(ctx, mesh, 1e-4, 2e9);
    dem_part_set_wear(ctx, plane, 2e-4, 1e9);
    for (int k = 0; k < 9; k++) {
        dem_particle q = {.x_m = {0.01 + 0.02 * (k % 3), 0.01 + 0.02 * (k / 3), R},
                          .v_m_s = {0.3, 0.1 * (k % 2), 0}, .radius_m = R, .material = abs};
        dem_particle_add(ctx, &q, 0, NULL);
    }
    dem_particle q = {.x_m = {0.1 - R, 0.03, 0.03}, .v_m_s = {0.1, 0, -0.2}, .radius_m = R,
                      .material = abs};
    dem_particle_add(ctx, &q, 0, NULL);
    if (dem_ctx_init(ctx) || dem_ctx_step(ctx, 2000)) {
        printf("FAIL run: %s\n", dem_ctx_errmsg(ctx));
        return 1;
    }
    EXPECT_CODE(dem_io_wear_write(ctx, PREFIX), DEM_OK, "write wear maps");

    hid_t f = h5r_open(PREFIX "_wear.h5");
    EXPECT_TRUE(f >= 0, "wear file opens");
    if (f < 0) return check_summary();
    EXPECT_ABS(h5r_attr(f, "time_s"), dem_ctx_get_time(ctx), 0.0, "time_s attribute [s]");
    EXPECT_TRUE(H5Lexists(f, "part_2", H5P_DEFAULT) <= 0, "part without wear not written");
    FILE *ex = fopen(DIR "/expected.txt", "w");
    const int parts[2] = {mesh, plane};
    const char *fields[4] = {"sliding_work_J", "load_distance_N_m", "normal_impulse_N_s",
                             "worn_volume_m3"};
    for (int pk = 0; pk < 2; pk++) {
        const int part = parts[pk];
        size_t n;
        dem_part_get_triangle_count(ctx, part, &n);
        double *want[4];
        for (int q4 = 0; q4 < 4; q4++) want[q4] = calloc(n, sizeof(double));
        dem_part_get_wear(ctx, part, want[0], want[1], want[2], want[3], n);
        char name[128];
        hsize_t dims[3];
        snprintf(name, sizeof name, "part_%d/vertex_m", part);
        const int rv = h5r_dims(f, name, dims);
        const unsigned long long nvf = dims[0];
        EXPECT_TRUE(rv == 2 && dims[1] == 3, "vertex_m is nv x 3");
        snprintf(name, sizeof name, "part_%d/triangle", part);
        EXPECT_TRUE(h5r_dims(f, name, dims) == 2 && dims[0] == n && dims[1] == 3,
                    "triangle is nt x 3");
        double sumW = 0;
        for (int q4 = 0; q4 < 4; q4++) {
            snprintf(name, sizeof name, "part_%d/%s", part, fields[q4]);
            size_t cnt = 0;
            double *got = h5r_doubles(f, name, &cnt);
            char what[160];
            snprintf(what, sizeof what, "part %d %s: %zu values equal to dem_part_get_wear", part,
                     fields[q4], n);
            EXPECT_TRUE(got && cnt == n && !memcmp(got, want[q4], n * sizeof *got), what);
            if (q4 == 0)
                for (size_t k = 0; k < n; k++) sumW += want[0][k];
            free(got);
        }
        char what[96];
        snprintf(what, sizeof what, "part %d has sliding work", part);
        EXPECT_TRUE(sumW > 0, what);
        size_t na = 0, nd = 0, nvv = 0;
        snprintf(name, sizeof name, "part_%d/area_m2", part);
        double *A = h5r_doubles(f, name, &na);
        snprintf(name, sizeof name, "part_%d/worn_depth_m", part);
        double *D = h5r_doubles(f, name, &nd);
        snprintf(name, sizeof name, "part_%d/vertex_m", part);
        double *V = h5r_doubles(f, name, &nvv);
        double As = 0, derr = 0;
        for (size_t k = 0; A && D && k < na && k < nd; k++) {
            As += A[k];
            derr = fmax(derr, fabs(D[k] * A[k] - want[3][k]) / (fabs(want[3][k]) + 1e-300));
        }
        if (part == mesh) EXPECT_REL(As, (ncell * h) * (ncell * h), 1e-12, "floor area [m^2]");
        EXPECT_ABS(derr, 0.0, 1e-12, "worn_depth_m * area_m2 = worn_volume_m3 (rel.)");
        fprintf(ex, "%d %zu %llu %.17g\n", part, n, nvf, sumW);
        free(A), free(D), free(V);
        for (int q4 = 0; q4 < 4; q4++) free(want[q4]);
    }
    fclose(ex);
    H5Fclose(f);

    size_t len;
    char *xml = (char *)slurp(PREFIX "_wear.xdmf", &len);
    EXPECT_TRUE(xml != NULL, "XDMF written");
    if (xml) {
        xml[len] = '\0';
        EXPECT_TRUE(strstr(xml, "CollectionType=\"Spatial\"") != NULL,
                    "XDMF: a spatial collection of parts");
        EXPECT_TRUE(strstr(xml, "TopologyType=\"Triangle\"") != NULL, "XDMF: triangle topology");
        EXPECT_TRUE(strstr(xml, "Name=\"worn_volume_m3\" AttributeType=\"Scalar\" "
                                "Center=\"Cell\"") != NULL,
                    "XDMF: worn volume is a Cell attribute");
        long items = 0, bad = 0;
        check_items(xml, &items, &bad);
        EXPECT_TRUE(items == 2 * 8 && bad == 0, "every DataItem resolves (16: 2 parts x 8)");
        free(xml);
    }
    struct stat st;
    EXPECT_TRUE(stat(PREFIX "_wear.h5.tmp", &st) && stat(PREFIX "_wear.xdmf.tmp", &st),
                "no temporary files left");
    dem_ctx_free(&ctx);
    return check_summary();
}
