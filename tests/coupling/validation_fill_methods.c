/* Validation (long): the force on a filling bucket, scooping against direct flow (book ch. 11,
 * Fig. 11.3: about equal at 0.39-0.49 m/s, direct flow several times smaller above 0.49 m/s).
 * `elevsim fill` passes (the particles' force along the bucket's path, content weight
 * included, as a strain gauge on the bucket sees it; work over the zone / its path length):
 *  - scooping: from the long scooping test's settled bed (shaped boot, 0.6 s parked), zone =
 *    the boot wrap from path 3.59 m (the first bucket still above the bed) to the up-leg
 *    tangent point (0 m); 3.5 s at 0.39 m/s (5 passes) and 1.5 s at 1.58 m/s (9 passes). The
 *    bed is not fed, so each bucket meets what the ones before it left: content 0.34 kg for the
 *    first, 0.09 kg for the fifth at 0.39 m/s;
 *  - direct flow: the examples' 0.3 kg/s down the feed chute, zone = path 0.25-0.50 m (the
 *    outlet at 0.35 m); 2.5 s at 0.39 and 1.5 s at 1.58 m/s.
 * Asserts:
 *  1. at 0.39 m/s the force per kg of content is the same for both methods within a factor 1.5
 *     for every scooping pass: slow filling is dominated by the content's weight, and the
 *     digging adds little (the book's "about equal", read at equal content);
 *  2. at 1.58 m/s the median scooping pass takes more than 2.5x the direct-flow force at the
 *     same feed rate as at 0.39 m/s (the book's "several times"): the stream's content per
 *     bucket falls as 1 / v while the buckets still dig their fill, and digging per kg grows
 *     with speed. The median, because a bucket with a sphere caught at the boot drum reads a
 *     negative force (docs/coupled-run.md).
 * The per-kg ratio at 1.58 m/s is printed, not asserted (1.2-2.1 measured). */
#include <stdlib.h>
#include <string.h>

#include "check.h"

enum { MAXP = 32 };

typedef struct {
    int n;
    double force[MAXP], content[MAXP], t_in[MAXP];
} passes;

/* Reads <prefix>_fill_passes.csv: bucket,t_in_s,t_out_s,path_m,work_J,force_mean_N,
 * force_peak_N,content_kg,... (header checked). */
static int read_passes(const char *prefix, passes *p)
{
    char path[512], line[1024];
    snprintf(path, sizeof path, "%s_fill_passes.csv", prefix);
    FILE *f = fopen(path, "r");
    p->n = 0;
    if (!f) return -1;
    static const char head[] = "bucket,t_in_s,t_out_s,path_m,work_J,force_mean_N,force_peak_N,"
                               "content_kg";
    if (!fgets(line, sizeof line, f) || strncmp(line, head, sizeof head - 1)) {
        fclose(f);
        return -1;
    }
    while (p->n < MAXP && fgets(line, sizeof line, f)) {
        double v[8];
        char *s = line;
        for (int k = 0; k < 8; k++) {
            v[k] = strtod(s, &s);
            if (*s == ',') s++;
        }
        p->t_in[p->n] = v[1], p->force[p->n] = v[5], p->content[p->n] = v[7];
        p->n++;
    }
    fclose(f);
    return 0;
}

static int fill(const char *case_name, const char *extra, double T, double z0, double z1,
                const char *prefix)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "%s/elevsim fill %s/examples/%s.yaml %s --duration %g --zone %g %g --no-plots "
             "--quiet --out %s > %s.txt", bin, src, case_name, extra, T, z0, z1, prefix, prefix);
    return system(cmd);
}

static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Direct-flow force and force per kg over the passes whose bucket crossed the outlet with the
 * stream running (content > 0). */
static void direct_means(const passes *p, double *F, double *Fkg)
{
    double s = 0, sk = 0;
    int n = 0;
    for (int i = 0; i < p->n; i++)
        if (p->content[i] > 0.01) s += p->force[i], sk += p->force[i] / p->content[i], n++;
    *F = n ? s / n : NAN;
    *Fkg = n ? sk / n : NAN;
}

