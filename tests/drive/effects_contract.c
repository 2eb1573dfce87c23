/* Effect registry contract (docs/style.md §8): every listed effect describes itself, has defaults in
 * range, is off in the declared model, can be set by name, and - switched on alone - changes
 * what it should (a loss raises the electric power at 50 Hz; the sensor changes only the
 * measured channels). Unknown names list the known ones. */
#include "drive_test.h"
#include "check.h"

#include <string.h>

static drive_outputs steady(const char *effect)
{
    drive_params p = dt_machine();
    drive_ctx *c = NULL;
    drive_ctx_create(&p, &c);
    drive_set_initial_speed(c, 0.98);
    drive_ctx_init(c);
    if (effect) drive_set_effect(c, effect, 1);
    if (effect && !strcmp(effect, "sensor")) drive_set_effect_param(c, "sensor", "power_offset_W", 5);
    if (effect && !strcmp(effect, "belt_creep")) drive_set_effect_param(c, "belt_creep", "factor", 100);
    double ts[1] = {0}, fs[1] = {50};
    drive_set_schedule(c, 1, ts, fs);
    /* a brake on an up-leg bucket (belt traction for creep) and a head load (gear torque) */
    double F[3] = {0, 0, -20}, M[3] = {0, 0, 0};
    drive_set_bucket_load(c, 13, F, M);
    drive_set_head_load(c, 1.0);
    dt_advance(c, 0.6);
    drive_outputs o;
    drive_get_outputs(c, &o);
    drive_ctx_free(&c);
    return o;
}

int main(void)
{
    drive_params p = dt_machine();
    drive_ctx *c = dt_create(&p);
    drive_outputs base = steady(NULL);
    char what[160];
    int n = 0;
    for (const drive_effect_type *const *t = drive_effect_types(); *t; t++, n++) {
        const drive_effect_type *e = *t;
        EXPECT_TRUE(e->name && e->summary && e->reference && e->n_params > 0, e->name);
        EXPECT_TRUE(drive_effect_type_find(e->name) == e, "found by name");
        int on = 1;
        drive_get_effect(c, e->name, &on);
        snprintf(what, sizeof what, "%s off in the declared model", e->name);
        EXPECT_TRUE(on == 0, what);
        for (int k = 0; k < e->n_params; k++) {
            const drive_effect_param *pp = &e->params[k];
            snprintf(what, sizeof what, "%s.%s default in [min, max]", e->name, pp->key);
            EXPECT_TRUE(pp->def >= pp->min && pp->def <= pp->max, what);
            double v = 0;
            drive_set_effect_param(c, e->name, pp->key, pp->max);
            drive_get_effect_param(c, e->name, pp->key, &v);
            EXPECT_TRUE(v == pp->max, "set/get by name");
            EXPECT_CODE(drive_set_effect_param(c, e->name, pp->key, pp->max + 1 + fabs(pp->max)),
                        DRIVE_E_INPUT, "out of range refused");
        }
        drive_outputs o = steady(e->name);
        if (!strcmp(e->name, "sensor")) {
            snprintf(what, sizeof what, "%s: measured power offset 5 W", e->name);
            EXPECT_ABS(o.power_meas_W - o.power_W, 5.0, 1e-9, what);
            EXPECT_REL(o.power_W, base.power_W, 1e-6, "sensor leaves the physics alone");
        } else if (!strcmp(e->name, "belt_creep")) {
            snprintf(what, sizeof what, "%s: more slip on the drive drum", e->name);
            printf("head-wrap slip: declared %g m/s, with creep %g m/s\n", base.head_slip_m_s, o.head_slip_m_s);
            EXPECT_TRUE(fabs(o.head_slip_m_s) > 2 * fabs(base.head_slip_m_s), what);
        } else {
            snprintf(what, sizeof what, "%s: electric power %.3f W > declared %.3f W", e->name,
                     o.power_W, base.power_W);
            EXPECT_TRUE(o.power_W > base.power_W + 1e-3, what);
        }
    }
    EXPECT_TRUE(n == 7, "seven effects registered");
    EXPECT_CODE(drive_set_effect(c, "bearing_frcition", 1), DRIVE_E_INPUT, "unknown effect");
    EXPECT_HAS(drive_ctx_errmsg(c), "known: bearing_friction, drum_bending", "lists the known names");
    drive_ctx_free(&c);
    return check_summary();
}
