/* The motor's equivalent circuit estimated from its nameplate (mdl/motor.h).
 *
 * 1. The validation elevator's motor: its plate (0.18 kW, 1350 rpm, 400 V Y, 50 Hz, 4 poles,
 *    models/data/validation-elevator.yaml) with the catalogue values a plate of that size
 *    carries [assumed: typical of a 0.18 kW 4-pole IEC 63 motor: 0.58 A, cos phi 0.72,
 *    eta 0.62, I_start / I_n 3.0]. The estimate must reproduce the rated point it was fitted
 *    to (torque P_n / w_n, efficiency) and the plate's current, which the fit does not use (it
 *    follows from eta and cos phi), and is compared with the machine file's declared circuit at
 *    the same slip.
 * 2. A 7.5 kW 4-pole motor (the industrial example's) [assumed: typical IE3 catalogue: 1465 rpm,
 *    14.6 A, cos phi 0.82, eta 0.904 (the IE3 minimum of IEC 60034-30-1 at 7.5 kW, 4 poles),
 *    I_start / I_n 7.0].
 * 3. Nameplates no circuit can meet are refused with the value named.
 * 4. The industrial example's machine file (no circuit, no ratio) loads with the estimate and
 *    the ratio from its belt speed, and its effect defaults are its own (drum radius, bucket
 *    face), not the rig's. */
#include "check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <stdlib.h>

#include <drive/effect.h>
#include <mdl/cfg.h>
#include <mdl/machine.h>
#include <mdl/motor.h>

static void show(const char *what, const mdl_motor_point *p)
{
    printf("  %-26s s = %.4f: T = %.4f N m, I = %.4f A, cos phi = %.4f, eta = %.4f, "
           "P_in = %.2f W\n", what, p->slip, p->torque_N_m, p->current_A, p->power_factor,
           p->efficiency, p->power_in_W);
}