int main(int argc, char **argv)
{
    const double scale = argc > 1 ? atof(argv[1]) : 1.0;
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "%s/elevsim run %s/examples/validation-scooping-boot-0.39.yaml --settle 0.6 "
             "--save-restart fm_settled.h5 --duration 0.001 --no-plots --quiet --out "
             "fm_settle > fm_settle.txt", bin, src);
    EXPECT_CODE(system(cmd), 0, "settling run");
    passes sc[2], df[2];
    const char *scase[2] = {"validation-scooping-boot-0.39", "validation-scooping-boot-1.58"};
    const char *dcase[2] = {"validation-directflow-0.39", "validation-directflow-1.58"};
    const char *spre[2] = {"fm_sc_0.39", "fm_sc_1.58"}, *dpre[2] = {"fm_df_0.39", "fm_df_1.58"};
    const double Ts[2] = {3.5, 1.5}, Td[2] = {2.5, 1.5};
    for (int i = 0; i < 2; i++) {
        EXPECT_CODE(fill(scase[i], "--restart fm_settled.h5", Ts[i] * scale, 3.59, 0.0, spre[i]),
                    0, "elevsim fill, scooping from the settled bed");
        EXPECT_CODE(fill(dcase[i], "", Td[i] * scale, 0.25, 0.50, dpre[i]), 0,
                    "elevsim fill, direct flow");
        EXPECT_CODE(read_passes(spre[i], &sc[i]), 0, "scooping passes CSV");
        EXPECT_CODE(read_passes(dpre[i], &df[i]), 0, "direct-flow passes CSV");
    }
    double Fd[2], Fdkg[2];
    for (int i = 0; i < 2; i++) {
        direct_means(&df[i], &Fd[i], &Fdkg[i]);
        printf("%s: direct flow %.3f N per bucket, %.2f N/kg (%d passes)\n", dpre[i], Fd[i],
               Fdkg[i], df[i].n);
        printf("  scooping pass   t_in [s]   force [N]   content [kg]   N/kg   vs direct: "
               "force   per kg\n");
        for (int k = 0; k < sc[i].n; k++)
            printf("  %13d   %8.3f   %9.3f   %12.4f   %5.1f   %13.2f   %6.2f\n", k, sc[i].t_in[k],
                   sc[i].force[k], sc[i].content[k], sc[i].force[k] / sc[i].content[k],
                   sc[i].force[k] / Fd[i], sc[i].force[k] / sc[i].content[k] / Fdkg[i]);
    }
    EXPECT_TRUE(sc[0].n >= 4 && df[0].n >= 2 && df[1].n >= 4, "enough passes in the zones");
    for (int k = 0; k < sc[0].n; k++) {
        const double r = sc[0].force[k] / sc[0].content[k] / Fdkg[0];
        EXPECT_TRUE(r > 1 / 1.5 && r < 1.5, "0.39 m/s: scooping force per kg of content within "
                                            "1.5x of direct flow's (about equal)");
    }
    double med[MAXP];
    memcpy(med, sc[1].force, sizeof med);
    qsort(med, (size_t)sc[1].n, sizeof *med, cmp_dbl);
    const double m = sc[1].n ? (sc[1].n % 2 ? med[sc[1].n / 2]
                                            : 0.5 * (med[sc[1].n / 2 - 1] + med[sc[1].n / 2]))
                             : NAN;
    printf("1.58 m/s: median scooping pass %.3f N = %.2fx the direct flow's %.3f N at 0.3 kg/s "
           "(book: several times)\n", m, m / Fd[1], Fd[1]);
    EXPECT_TRUE(sc[1].n >= 5 && m > 2.5 * Fd[1], "1.58 m/s: the median scooping pass takes more "
                                                 "than 2.5x the direct-flow force (several times)");
    return check_summary();
}
