/* sim_testing.h (internal): what the white-box tests of tests/coupling set on a cpl_sim beyond
 * the public cpl_settings (not installed; the tests add coupling/src/lib to their includes). */
#ifndef ELEVSIM_CPL_SIM_TESTING_H
#define ELEVSIM_CPL_SIM_TESTING_H

#include <cpl/sim.h>

/* 1 keeps the drum parts' and belt legs' loads from the drive, which then never pays or gets
 * their work (it enters the audit as an input, cpl_energy.drum_work_is_input), to show that the
 * fed loads are what the drive sees (drum_loads.c, belt_legs.c, belt_legs_ends.c). Before
 * cpl_sim_init. CPL_OK or CPL_E_INPUT. */
int cpl_sim_set_drum_loads_reported_only(cpl_sim *sim, int on);

#endif
