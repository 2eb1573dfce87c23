/* Air-spring take-up (drive/src/takeup/air_spring.c) against its closed form
 *   F(u) = A [p_0 (V_0 / (V_0 + A u))^n - p_a]
 * (polytropic gas, u positive down): the static force over the travel (rel 1e-12: the same
 * formula), the potential's derivative -dV/du = F (central difference, rel 1e-6), the machine
 * file keys (read, defaulted, overridden by flat name, refused), and the belt at rest on it: after 2 s of settling the leg tension at z = 0.55 m
 * balances half the spring's force at the settled travel plus the belt and buckets below
 * (static_tension.c's balance; tolerance 0.5 %). */
#include "drive_test.h"
#include "check.h"

#include <math.h>
#include <stdlib.h>
#include <unistd.h>

static double closed(double p0, double A, double V0, double n, double pa, double u)
{
    return A * (p0 * pow(V0 / (V0 + A * u), n) - pa);
}

static drive_params air(void)
{
    drive_params p = dt_machine();
    p.takeup = "air_spring";
    /* 200 N at nominal: p0 = 101325 + 200 / A with A = 2e-3 m^2 (a 50 mm bore), V0 = 0.5 l */
    const double par[5] = {101325 + 200 / 2e-3, 2e-3, 5e-4, 1.4, 101325};
    for (int k = 0; k < 5; k++) p.takeup_par[k] = par[k];
    return p;
}

static void static_force(void)
{
    drive_params p = air();
    const double *q = p.takeup_par;
    const double us[] = {-0.05, -0.02, 0.0, 0.01, 0.05};
    char what[96];
    for (size_t k = 0; k < sizeof us / sizeof us[0]; k++) {
        const double want = closed(q[0], q[1], q[2], q[3], q[4], us[k]);
        snprintf(what, sizeof what, "static force at travel %+.2f m [N]", us[k]);
        EXPECT_REL(drive_takeup_force(&p, us[k]), want, 1e-12, what);
        const drive_takeup_type *t = drive_takeup_type_find("air_spring");
        const double h = 1e-6, dV = (t->energy(&p, us[k] + h) - t->energy(&p, us[k] - h)) / (2 * h);
        snprintf(what, sizeof what, "-dV/du at travel %+.2f m [N]", us[k]);
        EXPECT_REL(-dV, want, 1e-6, what);
    }
    p.takeup_par[3] = 1.0; /* isothermal: the logarithmic potential */
    const drive_takeup_type *t = drive_takeup_type_find("air_spring");
    const double h = 1e-6, dV = (t->energy(&p, 0.02 + h) - t->energy(&p, 0.02 - h)) / (2 * h);
    EXPECT_REL(-dV, closed(q[0], q[1], q[2], 1.0, q[4], 0.02), 1e-6, "-dV/du, n = 1 [N]");
    p.takeup_travel_min_m = -0.3; /* V0 + A u_min < 0 */
    drive_ctx *c = NULL;
    EXPECT_CODE(drive_ctx_create(&p, &c), DRIVE_E_INPUT, "no gas left at the upper limit");
    if (c) EXPECT_HAS(drive_ctx_errmsg(c), "air_spring", "message names the type");
    drive_ctx_free(&c);
}

static void machine_keys(void)
{
    const char *yaml_keys[] = {"pressure_Pa", "area_m2", "volume_m3", "polytropic_index",
                               "ambient_pressure_Pa"};
    const drive_takeup_type *t = drive_takeup_type_find("air_spring");
    EXPECT_TRUE(t && t->n_params == 5, "air_spring registered with 5 parameters");
    for (int k = 0; t && k < 5; k++) EXPECT_HAS(t->params[k].key, yaml_keys[k], "machine key");
}

/* The validation elevator's machine file with its take-up section replaced by `section`,
 * loaded; returns the load's status (p filled on success, the message in msg). */
static int load_with_takeup(const char *section, drive_params *p, char *msg, size_t len)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char path[4096], tmp[] = "/tmp/elevsim_air_spring_XXXXXX";
    mdl_machine_path(m, "validation-elevator", path, sizeof path);
    FILE *in = fopen(path, "r");
    const int fd = mkstemp(tmp);
    FILE *out = fd >= 0 ? fdopen(fd, "w") : NULL;
    char line[1024];
    int skip = 0;
    while (in && out && fgets(line, sizeof line, in)) {
        if (!strncmp(line, "takeup:", 7)) skip = 1, fputs(section, out);
        else if (skip && line[0] != ' ') skip = 0;
        if (!skip) fputs(line, out);
    }
    if (in) fclose(in);
    if (out) fclose(out);
    int rc = mdl_machine_load(m, tmp, p);
    snprintf(msg, len, "%s", rc ? mdl_ctx_errmsg(m) : "");
    remove(tmp);
    mdl_ctx_free(&m);
    return rc;
}

