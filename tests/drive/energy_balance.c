/* Energy: electric input + work of external loads = change of stored energy (kinetic, gravity,
 * elastic, take-up) + all dissipations (motor copper and iron, gearbox, belt damping, belt-drum
 * slip, effects, end stops), over a start-up 0 -> 50 Hz in 1 s and a step 50 -> 60 Hz at 2 s.
 * The flows are integrated as CVODES quadratures of the same right-hand side. Tolerance 0.5 % of
 * the electric input; the residual is integration error, ~1e-5 relative. Run twice:
 * the declared model, and with every effect of the library switched on. */
#include "drive_test.h"
#include "check.h"

static void run(int effects_on)
{
    drive_params p = dt_machine();
    drive_ctx *c = dt_create(&p);
    if (effects_on)
        for (const drive_effect_type *const *t = drive_effect_types(); *t; t++)
            drive_set_effect(c, (*t)->name, 1);
    double ts[] = {0, 1, 2, 2, 3}, fs[] = {0, 50, 50, 60, 60};
    drive_set_schedule(c, 5, ts, fs);
    /* a braking load on one bucket: the external-work term (side loads are exercised by the
     * transverse and determinism tests; the span's transverse energy is not in the account) */
    double F[3] = {0, 0, -3}, M[3] = {0, 0, 0};
    drive_set_bucket_load(c, 12, F, M);
    dt_advance(c, 3.0);
    drive_energy e;
    drive_get_energy(c, &e);
    double stored = e.kinetic_J + e.potential_J + e.elastic_J - e.stored_initial_J;
    double diss = e.motor_loss_J + e.gear_loss_J + e.belt_damping_J + e.slip_J + e.effects_J + e.stop_J;
    printf("%s: electric %.4f J, external %.4f J, stored %+.4f J, motor %.4f, gear %.4f, damping "
           "%.4f, slip %.4f, effects %.4f, stops %.4f J\n",
           effects_on ? "all effects" : "declared", e.electric_J, e.external_J, stored,
           e.motor_loss_J, e.gear_loss_J, e.belt_damping_J, e.slip_J, e.effects_J, e.stop_J);
    EXPECT_ABS(e.electric_J + e.external_J - stored - diss, 0.0, 0.005 * e.electric_J,
               effects_on ? "energy balance J, all effects on" : "energy balance J, declared model");
    if (effects_on) EXPECT_TRUE(e.effects_J > 0, "effects dissipate");
    drive_ctx_free(&c);
}

int main(void)
{
    run(0);
    run(1);
    return check_summary();
}
