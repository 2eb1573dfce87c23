/* elevsim design (cpl/design.h) against references it does not compute itself:
 *  1. the grain elevator (examples/grain-elevator-design.yaml): the lift power by hand
 *     (m' g dH) against the drive train's own account of the bucket loads' work, which it
 *     integrates from the forces (the "other load work" row is their difference); the energy
 *     account closing on the breakdown; the head-shaft power within the hand rule's band, 1.0 ..
 *     1.3 x Q H / 367 (the engineer's rule, an outside reference); the capacity the case gives
 *     (24 t/h at the nameplate's 2.5 m/s); the interval around the power; a self-contained HTML
 *     report (the plots inline);
 *  2. a validation-elevator case whose belt slips at low take-up force (drum friction 0.06): the
 *     smallest feasible force of the dynamic take-up sizing against the capstan (Euler-Eytelwein)
 *     with the steady run's own head tensions, an independent static estimate;
 *  3. a take-up sizing whose feasible set has a gap (the grain elevator's up leg near a span
 *     resonance at 1100 N: 22.7 mm against a 21 mm limit, 19.9 mm at 1000 N, 23.9 mm at 900 N),
 *     reported as the set it is by `elevsim sweep`, and the interval logic on a made-up sequence;
 *  4. bad input: an unknown design key, a frequency outside the converter, named with file and
 *     line;
 *  5. the digging map's fit (elevsim design --fit-digging) on made-up fill summaries whose passes
 *     follow F = 3 + 2 v^2 N with a +/- 0.5 N scatter: F0 and c recovered; applied to the
 *     validation elevator, the map's power row is F s v / t_k by hand; with the boot bed (fill
 *     level) as a third variable, F = 3 + 2 v^2 + 1.5 (m - m_ref) over three runs (0.5 m/s at
 *     1.0 kg, 1.5 m/s at 1.0 and 1.6 kg): F0, c and k recovered, the map applied at a bed of
 *     1.6 kg by hand, a bed outside the runs' range fails its check, and design.boot_bed_kg
 *     without a bed term is refused with the key;
 *  6. the comparison with a coupled run (cpl_design_add_coupled) on made-up summaries 8 % and
 *     15 % off the design's electric input: pass and fail against the 10 % tolerance, the speed
 *     check, a summary without a key refused with file and key;
 *  7. the resistance sum (closed forms written apart from the drive's energy account) against
 *     the breakdown's lift and eq 4.11 rows on the grain elevator. */
#include "check.h"
#include "scooping_support.h"

#include <cpl/design.h>
#include <mdl/drive_sweep.h>

static char src[2048], bin[2048];

static int sh(const char *fmt, const char *a, const char *b)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, fmt, bin, a, b);
    const int rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static long file_text(const char *path, char *buf, long n)
{
    FILE *f = fopen(path, "r");
    if (!f) return buf[0] = 0, -1;
    const long k = (long)fread(buf, 1, n - 1, f);
    fclose(f);
    buf[k] = 0;
    return k;
}

