/* Settling before the coupled run (cpl_sim_settle: scooping from a settled bed): 60
 * ABS spheres (G scaled by 0.01, stated) thrown upward at the belt speed in a bucket of the
 * parked elevator settle for 0.3 s; then the coupled run goes on for 0.2 s from there.
 *  - parked: the bucket does not move while settling (pose = the drive's initial pose, 1e-12 m)
 *    and the drive's clock stays at 0;
 *  - settled: the spheres' kinetic energy has fallen below 1e-4 of its start value;
 *  - rebased: right after settling every audit term is 0 (the settling's dissipation is not
 *    booked on the run), and the run's audit from the settled state closes within 2 % of the
 *    electric input, the DEM side within 2 % of the bucket work. */
#include "check.h"
#include "cpl_fixture.h"

int main(void)
{
    fix_opts o = fix_defaults();
    cpl_sim *sim;
    if (fix_sim(&o, &sim)) return 1;
    dem_ctx *d = cpl_sim_get_dem(sim);
    int part;
    cpl_sim_get_bucket_part(sim, o.fill_bucket, &part);
    double p0[3], R0[9], p1[3], R1[9];
    dem_part_get_pose(d, part, p0, R0);
    dem_energy e0;
    dem_ctx_get_energy(d, &e0);
    double ke = -1;
    int rc = cpl_sim_settle(sim, 0.3, &ke);
    EXPECT_CODE(rc, CPL_OK, "settle");
    if (rc) printf("%s\n", cpl_sim_errmsg(sim));
    dem_part_get_pose(d, part, p1, R1);
    double dp = 0;
    for (int q = 0; q < 3; q++) dp = fmax(dp, fabs(p1[q] - p0[q]));
    EXPECT_ABS(dp, 0, 1e-12, "bucket parked while settling [m]");
    EXPECT_ABS(cpl_sim_get_time(sim), 0, 1e-15, "drive clock not advanced [s]");
    EXPECT_REL(dem_ctx_get_time(d), 0.3, 1e-3, "DEM time after settling [s]");
    const double ke0 = e0.kinetic_J + e0.rotational_J;
    printf("kinetic energy: start %.4g J, settled %.4g J\n", ke0, ke);
    EXPECT_ABS(ke / ke0, 0, 1e-4, "settled: kinetic energy / start value");
    cpl_energy e;
    cpl_sim_get_energy(sim, &e);
    EXPECT_ABS(e.dissipated_dem_J, 0, 1e-12, "DEM dissipation rebased [J]");
    EXPECT_ABS(e.d_stored_particles_J, 0, 1e-12, "particle energy rebased [J]");
    EXPECT_ABS(e.bucket_work_J, 0, 1e-12, "bucket work rebased [J]");
    rc = cpl_sim_advance_to(sim, 0.2);
    EXPECT_CODE(rc, CPL_OK, "coupled run after settling");
    cpl_sim_get_energy(sim, &e);
    printf("after 0.2 s: electric_in %.6g J, bucket_work %.6g, d_stored_particles %.6g, "
           "dissipated_dem %.6g, residual %.4g J (%.3g)\n", e.electric_in_J, e.bucket_work_J,
           e.d_stored_particles_J, e.dissipated_dem_J, e.residual_J, e.relative);
    EXPECT_TRUE(e.bucket_work_J > 0.01, "the buckets lift the settled spheres");
    EXPECT_ABS(e.relative, 0, 0.02, "audit residual / electric input");
    const double dem_side = e.bucket_work_J + e.inserted_J -
                            (e.d_stored_particles_J + e.dissipated_dem_J + e.carried_out_J);
    EXPECT_ABS(dem_side / e.bucket_work_J, 0, 0.02, "DEM-side balance / bucket work");
    cpl_sim_free(&sim);
    return check_summary();
}
