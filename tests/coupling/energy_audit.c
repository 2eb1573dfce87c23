/* Energy audit of a coupled run: 60 ABS spheres (G scaled by 0.01, stated) riding in
 * one bucket of the running validation elevator for 0.25 s, exchange every DEM step.
 *   electric_in + inserted = d_stored_drive + d_stored_particles + dissipated_drive +
 *                            dissipated_dem + carried_out        within 2 % of electric_in;
 * and the two sides of the exchange separately, each within 2 % of the bucket work (which is
 * much smaller than the electric input, so this is the sharper check):
 *   DEM side:   bucket_work = d_stored_particles + dissipated_dem (+ carried_out - inserted)
 *   exchange:   bucket_work + load_work = 0 (the drive receives the work the DEM gave), and
 *               the exchange's energy correction (sim.c exchange_correct, part of load_work)
 *               stays below 2 % of the bucket work too: with the correction the first check
 *               holds by construction, this one says how large the uncorrected error was. */
#include "check.h"
#include "cpl_fixture.h"

int main(void)
{
    fix_opts o = fix_defaults();
    cpl_sim *sim;
    if (fix_sim(&o, &sim)) return 1;
    const double T = 0.25;
    int rc = cpl_sim_advance_to(sim, T);
    EXPECT_CODE(rc, CPL_OK, "coupled run advances");
    if (rc) printf("%s\n", cpl_sim_errmsg(sim));
    cpl_energy e;
    cpl_sim_get_energy(sim, &e);
    printf("electric_in %.6g J, inserted %.6g, d_stored_drive %.6g, d_stored_particles %.6g,\n"
           "dissipated_drive %.6g, dissipated_dem %.6g, carried_out %.6g,\n"
           "bucket_work %.6g, load_work %.6g, exchange %.6g, residual %.6g J (%.3g)\n",
           e.electric_in_J, e.inserted_J, e.d_stored_drive_J, e.d_stored_particles_J,
           e.dissipated_drive_J, e.dissipated_dem_J, e.carried_out_J, e.bucket_work_J,
           e.load_work_J, e.exchange_J, e.residual_J, e.relative);
    EXPECT_TRUE(e.bucket_work_J > 0.01, "the buckets do work on the particles (lifting)");
    EXPECT_ABS(e.relative, 0, 0.02, "audit residual / electric input");
    const double dem_side = e.bucket_work_J + e.inserted_J -
                            (e.d_stored_particles_J + e.dissipated_dem_J + e.carried_out_J);
    EXPECT_ABS(dem_side / e.bucket_work_J, 0, 0.02, "DEM-side balance / bucket work");
    EXPECT_ABS(e.exchange_J / e.bucket_work_J, 0, 0.02, "exchange error / bucket work");
    EXPECT_ABS(e.exchange_correction_J / e.bucket_work_J, 0, 0.02,
               "exchange energy correction / bucket work");
    cpl_timing tm;
    cpl_sim_get_timing(sim, &tm);
    printf("timing: dem %.3f s, drive %.3f s, exchange %.3f s, %ld exchanges, %ld steps\n",
           tm.dem_s, tm.drive_s, tm.exchange_s, tm.n_exchanges, tm.n_dem_steps);
    cpl_sim_free(&sim);
    return check_summary();
}
