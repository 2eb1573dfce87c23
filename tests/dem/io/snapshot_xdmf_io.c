/* Snapshots + XDMF: three snapshots of the colliding cloud. Each <prefix>_NNNNNN.h5 holds the
 * datasets with the right shapes, the attributes time_s and step of the moment it was taken,
 * and values equal (==, they are copies) to the solver's store; the XDMF parses as XML
 * (python3 xml.dom.minidom), is a temporal collection with one grid per snapshot whose Time
 * values are the snapshots' times, and every DataItem names an existing file and dataset with
 * the Dimensions the dataset has. No temporary file is left behind. Writes expected.txt for the
 * ParaView test (time, n, first position per snapshot). */
#include <dem/dem.h>
#include <dem/io.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "h5read_io.h"
#include "io_case.h"

#define PREFIX "snapxdmf/cloud"

static char *read_text(const char *path)
{
    size_t n;
    unsigned char *b = slurp(path, &n);
    if (b) b[n] = '\0';
    return (char *)b;
}

/* Check each <DataItem ... Dimensions="..."> file.h5:/ds </DataItem> of the XDMF. */
static void check_items(const char *xml, long *items, long *bad)
{
    const char *p = xml;
    while ((p = strstr(p, "<DataItem"))) {
        const char *dim = strstr(p, "Dimensions=\"");
        const char *gt = strchr(p, '>');
        const char *end = strstr(p, "</DataItem>");
        if (!dim || !gt || !end) break;
        unsigned long long d0 = 0, d1 = 0;
        int nd = sscanf(dim + 12, "%llu %llu", &d0, &d1);
        char ref[512];
        size_t len = (size_t)(end - gt - 1);
        if (len >= sizeof ref) len = sizeof ref - 1;
        memcpy(ref, gt + 1, len);
        ref[len] = '\0';
        char *colon = strstr(ref, ":/");
        (*items)++;
        if (!colon) {
            (*bad)++;
            printf("     DataItem without file:/dataset: '%s'\n", ref);
            p = end;
            continue;
        }
        *colon = '\0';
        char file[600];
        snprintf(file, sizeof file, "snapxdmf/%s", ref);
        hid_t f = h5r_open(file);
        hsize_t dims[3] = {0, 0, 0};
        int r = f >= 0 ? h5r_dims(f, colon + 1, dims) : -2;
        int ok = r == (nd == 2 ? 2 : 1) && dims[0] == d0 && (nd < 2 || dims[1] == d1);
        if (!ok) {
            (*bad)++;
            printf("     %s:%s: rank %d dims %llu %llu, XDMF says %d dims %llu %llu\n", file,
                   colon + 1, r, (unsigned long long)dims[0], (unsigned long long)dims[1], nd,
                   d0, d1);
        }
        if (f >= 0) H5Fclose(f);
        p = end;
    }
}

