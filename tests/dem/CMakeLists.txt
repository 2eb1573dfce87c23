elevsim_add_test(dem.contact.hertz_head_on_impact_within_1pct hertz_head_on.c)
elevsim_add_test(dem.timestep.rayleigh_step_and_unstable_refusals timestep.c VALGRIND)
elevsim_add_test(dem.step.warm_step_allocates_nothing warm_step_no_alloc.c LABELS unit nosan)
add_subdirectory(insert)
add_subdirectory(io)
add_subdirectory(parts)
add_subdirectory(verification)
elevsim_add_test(dem.energy.account_closes_impacts_and_settling_pile energy_account.c LABELS unit)
add_subdirectory(clump)
elevsim_add_test(dem.threads.set_threads_after_init_grows_buffers_deterministic threads_after_init.c)
# 2-3 threads: spinning OpenMP threads crawl on a loaded machine (16 s instead of 0.9 s at load
# 4.6); passive waiting changes no result (as tests/dem/verification)
set_tests_properties(dem.threads.set_threads_after_init_grows_buffers_deterministic PROPERTIES
  ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};ELEVSIM_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