int main(void)
{
    mdl_ctx *m = NULL;
    mdl_ctx_create(&m);
    char path[4096];
    drive_params P;
    EXPECT_CODE(mdl_machine_path(m, "validation-elevator", path, sizeof path), MDL_OK, "path");
    EXPECT_CODE(mdl_machine_load(m, path, &P), MDL_OK, "the lab machine loads");
    mdl_cfg *cfg = NULL;
    mdl_nameplate np;
    int declared = 0;
    EXPECT_CODE(mdl_cfg_open(m, path, &cfg), MDL_OK, "open");
    EXPECT_CODE(mdl_machine_read_nameplate(m, mdl_cfg_root(cfg), &np, &declared), MDL_OK,
                "the lab nameplate reads");
    mdl_cfg_close(&cfg);
    EXPECT_TRUE(declared, "the lab machine declares its circuit");
    EXPECT_REL(np.rated_power_W, 180, 0, "plate power");
    np.rated_current_A = 0.58, np.power_factor = 0.72, np.efficiency = 0.62;
    np.starting_current_ratio = 3.0;
    mdl_motor_circuit est, dec = {P.motor_Rs_ohm, P.motor_Rr_ohm, P.motor_Xls_ohm,
                                  P.motor_Xlr_ohm, P.motor_Xm_ohm, P.motor_Rfe_ohm};
    EXPECT_CODE(mdl_motor_estimate(m, &np, &est), MDL_OK, "the lab motor's circuit estimated");
    printf("lab motor: estimated Rs %.2f Rr %.2f Xls %.2f Xlr %.2f Xm %.1f Rfe %.0f ohm; "
           "declared Rs %.0f Rr %.0f Xls %.0f Xlr %.0f Xm %.0f Rfe %.0f ohm\n", est.Rs, est.Rr,
           est.Xls, est.Xlr, est.Xm, est.Rfe, dec.Rs, dec.Rr, dec.Xls, dec.Xlr, dec.Xm, dec.Rfe);
    const double s = mdl_nameplate_slip(&np), wn = np.rated_speed_rpm * 2 * M_PI / 60;
    mdl_motor_point pe, pd, st;
    mdl_motor_point_at(&np, &est, s, &pe);
    mdl_motor_point_at(&np, &dec, s, &pd);
    mdl_motor_point_at(&np, &est, 1, &st);
    printf("  %-26s s = %.4f: T = %.4f N m, I = %.4f A, cos phi = %.4f, eta = %.4f\n",
           "nameplate (reference)", s, np.rated_power_W / wn, np.rated_current_A,
           np.power_factor, np.efficiency);
    show("estimated circuit", &pe);
    show("declared circuit", &pd);
    show("estimated, standstill", &st);
    EXPECT_REL(pe.torque_N_m, np.rated_power_W / wn, 1e-6, "estimate: rated torque = plate");
    EXPECT_REL(pe.efficiency, np.efficiency, 1e-6, "estimate: efficiency = plate");
    EXPECT_REL(pe.power_factor, np.power_factor, 1e-6, "estimate: power factor = plate");
    EXPECT_REL(pe.current_A, np.rated_current_A, 0.02, "estimate: current within 2 % of the plate "
               "(not fitted)");
    EXPECT_REL(st.current_A, 3.0 * np.rated_current_A, 1e-6, "estimate: starting current");
    /* the declared circuit is [assumed] too: the two agree on the rated torque within 10 % */
    EXPECT_REL(pd.torque_N_m, pe.torque_N_m, 0.10, "declared vs estimated rated torque");
    EXPECT_REL(pd.current_A, pe.current_A, 0.15, "declared vs estimated rated current");

    /* 2: the 7.5 kW motor */
    mdl_nameplate big = {4, 7500, 1465, 400, 50, 14.6, 0.82, 0.904, 7.0, 0.25, 0.4};
    mdl_motor_circuit cb;
    EXPECT_CODE(mdl_motor_estimate(m, &big, &cb), MDL_OK, "7.5 kW circuit estimated");
    mdl_motor_point pb, sb;
    mdl_motor_point_at(&big, &cb, mdl_nameplate_slip(&big), &pb);
    mdl_motor_point_at(&big, &cb, 1, &sb);
    printf("7.5 kW motor: Rs %.4f Rr %.4f Xls %.4f Xlr %.4f Xm %.3f Rfe %.1f ohm\n", cb.Rs, cb.Rr,
           cb.Xls, cb.Xlr, cb.Xm, cb.Rfe);
    show("estimated circuit", &pb);
    show("estimated, standstill", &sb);
    EXPECT_REL(pb.torque_N_m, 7500 / (1465 * 2 * M_PI / 60), 1e-6, "7.5 kW: rated torque");
    EXPECT_REL(pb.current_A, 14.6, 0.02, "7.5 kW: current within 2 % of the plate");
    EXPECT_REL(pb.efficiency, 0.904, 1e-6, "7.5 kW: efficiency");

    /* 3: refusals */
    mdl_nameplate bad = big;
    bad.efficiency = 1.2;
    EXPECT_CODE(mdl_motor_estimate(m, &bad, &cb), MDL_E_INPUT, "efficiency > 1 refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "efficiency = 1.2", "the message names the value");
    bad = big;
    bad.rated_speed_rpm = 1600;
    EXPECT_CODE(mdl_motor_estimate(m, &bad, &cb), MDL_E_INPUT, "speed above synchronous refused");
    EXPECT_HAS(mdl_ctx_errmsg(m), "rated_speed_rpm = 1600", "the message names the speed");

    /* 4: the grain elevator's machine file */
    const char *src = getenv("ELEVSIM_SOURCE_DIR");
    char gp[4096];
    snprintf(gp, sizeof gp, "%s/examples/grain-elevator.machine.yaml", src ? src : "../..");
    drive_params G;
    EXPECT_CODE(mdl_machine_load(m, gp, &G), MDL_OK, "the grain elevator loads from its plate");
    EXPECT_REL(G.motor_Rs_ohm, cb.Rs, 1e-9, "its circuit is the 7.5 kW estimate");
    EXPECT_REL(G.gear_ratio, 1465 * 2 * M_PI / 60 * 0.30 / 2.5, 1e-12,
               "gear ratio from 2.5 m/s at 1465 rpm (18.41)");
    /* the air drag's area is the machine's bucket face (the effect's default 0 defers to it) */
    EXPECT_REL(G.bucket_frontal_area_m2, 0.20 * 0.11, 1e-12,
               "bucket face = bucket width x height [m2]");
    mdl_ctx_free(&m);
    return check_summary();
}
