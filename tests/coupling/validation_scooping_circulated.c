/* Validation (long): the scooping boot in a STEADY STATE (#19), against the book (ch. 11: about
 * 6 W at 0.39 and 143 W at 1.58 m/s of extra input, "recalculated" from the digging force; the
 * force ~6x at 1.58 m/s). examples/scooping-circulated-*.yaml: the shaped boot's 10 000 spheres
 * and 1.2 kg more fed over the first 2 s, the belt as a DEM surface, and `elevsim fill
 * --circulate` returning the discharge into the down shaft above the boot, so 3.2 kg circulate:
 *  1. the run at 1.58 m/s for 7 s, measured over 3-7 s (1.7 belt loops), and at 0.39 m/s for
 *     24 s, measured over 12-24 s (the first returns reach the boot after ~6 s there; over
 *     3-7 s its bed still fell from 1.06 to 0.85 kg); argv[1] scales the durations;
 *  2. the empty elevator's power at the same converter frequency over the same window;
 *  3. per speed: the extra input (loaded - empty), its scatter (the standard deviation of its
 *     means over successive bucket pitches), the boot bed (mass below the boot axis) in the
 *     window's two halves, and the mean digging force F_hs of the passes through the boot wrap
 *     that close in the window (the filling observer's A / path), also converted as the book
 *     words it (F v / (eta_motor eta_gear), 0.60 x 0.75 [assumed]).
 * Asserts what must hold: the boot bed is steady (its two half-window means within 15 %), the
 * buckets lift material (passes with content), scooping adds input at both speeds and more at
 * 1.58 m/s, and a bucket meets more digging force at 1.58 than at 0.39 m/s. The book's figures
 * are printed beside ours, not asserted (docs/validation.md gives both). */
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

int main(int argc, char **argv)
{
    const double scale = argc > 1 ? atof(argv[1]) : 1.0;
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    if (!src || !bin) {
        EXPECT_TRUE(0, "ELEVSIM_SOURCE_DIR and ELEVSIM_BINARY_DIR set (ctest does)");
        return check_summary();
    }
    const double v[2] = {0.39, 1.58}, f[2] = {20, 80};
    const double Ts[2] = {24 * scale, 7 * scale}, t0s[2] = {12 * scale, 3 * scale};
    double extra[2], force[2];
    for (int i = 0; i < 2; i++) {
        const double T = Ts[i], t0 = t0s[i];
        char cmd[8192], series[64], passes[64], json[64];
        snprintf(cmd, sizeof cmd,
                 "%s/elevsim fill %s/examples/scooping-circulated-%.2f.yaml --circulate "
                 "--duration-s %g --measure-from %g --no-plots --quiet --out scirc_%.2f > "
                 "scirc_%.2f.txt", bin, src, v[i], T, t0, v[i], v[i]);
        EXPECT_CODE(system(cmd), 0, "elevsim fill circulated scooping");
        snprintf(series, sizeof series, "scirc_%.2f_fill_series.csv", v[i]);
        snprintf(passes, sizeof passes, "scirc_%.2f_fill_passes.csv", v[i]);
        snprintf(json, sizeof json, "scirc_%.2f_fill_summary.json", v[i]);
        const double P = csv_mean(series, "power_W", t0, T), P0 = empty_power_window(f[i], v[i],
                                                                                      T, t0);
        const double b1 = csv_mean(series, "boot_bed_kg", t0, 0.5 * (t0 + T));
        const double b2 = csv_mean(series, "boot_bed_kg", 0.5 * (t0 + T), T);
        int np;
        force[i] = passes_mean(passes, 5, t0, &np);
        const double content = passes_mean(passes, 7, t0, &np);
        extra[i] = P - P0;
        printf("v = %.2f m/s, window %.2f .. %.2f s: loaded %.3f W, empty %.3f W, extra %.3f W "
               "(scatter over %g bucket pitches %.2f W; book ~%s W); boot bed %.3f / %.3f kg; %d "
               "passes: digging force F_hs %.3f N, content %.4f kg; F_hs v / (0.60 x 0.75) = "
               "%.1f W\n", v[i], t0, T, P, P0, extra[i], json_num(json, "power_pitch_means"),
               json_num(json, "power_sd_W"), i ? "143" : "6", b1, b2, np, force[i], content,
               force[i] * v[i] / 0.45);
        EXPECT_REL(b2, b1, 0.15, "the boot bed is steady over the window (kg)");
        EXPECT_TRUE(np > 0 && content > 0, "the buckets lift material");
        EXPECT_TRUE(extra[i] > 0, "scooping adds electric input");
    }
    printf("ratio 1.58 / 0.39 m/s: extra input %.3g (book 23.8), digging force %.3g (book ~6)\n",
           extra[1] / extra[0], force[1] / force[0]);
    EXPECT_TRUE(extra[1] > extra[0], "more extra input at 1.58 than at 0.39 m/s");
    EXPECT_TRUE(force[1] > force[0], "more digging force at 1.58 than at 0.39 m/s");
    return check_summary();
}