static void grain(void)
{
    char ex[4096];
    snprintf(ex, sizeof ex, "%s/examples/grain-elevator-design.yaml", src);
    EXPECT_CODE(sh("%s/elevsim design %s -o %s --quiet > design_grain.txt", ex, "design_grain"), 0,
                "elevsim design on the grain elevator: every check passes");
    const char *j = "design_grain_design.json";
    const double lift = json_num(j, "lift_W"), other = json_num(j, "other_load_work_W");
    const double P = json_num(j, "electric_W"), head = json_num(j, "head_shaft_W");
    const double hand = json_num(j, "hand_lift_W"), Q = json_num(j, "mass_rate_t_h");
    printf("grain: electric %.1f W, head shaft %.1f W, lift %.1f W, other load work %.2f W, "
           "Q H / 367 %.1f W (x %.3f), %.3f t/h, interval %.1f .. %.1f W\n", P, head, lift, other,
           hand, head / hand, Q, json_num(j, "power_lo_W"), json_num(j, "power_hi_W"));
    EXPECT_ABS(other / lift, 0, 0.005, "the drive's load work is the lift by hand + eq 4.11 (rel)");
    EXPECT_ABS(json_num(j, "audit_residual_W") / P, 0, 1e-3, "the breakdown adds up (rel)");
    EXPECT_TRUE(head >= 1.0 * hand && head <= 1.3 * hand, "head shaft within 1.0 .. 1.3 Q H / 367");
    EXPECT_REL(Q, 24 * 2.545 / 2.5, 0.01, "the case's 24 t/h (k_phi at 2.5 m/s, run at 2.545)");
    EXPECT_TRUE(json_num(j, "power_lo_W") < P && P < json_num(j, "power_hi_W"),
                "the interval holds the power");
    /* the resistance sum, closed forms written apart from the drive's energy account: its lift
     * to the drum's top on the pitch line lacks only the content's lever arm e (58.7 mm of the
     * 11.7 m); its feed is eq 4.11 as the breakdown's row */
    const double rl = json_num(j, "resistance_sum_lift_W"), rf = json_num(j, "resistance_sum_feed_W");
    const double fill = json_num(j, "direct_flow_filling_W");
    printf("grain: resistance sum lift %.2f W (breakdown %.2f W), feed %.3f W (%.3f W), shaft "
           "%.1f W, electric %.1f W\n", rl, lift, rf, fill, json_num(j, "resistance_sum_shaft_W"),
           json_num(j, "resistance_sum_electric_W"));
    const double Hl = json_num(j, "lift_m");
    EXPECT_REL(rl, lift * (Hl - 0.0587) / Hl, 1e-4,
               "the resistance sum's lift is the breakdown's less the lever arm's height");
    EXPECT_REL(rf, fill, 1e-6, "the resistance sum's feed is eq 4.11's row");
    /* the bolts: the scan over the wrap against its closed form, max over phi of m v^2 / R -
     * m g cos(phi) + (M_g / h_b) |sin(phi)| = m v^2 / R + sqrt((m g)^2 + (M_g / h_b)^2), with
     * the grain bucket's 1.2 kg, 0.125 m projection, bolts at half its 0.11 m height, 2 bolts */
    const double mc = json_num(j, "bucket_content_kg"), e = json_num(j, "content_offset_m");
    const double vb = json_num(j, "belt_speed_m_s"), g = 9.81, m = 1.2 + mc;
    const double Mg = g * (1.2 * 0.0625 + mc * e), hb = 0.055;
    const double bolt_hand = (m * vb * vb / (0.30 + e) + hypot(m * g, Mg / hb)) / 2;
    printf("grain: bolt pull-out head wrap %.3f N (closed form %.3f N), up leg %.3f N, largest "
           "%.3f N\n", json_num(j, "bolt_head_N"), bolt_hand, json_num(j, "bolt_up_N"),
           json_num(j, "bolt_load_N"));
    EXPECT_REL(json_num(j, "bolt_head_N"), bolt_hand, 1e-4, "the head wrap's bolt load (N)");
    static char html[1 << 21];
    file_text("design_grain_design.html", html, sizeof html);
    int imgs = 0;
    for (const char *p = html; (p = strstr(p, "data:image/png;base64,")); p++) imgs++;
    printf("grain: HTML %zu bytes, %d inline plots\n", strlen(html), imgs);
    EXPECT_TRUE(imgs == 4, "the four plots inline in the HTML");
    EXPECT_TRUE(strstr(html, "<h2>Verdicts</h2>") != NULL, "the verdicts in the HTML");
    EXPECT_TRUE(strstr(html, "Against the hand calculation") != NULL, "the hand rule in the HTML");
    EXPECT_TRUE(strstr(html, "The sum of the resistances") != NULL, "and the resistance sum");
    EXPECT_TRUE(strstr(html, "<td class=\"pass\">") != NULL, "verdict cells marked");
    EXPECT_TRUE(strstr(html, "src=\"http") == NULL && strstr(html, "<script") == NULL,
                "self-contained: nothing fetched, no script");
}

