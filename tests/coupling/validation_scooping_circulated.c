/* Validation (long): the scooping boot in a STEADY STATE (#19), against the book (ch. 11: about
 * 6 W at 0.39 and 143 W at 1.58 m/s of extra input, "recalculated" from the digging force; the
 * force ~6x at 1.58 m/s). examples/scooping-circulated-*.yaml: the shaped boot's 10 000 spheres
 * and 1.2 kg more fed over the first 2 s, the belt as a DEM surface, and `elevsim fill
 * --circulate` returning the discharge into the down shaft above the boot, so 3.2 kg circulate.
 *
 * Three ctest entries share this program (so `ctest -L long -j2` runs the two speeds at once):
 *   <0.39|1.58> [scale]  the run at that speed (1.58 m/s for 7 s, measured over 3-7 s, 1.7 belt
 *                        loops; 0.39 m/s for 24 s, measured over 12-24 s: the first returns reach
 *                        the boot after ~6 s there, and over 3-7 s its bed still fell from 1.06 to
 *                        0.85 kg); scale multiplies the durations. The run checkpoints every 0.5 s
 *                        of simulated time, and a test started again
 *                        (after a timeout or a kill) resumes from that checkpoint (removed
 *                        when the run completes);
 *   ratio [scale]        reads both runs' outputs (ctest fixture) and compares the speeds.
 * Per speed: the extra input (loaded - the empty elevator's power at the same converter frequency
 * over the same window), its scatter (the standard deviation of its means over successive bucket
 * pitches), the boot bed (mass below the boot axis) in the window's two halves, and the mean
 * digging force F_hs of the passes through the boot wrap that close in the window (the filling
 * observer's A / path), also converted as the book words it (F v / (eta_motor eta_gear),
 * 0.60 x 0.75 [assumed]).
 * Asserts what must hold: the boot bed is steady (its two half-window means within 15 %), the
 * buckets lift material (passes with content), scooping adds input at both speeds and more at
 * 1.58 m/s, and a bucket meets more digging force at 1.58 than at 0.39 m/s. The book's figures
 * are printed beside ours, not asserted (docs/validation.md gives both). */
#include <unistd.h>

#include "check.h"
#include "scooping_support.h"

/* Mean of a passes-CSV column over the passes that closed at t_out >= t0, and their count. */
static double passes_mean(const char *path, int col, double t0, int *n)
{
    FILE *f = fopen(path, "r");
    *n = 0;
    if (!f) return NAN;
    static char line[1024];
    double s = 0;
    if (!fgets(line, sizeof line, f)) line[0] = 0; /* header */
    while (fgets(line, sizeof line, f)) {
        double v[12] = {0};
        char *p = line;
        for (int k = 0; k < 11 && p; k++, p = strchr(p, ',')) v[k] = atof(p += k > 0);
        if (v[2] >= t0) s += v[col], (*n)++;
    }
    fclose(f);
    return *n ? s / *n : NAN;
}

typedef struct {
    double v, f, T, t0; /* belt speed [m/s], converter [Hz], run length and window start [s] */
} speed_case;

static speed_case case_of(int i, double scale)
{
    const speed_case c[2] = {{0.39, 20, 24, 12}, {1.58, 80, 7, 3}};
    speed_case s = c[i];
    s.T *= scale, s.t0 *= scale;
    return s;
}

/* The run, resumed from its checkpoint when an earlier attempt left one. */
static int run_speed(const speed_case *c)
{
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    char ckpt[64], resume[96] = "", cmd[8192];
    snprintf(ckpt, sizeof ckpt, "scirc_%.2f_checkpoint.h5", c->v);
    if (access(ckpt, R_OK) == 0) snprintf(resume, sizeof resume, " --resume %s", ckpt);
    snprintf(cmd, sizeof cmd,
             "%s/elevsim fill %s/examples/scooping-circulated-%.2f.yaml --circulate "
             "--duration-s %g --measure-from %g --checkpoint-every-s 0.5 --checkpoint %s%s "
             "--no-plots --quiet --out scirc_%.2f > scirc_%.2f.txt",
             bin, src, c->v, c->T, c->t0, ckpt, resume, c->v, c->v);
    const int rc = system(cmd);
    if (rc == 0) remove(ckpt); /* a finished run starts afresh next time (new code, new state) */
    return rc;
}

/* One speed's figures from its outputs; returns the extra input, sets the digging force. */
static double report_speed(const speed_case *c, double *force, int assert_steady)
{
    char series[64], passes[64], json[64];
    snprintf(series, sizeof series, "scirc_%.2f_fill_series.csv", c->v);
    snprintf(passes, sizeof passes, "scirc_%.2f_fill_passes.csv", c->v);
    snprintf(json, sizeof json, "scirc_%.2f_fill_summary.json", c->v);
    const double P = csv_mean(series, "power_W", c->t0, c->T);
    const double P0 = empty_power_window(c->f, c->v, c->T, c->t0);
    const double b1 = csv_mean(series, "boot_bed_kg", c->t0, 0.5 * (c->t0 + c->T));
    const double b2 = csv_mean(series, "boot_bed_kg", 0.5 * (c->t0 + c->T), c->T);
    int np;
    *force = passes_mean(passes, 5, c->t0, &np);
    const double content = passes_mean(passes, 7, c->t0, &np), extra = P - P0;
    printf("v = %.2f m/s, window %.2f .. %.2f s: loaded %.3f W, empty %.3f W, extra %.3f W "
           "(scatter over %g bucket pitches %.2f W; book ~%s W); boot bed %.3f / %.3f kg; %d "
           "passes: digging force F_hs %.3f N, content %.4f kg; F_hs v / (0.60 x 0.75) = %.1f W\n",
           c->v, c->t0, c->T, P, P0, extra, json_num(json, "power_pitch_means"),
           json_num(json, "power_sd_W"), c->v > 1 ? "143" : "6", b1, b2, np, *force, content,
           *force * c->v / 0.45);
    if (assert_steady) {
        EXPECT_REL(b2, b1, 0.15, "the boot bed is steady over the window (kg)");
        EXPECT_TRUE(np > 0 && content > 0, "the buckets lift material");
        EXPECT_TRUE(extra > 0, "scooping adds electric input");
    }
    return extra;
}

int main(int argc, char **argv)
{
    const double scale = argc > 2 ? atof(argv[2]) : 1.0;
    if (!getenv("ELEVSIM_SOURCE_DIR") || !getenv("ELEVSIM_BINARY_DIR") || argc < 2) {
        EXPECT_TRUE(0, "ELEVSIM_SOURCE_DIR, ELEVSIM_BINARY_DIR (ctest sets them) and a mode");
        return check_summary();
    }
    if (strcmp(argv[1], "ratio") != 0) {
        const speed_case c = case_of(atof(argv[1]) > 1.0, scale);
        EXPECT_CODE(run_speed(&c), 0, "elevsim fill circulated scooping");
        double force;
        report_speed(&c, &force, 1);
        return check_summary();
    }
    double extra[2], force[2];
    for (int i = 0; i < 2; i++) {
        const speed_case c = case_of(i, scale);
        extra[i] = report_speed(&c, &force[i], 0);
    }
    printf("ratio 1.58 / 0.39 m/s: extra input %.3g (book 23.8), digging force %.3g (book ~6)\n",
           extra[1] / extra[0], force[1] / force[0]);
    EXPECT_TRUE(extra[1] > extra[0], "more extra input at 1.58 than at 0.39 m/s");
    EXPECT_TRUE(force[1] > force[0], "more digging force at 1.58 than at 0.39 m/s");
    return check_summary();
}