int main(void)
{
    if (system("mkdir -p snapxdmf && rm -f snapxdmf/*")) return 1;
    dem_ctx *ctx = io_case_create(1, 1);
    EXPECT_CODE(dem_ctx_init(ctx), DEM_OK, "init");
    dem_io_snap *snap;
    EXPECT_CODE(dem_io_snap_open(ctx, PREFIX, &snap), DEM_OK, "snapshot series opened");
    double times[3];
    long steps[3];
    size_t ns[3];
    FILE *exp = fopen("snapxdmf/expected.txt", "w");
    for (int k = 0; k < 3; k++) {
        if (k) dem_ctx_step(ctx, 100);
        int rc = dem_io_snap_write(snap);
        EXPECT_CODE(rc, DEM_OK, "snapshot written");
        if (rc) printf("     %s\n", dem_ctx_errmsg(ctx));
        times[k] = dem_ctx_get_time(ctx);
        steps[k] = (long)dem_ctx_get_step(ctx);
        dem_particle_view v;
        dem_particle_get_view(ctx, &v);
        ns[k] = v.n;
        fprintf(exp, "%.17g %zu %.17g %.17g %.17g\n", times[k], v.n, v.x[0], v.y[0], v.z[0]);
    }
    fclose(exp);
    EXPECT_TRUE(dem_io_snap_get_count(snap) == 3, "3 snapshots counted");
    EXPECT_TRUE(ns[2] < ns[0], "particles were removed between snapshots (sizes differ)");

    /* datasets of each file */
    for (int k = 0; k < 3; k++) {
        char path[128], what[256];
        snprintf(path, sizeof path, PREFIX "_%06d.h5", k);
        hid_t f = h5r_open(path);
        snprintf(what, sizeof what, "%s opens", path);
        EXPECT_TRUE(f >= 0, what);
        if (f < 0) continue;
        static const char *vec[4] = {"position_m", "velocity_m_s", "angular_velocity_rad_s",
                                     "force_N"};
        static const char *sca[4] = {"radius_m", "mass_kg", "material", "id"};
        int shapes_ok = 1;
        for (int q = 0; q < 4; q++) {
            hsize_t d[3];
            if (h5r_dims(f, vec[q], d) != 2 || d[0] != ns[k] || d[1] != 3) shapes_ok = 0;
            if (h5r_dims(f, sca[q], d) != 1 || d[0] != ns[k]) shapes_ok = 0;
        }
        snprintf(what, sizeof what, "%s: 4 datasets n x 3 and 4 of n, n = %zu", path, ns[k]);
        EXPECT_TRUE(shapes_ok, what);
        snprintf(what, sizeof what, "%s: @time_s == time of the snapshot (%.17g)", path, times[k]);
        EXPECT_TRUE(h5r_attr(f, "time_s") == times[k], what);
        snprintf(what, sizeof what, "%s: @step == %ld", path, steps[k]);
        EXPECT_TRUE(h5r_attr(f, "step") == (double)steps[k], what);
        if (k == 2) { /* values of the last one against the live store */
            dem_particle_view v;
            dem_particle_get_view(ctx, &v);
            size_t n1, n2, n3, n4, n5;
            double *pos = h5r_doubles(f, "position_m", &n1);
            double *vel = h5r_doubles(f, "velocity_m_s", &n2);
            double *rad = h5r_doubles(f, "radius_m", &n3);
            int64_t *id = h5r_int64(f, "id", &n4);
            int64_t *mat = h5r_int64(f, "material", &n5);
            long bad = 0;
            for (size_t i = 0; pos && vel && rad && id && mat && i < v.n; i++) {
                bad += pos[3 * i] != v.x[i] || pos[3 * i + 1] != v.y[i] || pos[3 * i + 2] != v.z[i];
                bad += vel[3 * i] != v.vx[i] || vel[3 * i + 1] != v.vy[i] ||
                       vel[3 * i + 2] != v.vz[i];
                bad += rad[i] != v.r[i] || id[i] != v.id[i] || mat[i] != v.mat[i];
            }
            snprintf(what, sizeof what, "%s: position, velocity, radius, id, material == store "
                     "(%ld differ)", path, bad);
            EXPECT_TRUE(pos && vel && rad && id && mat && bad == 0, what);
            free(pos);
            free(vel);
            free(rad);
            free(id);
            free(mat);
        }
        H5Fclose(f);
    }

    /* the XDMF */
    EXPECT_CODE(system("python3 -c 'import sys, xml.dom.minidom as m; "
                       "m.parse(sys.argv[1])' " PREFIX ".xdmf"),
                0, "XDMF is well-formed XML (python3 xml.dom.minidom)");
    char *xml = read_text(PREFIX ".xdmf");
    EXPECT_TRUE(xml != NULL, "XDMF exists");
    if (xml) {
        EXPECT_TRUE(strstr(xml, "CollectionType=\"Temporal\"") != NULL,
                    "XDMF is a temporal collection");
        EXPECT_TRUE(strstr(xml, "TopologyType=\"Polyvertex\"") != NULL,
                    "XDMF topology is Polyvertex");
        long grids = 0, tmatch = 0;
        const char *p = xml;
        while ((p = strstr(p, "<Time Value=\""))) {
            double t = strtod(p + 13, NULL);
            if (grids < 3 && t == times[grids]) tmatch++;
            grids++;
            p++;
        }
        char what[160];
        snprintf(what, sizeof what, "XDMF: %ld Time values, %ld equal to the snapshot times (want "
                 "3, 3)", grids, tmatch);
        EXPECT_TRUE(grids == 3 && tmatch == 3, what);
        long items = 0, bad = 0;
        check_items(xml, &items, &bad);
        /* 8 per grid and the topology's connectivity (the Xdmf3 readers need it for cells) */
        snprintf(what, sizeof what, "XDMF: %ld DataItems (want 3 x 9), %ld not matching their "
                 "dataset", items, bad);
        EXPECT_TRUE(items == 27 && bad == 0, what);
        EXPECT_TRUE(strstr(xml, ":/connectivity</DataItem>") != NULL,
                    "XDMF: the Polyvertex topology names its connectivity");
        free(xml);
    }

    /* nothing temporary left */
    DIR *d = opendir("snapxdmf");
    long tmps = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        if (strstr(e->d_name, ".tmp")) tmps++;
    if (d) closedir(d);
    EXPECT_TRUE(tmps == 0, "no .tmp file left in the output directory");

    dem_io_snap_close(&snap);
    EXPECT_TRUE(snap == NULL, "close sets the handle to NULL");
    dem_ctx_free(&ctx);
    return check_summary();
}