static void slip(void)
{
    FILE *f = fopen("design_slip.yaml", "w");
    fputs("machine: validation-elevator\noverrides:\n  belt_drum_friction: 0.06\nrun:\n"
          "  duration_s: 3\n  initial_speed_m_s: 0.98\nschedule:\n  - [0, 50]\nload:\n"
          "  filling_factor: 0.6\n  bucket_volume_m3: 3.5e-4\n  bulk_density_kg_m3: 1070\n"
          "  feed_height_m: 0.35\n  drop_height_m: 0.1\n  chute_angle_deg: 45\n"
          "  direct_flow: true\ndesign:\n  takeup_min_N: 60\n  takeup_max_N: 200\n"
          "  takeup_step_N: 10\n  deflection_limit_m: 0.5\n  uncertainty_rel: 0\n", f);
    fclose(f);
    EXPECT_CODE(sh("%s/elevsim design %s -o %s --quiet > design_slip.txt", "design_slip.yaml",
                   "design_slip"), 0, "elevsim design on the slipping case");
    const char *j = "design_slip_design.json";
    const double cap = json_num(j, "capstan_min_N"), fmin = json_num(j, "takeup_min_N");
    printf("slip: capstan with the run's tensions %.1f N, smallest feasible force %.0f N "
           "(step 10 N)\n", cap, fmin);
    EXPECT_TRUE(fmin >= cap - 1e-9 && fmin <= cap + 10 + 0.05 * cap,
                "the sizing's smallest slip-free force is the capstan's, within one step + 5 %");
}

static void gap(void)
{
    char ex[4096], out[1 << 16];
    snprintf(ex, sizeof ex, "%s/examples/grain-elevator-drive.yaml", src);
    EXPECT_CODE(sh("%s/elevsim sweep --case %s --no-speeds --takeup-min-N 900 --takeup-max-N 1500 "
                   "--takeup-step-N 100 --deflection-limit-m 0.021 -o %s > design_gap.txt", ex,
                   "design_gap"), 0, "elevsim sweep with a deflection limit");
    file_text("design_gap.txt", out, sizeof out);
    const char *line = strstr(out, "feasible take-up force");
    printf("gap: %.90s\n", line ? line : "(no feasible line)");
    EXPECT_HAS(out, "feasible take-up force: 1000 N, 1200 .. 1500 N", "the set with its gap");
    EXPECT_HAS(out, "1100.0", "the failing force listed");
    const double x[7] = {1, 2, 3, 4, 5, 6, 7};
    const int ok[7] = {0, 1, 0, 1, 1, 0, 1};
    mdl_interval iv[4];
    char text[256];
    const int n = mdl_feasible_intervals(x, ok, 7, iv);
    mdl_intervals_format(iv, n, "N", text, sizeof text);
    EXPECT_CODE(n, 3, "three intervals");
    EXPECT_HAS(text, "2 N, 4 .. 5 N, 7 N", "as text");
}

static void refusals(void)
{
    FILE *f = fopen("design_bad.yaml", "w");
    fputs("machine: validation-elevator\nrun:\n  duration_s: 1\ndesign:\n  power_margn: 0.1\n", f);
    fclose(f);
    EXPECT_CODE(sh("%s/elevsim design %s -o %s --quiet 2> design_bad.txt", "design_bad.yaml",
                   "design_bad"), 1, "an unknown design key is refused");
    char msg[4096];
    file_text("design_bad.txt", msg, sizeof msg);
    EXPECT_HAS(msg, "design_bad.yaml:5", "the message names file and line");
    EXPECT_HAS(msg, "power_margn", "and the key");
    f = fopen("design_bad2.yaml", "w");
    fputs("machine: validation-elevator\nrun:\n  duration_s: 1\ndesign:\n  frequency_Hz: 150\n", f);
    fclose(f);
    EXPECT_CODE(sh("%s/elevsim design %s -o %s --quiet 2> design_bad2.txt", "design_bad2.yaml",
                   "design_bad2"), 1, "a frequency outside the converter is refused");
    file_text("design_bad2.txt", msg, sizeof msg);
    EXPECT_HAS(msg, "frequency_Hz 150 outside the converter's 20 .. 100 Hz", "and says why");
    EXPECT_TRUE(fopen("design_bad_design.html", "r") == NULL, "a refused design writes nothing");
}

