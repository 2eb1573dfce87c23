/* Validation (long): the extra electric input due to scooping a SETTLED 10 000-sphere boot at
 * 0.39 and 1.58 m/s against the book (ch. 11: about 6 W and 143 W, ratio 23.8), in the boot
 * SHAPED TO THE BUCKETS' PATH (examples/validation-scooping-boot-*.yaml: casing.boot_clearance_m
 * 0.012, a half-cylinder trough of radius 0.221 m about the boot axis, [assumed]; the flat boot
 * of the default casing lets 2 kg spread below the buckets, who then dig 17 mm only):
 *  1. `elevsim run examples/validation-scooping-boot-0.39.yaml --settle 0.6 --save-restart`:
 *     the bed settles for 0.6 s with the machine parked (surface z = -0.163 m: the sweep reaches
 *     46 mm into it, 1.29 kg of the 2.01 kg lie in the swept annulus);
 *  2. from that restart, the coupled run at 0.39 m/s for 2.4 s and at 1.58 m/s for 1.5 s; mean
 *     electric power over whole bucket passages (pitch 0.2214 m / belt speed: 0.58 s and 0.144
 *     s) counted back from the end: 4 at 0.39 (0.07-2.4 s), 6 at 1.58 (0.64-1.5 s); T =
 *     argv[1] scales the durations and windows;
 *  3. the empty elevator's power at the same converter frequency over the same window (the drive
 *     train alone, same machine, no loads).
 * Asserts what must hold: the settled bed reaches at least 30 mm into the buckets' sweep (what
 * the shaped boot is for), each run's energy audit closes within 2 % of the electric input and
 * scooping adds input at both speeds, more at 1.58 m/s; and the buckets of the first passage,
 * which dig the settled bed, meet more than twice the digging resistance at 1.58 m/s as at
 * 0.39 (book ~6x; a rate-independent drag would give 1x). The run is also printed passage by
 * passage (pitch / speed): at 1.58 m/s the buckets lift most of the bed within the run, so the
 * window's mean is that of a boot being emptied. The book's 6 W / 143 W / 23.8 are
 * printed, not asserted (docs/coupled-run.md gives our figures and the reasons they differ). */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scooping_support.h"


int main(int argc, char **argv)
{
    const double scale = argc > 1 ? atof(argv[1]) : 1.0;
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    const double v[2] = {0.39, 1.58}, f[2] = {20, 80}, book[2] = {6, 143};
    const double T[2] = {2.4 * scale, 1.5 * scale}, t0[2] = {0.07 * scale, 0.64 * scale};
    char cmd[8192];
    snprintf(cmd, sizeof cmd,
             "%s/elevsim run %s/examples/validation-scooping-boot-0.39.yaml --settle 0.6 "
             "--save-restart scoop_settled.h5 --duration 0.001 --no-plots --quiet --out "
             "scoop_settle > scoop_settle.txt", bin, src);
    EXPECT_CODE(system(cmd), 0, "settling run");
    double extra[2], first[2], dig1[2];
    for (int i = 0; i < 2; i++) {
        char json[512], csv[512];
        snprintf(json, sizeof json, "scoop_%.2f_summary.json", v[i]);
        snprintf(csv, sizeof csv, "scoop_%.2f_series.csv", v[i]);
        snprintf(cmd, sizeof cmd,
                 "%s/elevsim run %s/examples/validation-scooping-boot-%.2f.yaml --restart "
                 "scoop_settled.h5 --duration %g --no-plots --quiet --out scoop_%.2f > "
                 "scoop_%.2f.txt", bin, src, v[i], T[i], v[i], v[i]);
        EXPECT_CODE(system(cmd), 0, "elevsim run scooping from the settled bed");
        const double P = csv_mean(csv, "power_W", t0[i], T[i]);
        const double P0 = empty_power_window(f[i], v[i], T[i], t0[i]);
        extra[i] = P - P0;
        printf("v = %.2f m/s, window %.2f .. %.2f s: loaded %.3f W, empty %.3f W, extra %.3f W "
               "(book ~%.0f W); dig depth %.1f mm, k_phi %.3f, digging resistance %.4g N\n",
               v[i], t0[i], T[i], P, P0, extra[i], book[i], 1e3 * json_num(json, "dig_depth_m"),
               json_num(json, "filling_factor_mean"),
               csv_mean(csv, "fill_resistance_N", t0[i], T[i]) +
                   csv_mean(csv, "boot_resistance_N", t0[i], T[i]));
        /* bucket passage by passage (pitch / speed): the first digs the settled bed, the later
         * ones what the buckets before them left in the sweep (at 1.58 m/s ten buckets lift
         * most of the 2 kg within the run) */
        const double Tp = 0.2214 / v[i];
        printf("  passage   window [s]      extra [W]   digging resistance [N]\n");
        for (int k = 0; (k + 1) * Tp <= T[i] + 1e-9; k++) {
            const double a = k * Tp, b = (k + 1) * Tp;
            const double xk = csv_mean(csv, "power_W", a, b) - empty_power_window(f[i], v[i], b, a);
            const double dk = csv_mean(csv, "boot_resistance_N", a, b);
            if (k == 0) first[i] = xk, dig1[i] = dk;
            printf("  %7d   %.3f-%.3f   %9.2f   %9.2f\n", k, a, b, xk, dk);
        }
        EXPECT_TRUE(extra[i] > 0, "scooping adds electric input");
        EXPECT_TRUE(json_num(json, "dig_depth_m") > 0.030,
                    "the settled bed reaches > 30 mm into the buckets' sweep (shaped boot)");
        EXPECT_ABS(json_num(json, "relative"), 0, 0.02, "energy audit residual / electric in");
    }
    printf("ratio of the extra input 1.58 / 0.39 m/s: %.3g (book 23.8)\n", extra[1] / extra[0]);
    printf("first passage (the settled bed): extra %.2f / %.2f W (ratio %.3g), digging resistance "
           "%.2f / %.2f N (ratio %.3g; book: the digging force is ~6x at 1.58 m/s)\n",
           first[0], first[1], first[1] / first[0], dig1[0], dig1[1], dig1[1] / dig1[0]);
    EXPECT_TRUE(dig1[1] > 2 * dig1[0], "a bucket digging the settled bed meets more than twice "
                                       "the resistance at 1.58 as at 0.39 m/s (book ~6x)");
    EXPECT_TRUE(extra[1] > extra[0], "more extra input at 1.58 than at 0.39 m/s");
    return check_summary();
}
