/* Validation (long): direct-flow filling drag at 0.39, 0.79 and 1.58 m/s (book eq 4.11,
 * F_s = V_k k_phi rho_v (v_1 + v) v / t_k = q (v_1 + v): the stream's momentum flux, q the mass
 * flow the buckets take, brought from the entry speed -v_1 to the belt speed v).
 * Runs `elevsim run examples/validation-directflow-V.yaml` (0.3 kg/s down the feed chute) for
 * 2.5 / 2.0 / 1.5 s (x argv[1]) and reads from the summary: the filling resistance of the
 * up-leg buckets below z = 0.65 m (the particles' power against the buckets' motion minus the
 * power of lifting their present content, / v; mean over the second half), the entry speed v_1
 * (mass-weighted downward speed of the particles when first seen inside an up-leg bucket) and
 * the content per bucket m_b above the feed (so q_kept = m_b v / t_k).
 * Asserts: the resistance equals eq 4.11 with the FED flow, q = 0.3 kg/s, within 30 % (the
 * whole stream strikes the buckets and is brought up to belt speed, also the part that later
 * spills back into the boot), and exceeds eq 4.11 with the kept flow q_kept (the book's
 * V_k k_phi rho_v v / t_k), by the spilled part. Tolerance 30 %: v_1 is an entry speed read
 * every 1 ms, the content box misses particles heaped above the rim, and spill and impacts
 * fluctuate over the 4-10 passages of the window. Each run's energy audit within 2 %. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scooping_support.h"

int main(int argc, char **argv)
{
    const double scale = argc > 1 ? atof(argv[1]) : 1.0, q_feed = 0.3; /* kg/s, the examples */
    const char *src = getenv("ELEVSIM_SOURCE_DIR"), *bin = getenv("ELEVSIM_BINARY_DIR");
    const double v[3] = {0.39, 0.79, 1.58}, T[3] = {2.5, 2.0, 1.5};
    for (int i = 0; i < 3; i++) {
        char cmd[8192], json[512];
        snprintf(json, sizeof json, "df_%.2f_summary.json", v[i]);
        snprintf(cmd, sizeof cmd,
                 "%s/elevsim run %s/examples/validation-directflow-%.2f.yaml --duration %g "
                 "--no-plots --quiet --out df_%.2f > df_%.2f.txt", bin, src, v[i], T[i] * scale,
                 v[i], v[i]);
        EXPECT_CODE(system(cmd), 0, "elevsim run direct flow");
        const double F = json_num(json, "fill_resistance_N"), v1 = json_num(json, "entry_speed_v1_m_s");
        const double vb = json_num(json, "belt_speed_m_s"), mb = json_num(json, "content_per_bucket_kg");
        const double tk = json_num(json, "bucket_pitch_m"), q_kept = mb * vb / tk;
        const double F_fed = q_feed * (v1 + vb), F_kept = json_num(json, "eq_4_11_drag_N");
        printf("v = %.2f m/s: resistance %.4g N (boot %.4g N); v_1 = %.3g m/s; kept %.4g kg per "
               "bucket = %.3g kg/s of %.2g fed (k_phi %.3f); eq 4.11 with the fed flow %.4g N, "
               "with the kept flow %.4g N\n", vb, F, json_num(json, "boot_resistance_N"), v1, mb,
               q_kept, q_feed, json_num(json, "filling_factor_mean"), F_fed, F_kept);
        EXPECT_REL(F, F_fed, 0.30, "up-leg filling resistance vs eq 4.11 with the fed flow [N]");
        EXPECT_TRUE(F > F_kept, "resistance above eq 4.11 with the kept flow (spill)");
        EXPECT_ABS(json_num(json, "relative"), 0, 0.02, "energy audit residual / electric in");
    }
    return check_summary();
}