/* A fill summary at speed v (boot bed `bed` kg when > 0) whose passes have mean force F +/- 0.5 N
 * (one pass before the window). */
static void summary_bed(const char *path, double v, double bed, double F)
{
    FILE *f = fopen(path, "w");
    fprintf(f, "{\"belt_speed_m_s\": %g, \"measure_window_s\": [1.0, 3.0], ", v);
    if (bed > 0) fprintf(f, "\"boot_bed_mean_kg\": %g, ", bed);
    fprintf(f, "\"pass\": [\n");
    fprintf(f, "  {\"t_out_s\": 0.5, \"force_mean_N\": 999, \"path_m\": 0.4},\n");
    fprintf(f, "  {\"t_out_s\": 1.5, \"force_mean_N\": %g, \"path_m\": 0.4},\n", F - 0.5);
    fprintf(f, "  {\"t_out_s\": 2.0, \"force_mean_N\": %g, \"path_m\": 0.4},\n", F);
    fprintf(f, "  {\"t_out_s\": 2.5, \"force_mean_N\": %g, \"path_m\": 0.4}]}\n", F + 0.5);
    fclose(f);
}

static void summary(const char *path, double v, double F) { summary_bed(path, v, 0, F); }

static const char *DIG_CASE =
    "machine: validation-elevator\nrun:\n  duration_s: 3\n  initial_speed_m_s: 0.98\n"
    "schedule:\n  - [0, 50]\nload:\n  filling_factor: 0.4\n  bucket_volume_m3: 3.5e-4\n"
    "  bulk_density_kg_m3: 1070\n  feed_height_m: 0.65\n  drop_height_m: 0.01\n"
    "  direct_flow: false\ndesign:\n  uncertainty_rel: 0\n  takeup_min_N: 150\n"
    "  takeup_max_N: 250\n  takeup_step_N: 50\n";

/* The fill level as the map's third variable: three runs, F = 3 + 2 v^2 + 1.5 (m - m_ref). */
static void digging_bed(void)
{
    const double v[3] = {0.5, 1.5, 1.5}, m[3] = {1.0, 1.0, 1.6}, mref = 3.6 / 3;
    for (int i = 0; i < 3; i++) {
        char p[64];
        snprintf(p, sizeof p, "digb_%d.json", i);
        summary_bed(p, v[i], m[i], 3 + 2 * v[i] * v[i] + 1.5 * (m[i] - mref));
    }
    EXPECT_CODE(sh("%s/elevsim design --fit-digging digb_0.json digb_1.json digb_2.json > %s%s",
                   "digb_fit.txt", ""), 0, "the fit with the bed runs");
    char out[8192];
    file_text("digb_fit.txt", out, sizeof out);
    printf("%s", out);
    const char *a = strstr(out, "F0_N: "), *b = strstr(out, "c_N_s2_m2: "),
               *k = strstr(out, "bed_N_kg: "), *r = strstr(out, "bed_ref_kg: ");
    EXPECT_ABS(a ? atof(a + 6) : NAN, 3, 1e-9, "F0 recovered at the mean bed (N)");
    EXPECT_ABS(b ? atof(b + 11) : NAN, 2, 1e-9, "c recovered (N s2/m2)");
    EXPECT_ABS(k ? atof(k + 10) : NAN, 1.5, 1e-9, "k recovered (N/kg)");
    EXPECT_ABS(r ? atof(r + 12) : NAN, mref, 1e-6, "about the runs' mean bed (kg)");
    EXPECT_HAS(out, "bed_range_kg: [1, 1.6]", "over the runs' beds");
    const char *sect = strstr(out, "  digging:");
    for (int q = 0; q < 2; q++) {
        FILE *f = fopen("design_digb.yaml", "w");
        fputs(DIG_CASE, f);
        fprintf(f, "  boot_bed_kg: %g\n%s", q ? 2.5 : 1.6, sect ? sect : "");
        fclose(f);
        EXPECT_CODE(sh("%s/elevsim design %s -o %s --quiet > design_digb.txt", "design_digb.yaml",
                       "design_digb"), q ? 3 : 0, q ? "a bed beyond the map: a failed check (exit 3)"
                                                    : "a design with the bed term");
        const char *j = "design_digb_design.json";
        const double vb = json_num(j, "belt_speed_m_s"), dig = json_num(j, "scooping_digging_W");
        const double hand = (3 + 2 * vb * vb + 1.5 * ((q ? 2.5 : 1.6) - mref)) * 0.4 * vb /
                            (3.9854 / 18);
        printf("bed %.1f kg: digging row %.4f W, by hand %.4f W\n", q ? 2.5 : 1.6, dig, hand);
        if (!q) EXPECT_REL(dig, hand, 0.01, "the digging row at 1.6 kg is F(v, m) s v / t_k");
    }
    char txt[65536];
    file_text("design_digb.txt", txt, sizeof txt);
    EXPECT_HAS(txt, "digging map covers the boot bed", "the bed's check is in the verdicts");
    FILE *f = fopen("design_digc.yaml", "w");
    fprintf(f, "%s  boot_bed_kg: 1.2\n  digging: {F0_N: 3, c_N_s2_m2: 2, path_m: 0.4, "
            "speed_range_m_s: [0.5, 1.5]}\n", DIG_CASE);
    fclose(f);
    EXPECT_CODE(sh("%s/elevsim design %s -o %s --quiet 2> design_digc.txt", "design_digc.yaml",
                   "design_digc"), 1, "boot_bed_kg without a bed term is refused");
    file_text("design_digc.txt", txt, sizeof txt);
    EXPECT_HAS(txt, "design_digc.yaml:19: design.boot_bed_kg: the digging map has no bed term",
               "naming file, line and key");
}