static void machine_file(void)
{
    const char *sec = "takeup:\n  type: air_spring\n  pressure_Pa: 201325\n  area_m2: 0.002\n"
                      "  volume_m3: 0.0005\n  carriage_mass_kg: 5.0\n  travel_min_m: -0.05\n"
                      "  travel_max_m: 0.05\n";
    drive_params p;
    char msg[1024];
    EXPECT_CODE(load_with_takeup(sec, &p, msg, sizeof msg), 0, "air_spring machine file loads");
    EXPECT_TRUE(p.takeup && !strcmp(p.takeup, "air_spring"), "takeup.type = air_spring");
    EXPECT_REL(p.takeup_par[0], 201325, 0, "pressure_Pa");
    EXPECT_REL(p.takeup_par[3], 1.4, 0, "polytropic_index default");
    EXPECT_REL(p.takeup_par[4], 101325, 0, "ambient_pressure_Pa default");
    EXPECT_REL(drive_takeup_force(&p, 0.0), 200, 1e-12, "force at nominal from the file [N]");
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    EXPECT_CODE(mdl_machine_override(m, &p, "takeup_pressure_Pa", 151325, "test"), 0,
                "flat-name override takeup_pressure_Pa");
    EXPECT_REL(drive_takeup_force(&p, 0.0), 100, 1e-12, "force at nominal after it [N]");
    mdl_ctx_free(&m);
    const char *bad = "takeup:\n  type: air_spring\n  pressure_Pa: 201325\n  area_m2: 0.002\n"
                      "  volume_m3: 0.0005\n  force_N: 200\n  carriage_mass_kg: 5.0\n"
                      "  travel_min_m: -0.05\n  travel_max_m: 0.05\n";
    EXPECT_TRUE(load_with_takeup(bad, &p, msg, sizeof msg) != 0, "a gravity key is refused");
    EXPECT_HAS(msg, "force_N", "the message names it");
    const char *unk = "takeup:\n  type: hydraulic\n  carriage_mass_kg: 5.0\n"
                      "  travel_min_m: -0.05\n  travel_max_m: 0.05\n";
    EXPECT_TRUE(load_with_takeup(unk, &p, msg, sizeof msg) != 0, "an unknown type is refused");
    EXPECT_HAS(msg, "air_spring", "the message lists the types");
}

static void belt_at_rest(void)
{
    drive_params p = air();
    drive_ctx *c = dt_create(&p);
    dt_advance(c, 2.0); /* converter off: the belt settles under gravity and the air spring */
    double u;
    drive_get_drum_state(c, NULL, NULL, &u);
    int n = 0;
    drive_get_tension(c, NULL, NULL, &n);
    double *s = malloc(n * sizeof *s), *T = malloc(n * sizeof *T);
    drive_get_tension(c, s, T, &n);
    const double r = p.drum_radius_m, H = p.head_height_m, g = p.gravity_m_s2;
    const double L = 2 * H + 2 * M_PI * r, a1 = 0.5 * M_PI * r, a3 = a1 + H + M_PI * r;
    const double z = 0.55, sp = a3 + z; /* up leg */
    int best = 0;
    double dbest = 1e9;
    for (int i = 0; i < n; i++) {
        double d = fabs(fmod(s[i] + 0.5 * L / n - sp + 1.5 * L, L) - 0.5 * L);
        if (d < dbest) dbest = d, best = i;
    }
    const double zc = s[best] + 0.5 * L / n - a3;
    const double *q = p.takeup_par;
    double want = 0.5 * closed(q[0], q[1], q[2], q[3], q[4], u) + g * p.belt_mass_kg_m * (zc + a1);
    for (int k = 0; k < drive_get_n_buckets(c); k++) {
        double pos[3];
        drive_get_bucket_pose(c, k, pos, NULL, NULL, NULL);
        if (fabs(pos[0]) <= 1e-4 && pos[2] < zc) want += 0.5 * g * p.bucket_mass_kg;
        else if (pos[0] < -1e-4 && pos[2] < zc) want += g * p.bucket_mass_kg;
    }
    printf("settled travel %.6g m, spring force %.6g N\n", u,
           closed(q[0], q[1], q[2], q[3], q[4], u));
    EXPECT_REL(T[best], want, 0.005, "up leg tension at z = 0.55 m on the air spring [N]");
    free(s);
    free(T);
    drive_ctx_free(&c);
}

int main(void)
{
    static_force();
    machine_keys();
    machine_file();
    belt_at_rest();
    return check_summary();
}
