/* The coupled run's channels and writers (cpl/run.h) on the fixture's machine with 60 spheres in
 * bucket 12, weighed when the bucket crosses a reference height 45 mm above its start (in the
 * second half of the 0.08 s run, whose passes the summary counts):
 *  - the tables: keys unique, every reduced summary channel names series in range, the series
 *    start with time_s;
 *  - every reduced channel equals its reducer applied to the recorded series (exact), the
 *    bucket pass is booked with the spheres' mass (60 x 4/3 pi r^3 rho, 1e-9), the audit
 *    residual channel is the series' last residual;
 *  - the files: the CSV header is the series keys and it has a row per record; the JSON has
 *    every top-level key of the table once and in the table's order; the text names the mean
 *    power; an unknown key is refused. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lab_bucket.h"
#include "check.h"
#include "cpl_fixture.h"

#include <cpl/run.h>

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    rewind(f);
    char *s = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (s) s[fread(s, 1, (size_t)n, f)] = '\0';
    fclose(f);
    return s;
}

static void check_tables(void)
{
    size_t ns, nm;
    const cpl_run_channel *ser = cpl_run_series_channels(&ns), *sum = cpl_run_summary_channels(&nm);
    EXPECT_TRUE(ns == CPL_RUN_SER_N && !strcmp(ser[0].key, "time_s"), "series table");
    int dup = 0, bad = 0;
    for (size_t i = 0; i < nm; i++) {
        for (size_t j = 0; j < i; j++) dup += !strcmp(sum[i].key, sum[j].key);
        if (sum[i].reducer != CPL_RUN_FROM_RUN && sum[i].reducer != CPL_RUN_LIST)
            bad += sum[i].series < 0 || sum[i].series >= CPL_RUN_SER_N ||
                   sum[i].series2 >= CPL_RUN_SER_N;
        bad += !sum[i].unit || !sum[i].description;
    }
    for (size_t i = 0; i < ns; i++)
        for (size_t j = 0; j < i; j++) dup += !strcmp(ser[i].key, ser[j].key);
    EXPECT_TRUE(dup == 0, "keys unique");
    EXPECT_TRUE(bad == 0, "reducers name series in range, units and descriptions given");
}

/* the reducer of c over the rows, written out once more */
static double reduce(const cpl_run_channel *c, const double *x, size_t n)
{
    double v = c->reducer == CPL_RUN_MAX ? -INFINITY : c->reducer == CPL_RUN_MIN ? INFINITY : 0;
    for (size_t i = 0; i < n; i++) {
        const double a = x[i * CPL_RUN_SER_N + c->series];
        const double b = c->series2 >= 0 ? x[i * CPL_RUN_SER_N + c->series2] : a;
        if (c->reducer == CPL_RUN_MEAN_HALF && i >= n / 2) v += a / (n - n / 2);
        if (c->reducer == CPL_RUN_MAX) v = fmax(v, fmax(a, b));
        if (c->reducer == CPL_RUN_MIN) v = fmin(v, fmin(a, b));
        if (c->reducer == CPL_RUN_ABS_MAX && fabs(a) > fabs(v)) v = a;
    }
    return v;
}

static void check_reductions(const cpl_run *run)
{
    size_t nm, n;
    const cpl_run_channel *sum = cpl_run_summary_channels(&nm);
    const double *x;
    cpl_run_get_series(run, &n, &x);
    EXPECT_TRUE(n >= 79, "a row per millisecond");
    int off = 0;
    for (size_t i = 0; i < nm; i++) {
        if (sum[i].reducer == CPL_RUN_FROM_RUN || sum[i].reducer == CPL_RUN_LIST) continue;
        double v = NAN;
        cpl_run_get(run, sum[i].key, &v);
        if (v != reduce(&sum[i], x, n)) printf("%s: %.17g\n", sum[i].key, v), off++;
    }
    EXPECT_TRUE(off == 0, "every reduced channel is its reducer over the series");
    double res = NAN;
    cpl_run_get(run, "energy_J.residual", &res);
    EXPECT_REL(res, x[(n - 1) * CPL_RUN_SER_N + CPL_RUN_SER_AUDIT_RESIDUAL], 1e-6,
               "audit residual: the last row's");
    EXPECT_CODE(cpl_run_get(run, "no_such_channel", &res), CPL_E_INPUT, "unknown key");
}