static void digging(void)
{
    const double v[3] = {0.5, 1.0, 1.5};
    for (int i = 0; i < 3; i++) {
        char p[64];
        snprintf(p, sizeof p, "dig_%d.json", i);
        summary(p, v[i], 3 + 2 * v[i] * v[i]);
    }
    EXPECT_CODE(sh("%s/elevsim design --fit-digging dig_0.json dig_1.json dig_2.json > %s%s",
                   "dig_fit.txt", ""), 0, "the fit runs");
    char out[8192];
    file_text("dig_fit.txt", out, sizeof out);
    printf("%s", out);
    const char *a = strstr(out, "F0_N: "), *b = strstr(out, "c_N_s2_m2: ");
    EXPECT_ABS(a ? atof(a + 6) : NAN, 3, 1e-9, "F0 recovered (N)");
    EXPECT_ABS(b ? atof(b + 11) : NAN, 2, 1e-9, "c recovered (N s2/m2)");
    EXPECT_CODE(sh("%s/elevsim design --fit-digging %s > %s 2>&1", "design_bad.yaml",
                   "dig_bad.txt"), 1, "a file without the summary's keys is refused");
    /* the map on a case: its power row by hand, F(v) s v / t_k with the run's belt speed */
    FILE *f = fopen("design_dig.yaml", "w");
    fputs("machine: validation-elevator\nrun:\n  duration_s: 3\n  initial_speed_m_s: 0.98\n"
          "schedule:\n  - [0, 50]\nload:\n  filling_factor: 0.4\n  bucket_volume_m3: 3.5e-4\n"
          "  bulk_density_kg_m3: 1070\n  feed_height_m: 0.65\n  drop_height_m: 0.01\n"
          "  direct_flow: false\ndesign:\n  uncertainty_rel: 0\n  takeup_min_N: 150\n"
          "  takeup_max_N: 250\n  takeup_step_N: 50\n", f);
    const char *sect = strstr(out, "  digging:");
    fputs(sect ? sect : "", f);
    fclose(f);
    EXPECT_CODE(sh("%s/elevsim design %s -o %s --quiet > design_dig.txt", "design_dig.yaml",
                   "design_dig"), 0, "a design with the map");
    const char *j = "design_dig_design.json";
    const double vb = json_num(j, "belt_speed_m_s"), dig = json_num(j, "scooping_digging_W");
    const double hand = (3 + 2 * vb * vb) * 0.4 * vb / (3.9854 / 18);
    printf("digging row %.4f W, by hand %.4f W at %.4f m/s\n", dig, hand, vb);
    EXPECT_REL(dig, hand, 0.01, "the digging row is F s v / t_k");
}

