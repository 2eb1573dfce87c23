/* Rate schedules. A mass-rate inserter (its rate set after it was added, before init:
 * dem_insert_set_mass_rate) on a generating rectangle (a chute inlet) delivers
 * rate * t within 2 % at several times, and within half the largest particle's mass at every
 * check (a particle is due once the schedule passes its half mass; the largest, r = 3.5 mm, is
 * 3.2e-4 kg: 1.6 % of the 0.01 kg due at the first check), stops after its duration; a
 * count-rate inserter follows floor(rate (t - start)) + 1 exactly and stops at its count.
 * Particles leave the patch at 0.5 m/s under gravity, so placement never has to wait. */
#include "insert_common.h"

#include "check.h"

int main(void)
{
    dem_ctx *ctx = make_ctx(1, 3);
    dem_insert_spec m = dem_insert_spec_default();
    m.name = "chute";
    m.region.type = "rectangle";
    m.region.corner_m[2] = 0.5;
    m.region.edge1_m[0] = 0.1;
    m.region.edge2_m[1] = 0.1;
    m.size.type = "uniform";
    m.size.min_m = 0.0025;
    m.size.max_m = 0.0035;
    m.mass_rate_kg_s = 0.4; /* set to 0.2 below, as a coupled case's duty does */
    m.duration_s = 0.1;
    m.v_m_s[2] = -0.5;
    m.v_spread_m_s = 0.05;
    EXPECT_CODE(dem_insert_add(ctx, &m, NULL), DEM_OK, "mass-rate inserter accepted");
    dem_insert_spec c = dem_insert_spec_default();
    c.region.type = "rectangle";
    c.region.corner_m[0] = 0.3;
    c.region.corner_m[2] = 0.5;
    c.region.edge1_m[0] = 0.1;
    c.region.edge2_m[1] = 0.1;
    c.size.radius_m = 0.003;
    c.count = 50;
    c.count_per_s = 500;
    c.start_s = 0.01;
    c.v_m_s[2] = -0.5;
    EXPECT_CODE(dem_insert_add(ctx, &c, NULL), DEM_OK, "count-rate inserter accepted");
    EXPECT_CODE(dem_insert_set_mass_rate(ctx, 0, 0.2), DEM_OK, "mass rate set before init");
    double got = 0;
    EXPECT_CODE(dem_insert_get_mass_rate(ctx, 0, &got), DEM_OK, "mass rate read");
    EXPECT_ABS(got, 0.2, 0, "the rate set");
    EXPECT_CODE(dem_insert_set_mass_rate(ctx, 1, 0.2), DEM_E_INPUT, "a count schedule has no rate");
    EXPECT_CODE(dem_insert_set_mass_rate(ctx, 0, NAN), DEM_E_INPUT, "NaN rate refused");
    EXPECT_CODE(dem_insert_set_mass_rate(ctx, 2, 0.2), DEM_E_INPUT, "no such inserter");
    int rc = dem_ctx_init(ctx);
    EXPECT_CODE(dem_insert_set_mass_rate(ctx, 0, 0.3), DEM_E_INPUT, "no rate change after init");
    if (rc) printf("init: %s\n", dem_ctx_errmsg(ctx));
    EXPECT_CODE(rc, DEM_OK, "init");
    const double dt = dem_ctx_get_dt(ctx);
    const double checks[] = {0.05, 0.08, 0.1, 0.15};
    const double m_max = 1780 * 4.0 / 3.0 * M_PI * pow(0.0035, 3);
    for (size_t k = 0; k < 4; k++) {
        long n = (long)ceil((checks[k] - dem_ctx_get_time(ctx)) / dt);
        if ((rc = dem_ctx_step(ctx, n))) {
            printf("step: %s\n", dem_ctx_errmsg(ctx));
            break;
        }
        const double t = dem_ctx_get_time(ctx);
        dem_insert_stats s;
        dem_insert_get_stats(ctx, 0, &s);
        char buf[128];
        snprintf(buf, sizeof buf, "mass delivered at t = %.3f s [kg]", t);
        EXPECT_REL(s.mass_kg, 0.2 * fmin(t, 0.1), 0.02, buf);
        snprintf(buf, sizeof buf, "|mass - due| at t = %.3f s [kg] within half the largest", t);
        EXPECT_ABS(s.mass_kg, s.due_mass_kg, 0.5 * m_max, buf);
        dem_insert_get_stats(ctx, 1, &s);
        const double want = fmin(50.0, floor((t - 0.01) * 500 + 1e-9) + 1.0);
        snprintf(buf, sizeof buf, "count-rate placed at t = %.3f s", t);
        EXPECT_ABS((double)s.placed, want, 0, buf);
    }
    EXPECT_CODE(rc, DEM_OK, "steps ran");
    dem_insert_stats s;
    dem_insert_get_stats(ctx, 0, &s);
    EXPECT_TRUE(s.done == 1, "mass-rate inserter done after its duration");
    EXPECT_TRUE(s.failed == 0, "mass-rate inserter never failed to place");
    dem_insert_get_stats(ctx, 1, &s);
    EXPECT_TRUE(s.done == 1 && s.placed == 50, "count-rate inserter done at its count");
    /* the store holds what the stats say */
    dem_particle_view v;
    dem_particle_get_view(ctx, &v);
    double msum = 0;
    for (size_t i = 0; i < v.n; i++) msum += v.m[i];
    dem_insert_stats s0;
    dem_insert_get_stats(ctx, 0, &s0);
    EXPECT_REL(msum, s0.mass_kg + 50 * 1780 * 4.0 / 3.0 * M_PI * 27e-9, 1e-12,
               "store mass = mass of both inserters");
    EXPECT_TRUE(dem_insert_get_warnings(ctx) == 0, "no warnings");
    dem_ctx_free(&ctx);
    return check_summary();
}