static void check_files(size_t rows)
{
    size_t ns, nm;
    const cpl_run_channel *ser = cpl_run_series_channels(&ns), *sum = cpl_run_summary_channels(&nm);
    char *csv = slurp("run_summary_series.csv"), *js = slurp("run_summary_summary.json");
    char *txt = slurp("run_summary_summary.txt");
    EXPECT_TRUE(csv && js && txt, "the three files written");
    if (!csv || !js || !txt) return;
    char head[1024] = "";
    for (size_t j = 0; j < ns; j++) strcat(strcat(head, j ? "," : ""), ser[j].key);
    EXPECT_TRUE(!strncmp(csv, head, strlen(head)) && csv[strlen(head)] == '\n', "CSV header");
    size_t lines = 0;
    for (const char *c = csv; *c; c++) lines += *c == '\n';
    EXPECT_TRUE(lines == rows + 1, "CSV: the header and a row per record");
    const char *at = js;
    int order = 0;
    for (size_t i = 0; i < nm; i++) {
        char k[128];
        const char *dot = strchr(sum[i].key, '.');
        if (dot && i && !strncmp(sum[i].key, sum[i - 1].key, (size_t)(dot - sum[i].key) + 1))
            continue; /* a member of the group above */
        snprintf(k, sizeof k, "\n  \"%.*s\": ", dot ? (int)(dot - sum[i].key) : 100, sum[i].key);
        const char *p = strstr(at, k);
        if (!p || strstr(p + 1, k)) printf("JSON: %s missing, out of order or twice\n", k), order++;
        if (p) at = p;
    }
    EXPECT_TRUE(order == 0, "JSON: the table's keys once each, in order");
    EXPECT_HAS(txt, "electric power: mean", "the text summary");
    free(csv), free(js), free(txt);
}

int main(void)
{
    check_tables();
    fix_opts o = fix_defaults();
    cpl_sim *sim;
    if (fix_sim(&o, &sim)) return 1;
    double pos[3];
    drive_get_bucket_pose(cpl_sim_get_drive(sim), o.fill_bucket, pos, NULL, NULL, NULL);
    const mdl_bucket b = lab_bucket();
    double vert[3 * MDL_BUCKET_NV];
    int tri[3 * MDL_BUCKET_NT];
    mdl_ctx *mc = NULL;
    if (mdl_ctx_create(&mc) || mdl_bucket_mesh(mc, &b, vert, tri)) return 1;
    mdl_ctx_free(&mc);
    mdl_elevator_settings S = {.name = "run_summary", .fill_reference_z_m = pos[2] + 0.045,
                               .gravity_m_s2 = 9.81, .bulk_density_kg_m3 = 1068,
                               .casing_first_part = -1, .drum_first_part = -1, .G_scale = 0.01,
                               .discharge_x_m = 0.3, .feed_height_m = 0.35,
                               .cavity_rear_m = b.rear_offset_m,
                               .cavity_reach_m = b.rear_offset_m + b.projection_m,
                               .cavity_half_width_m = 0.5 * b.width_m,
                               .cavity_height_m = b.height_m, .bucket_vert = vert,
                               .bucket_nv = MDL_BUCKET_NV, .bucket_tri = tri,
                               .bucket_nt = MDL_BUCKET_NT};
    cpl_run_settings rs = cpl_run_settings_default();
    rs.duration_s = 0.08, rs.prefix = "run_summary";
    cpl_run *run = NULL;
    char msg[1024];
    int rc = cpl_run_create(sim, &S, &rs, &run, msg, sizeof msg);
    EXPECT_CODE(rc, CPL_OK, "create");
    while (!rc && (rc = cpl_run_step(run)) == CPL_OK) continue;
    EXPECT_CODE(rc, CPL_RUN_DONE, "stepped to the end");
    EXPECT_CODE(cpl_run_finish(run), CPL_OK, "finish");
    const double m60 = 60 * 4.0 / 3 * M_PI * pow(0.003, 3) * 1780;
    double m = 0;
    cpl_run_get(run, "content_per_bucket_kg", &m);
    printf("content at z_ref %.6g kg of %.6g kg\n", m, m60);
    EXPECT_REL(m, m60, 1e-9, "the pass books the bucket's 60 spheres");
    check_reductions(run);
    EXPECT_CODE(cpl_run_write(run, 0), CPL_OK, "write");
    size_t rows;
    const double *x;
    cpl_run_get_series(run, &rows, &x);
    check_files(rows);
    cpl_run_free(&run);
    cpl_sim_free(&sim);
    return check_summary();
}