/* A coupled run's summary with the keys cpl_design_add_coupled reads (drop one: `skip`). */
static void coupled_summary(const char *path, double P, double v, const char *skip)
{
    static const char *const k[9] = {"simulated_s", "power_mean_W", "head_torque_mean_N_m",
                                     "belt_speed_m_s", "tension_max_N", "deflection_max_m",
                                     "slip_margin_min", "content_per_bucket_kg",
                                     "filling_factor_mean"};
    const double x[9] = {4, P, 0.6, v, 120, 0.002, 0.9, 0.06, 0.4};
    FILE *f = fopen(path, "w");
    fprintf(f, "{\"case\": \"made up\"");
    for (int i = 0; i < 9; i++)
        if (!skip || strcmp(skip, k[i])) fprintf(f, ", \"%s\": %.10g", k[i], x[i]);
    fprintf(f, "}\n");
    fclose(f);
}

/* The comparison with a coupled run (library calls on the digging case): within the tolerance
 * passes, beyond it fails, a summary without a key is refused naming file and key. */
static void coupled(void)
{
    cpl_design *d = NULL;
    EXPECT_CODE(cpl_design_create("design_dig.yaml", &d), CPL_OK, "the digging case reads");
    if (!d) return;
    EXPECT_TRUE(cpl_design_coupled_case(d, NULL) == NULL, "no coupled case given: NULL");
    EXPECT_CODE(cpl_design_run(d, NULL, NULL), CPL_OK, "it runs");
    const cpl_design_result *r = cpl_design_get_result(d);
    coupled_summary("cpl_bad.json", 1, 1, "deflection_max_m");
    EXPECT_CODE(cpl_design_add_coupled(d, "cpl_bad.json"), CPL_E_INPUT, "a key missing: refused");
    EXPECT_HAS(cpl_design_errmsg(d), "cpl_bad.json", "the message names the file");
    EXPECT_HAS(cpl_design_errmsg(d), "deflection_max_m", "and the key");
    const int n0 = r->n_checks;
    coupled_summary("cpl_near.json", r->electric_W / 1.08, r->belt_speed_m_s, NULL);
    EXPECT_CODE(cpl_design_add_coupled(d, "cpl_near.json"), CPL_OK, "a summary 8 % off");
    EXPECT_CODE(r->n_checks, n0 + 2, "two checks added");
    EXPECT_CODE(r->check[n0].verdict, CPL_VERDICT_PASS, "8 % is within the 10 % tolerance");
    EXPECT_CODE(r->check[n0 + 1].verdict, CPL_VERDICT_PASS, "the same belt speed");
    coupled_summary("cpl_far.json", r->electric_W / 1.15, 1.05 * r->belt_speed_m_s, NULL);
    EXPECT_CODE(cpl_design_add_coupled(d, "cpl_far.json"), CPL_OK, "a summary 15 % off");
    EXPECT_CODE(r->check[n0 + 2].verdict, CPL_VERDICT_FAIL, "15 % is not within 10 %");
    EXPECT_CODE(r->check[n0 + 3].verdict, CPL_VERDICT_FAIL, "5 % faster is another duty");
    char *md = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&md, &n);
    cpl_design_write_text(d, f);
    fclose(f);
    EXPECT_HAS(md, "## Against the coupled run", "the report has the comparison");
    free(md);
    cpl_design_free(&d);
}

int main(void)
{
    const char *s = getenv("ELEVSIM_SOURCE_DIR"), *b = getenv("ELEVSIM_BINARY_DIR");
    if (!s || !b) {
        EXPECT_TRUE(0, "ELEVSIM_SOURCE_DIR and ELEVSIM_BINARY_DIR set (ctest does)");
        return check_summary();
    }
    snprintf(src, sizeof src, "%s", s), snprintf(bin, sizeof bin, "%s", b);
    refusals();
    digging();
    digging_bed();
    coupled();
    gap();
    slip();
    grain();
    return check_summary();
}
