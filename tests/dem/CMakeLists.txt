elevsim_add_test(dem.contact.hertz_head_on_impact_within_1pct hertz_head_on.c)
elevsim_add_test(dem.timestep.rayleigh_step_and_unstable_refusals timestep.c VALGRIND)
elevsim_add_test(dem.step.warm_step_allocates_nothing warm_step_no_alloc.c LABELS unit nosan)
# The SIMD contact kernel of dem/src/force.c against its scalar form, bit for bit. It compiles a
# second copy of force.c, so it needs the private dem headers.
add_executable(t_dem_force_simd_bit_identical_to_scalar simd_matches_scalar.c)
target_include_directories(t_dem_force_simd_bit_identical_to_scalar PRIVATE
  ${PROJECT_SOURCE_DIR}/dem/src ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(t_dem_force_simd_bit_identical_to_scalar PRIVATE elevsim_dem PkgConfig::GSL
  ${MATH_LIB})
add_test(NAME dem.force.simd_kernel_bit_identical_to_scalar_1_and_2_threads
  COMMAND t_dem_force_simd_bit_identical_to_scalar)
set_tests_properties(dem.force.simd_kernel_bit_identical_to_scalar_1_and_2_threads PROPERTIES
  LABELS unit TIMEOUT 120)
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
elevsim_add_test(dem.contact.jkr_pulloff_force_against_jkr_1971 contact/jkr_pulloff.c)
# the slab decomposition of the distributed run: owners, ghosts, the ghost model, balance
elevsim_add_test(dem.decomp.owners_ghosts_model_and_balance_against_brute_force decomp.c VALGRIND)
# the DEM over ranks against one process (and the physics: Hertz, 5/7 v0): 1 rank always;
# with ELEVSIM_MPI also 2 and 3 ranks under mpirun
elevsim_add_test(dem.mpi.slabs_match_one_process_across_faces mpi_transport.c)
if(ELEVSIM_MPI)
  target_compile_definitions(t_dem_mpi_slabs_match_one_process_across_faces PRIVATE
                             ELEVSIM_TEST_MPI=1)
  foreach(n 2 3)
    add_test(NAME dem.mpi.slabs_match_one_process_across_faces.${n}_ranks
             COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} ${n}
                     $<TARGET_FILE:t_dem_mpi_slabs_match_one_process_across_faces>)
    set_tests_properties(dem.mpi.slabs_match_one_process_across_faces.${n}_ranks
                         PROPERTIES LABELS "mpi" TIMEOUT 600 ENVIRONMENT "OMP_NUM_THREADS=1")
  endforeach()
endif()
# the ranks' agreement on errors: one rank always; with ELEVSIM_MPI also 3 ranks under mpirun
elevsim_add_test(dem.comm.an_error_on_one_rank_stops_all_with_its_message comm_agree.c)
if(ELEVSIM_MPI)
  target_compile_definitions(t_dem_comm_an_error_on_one_rank_stops_all_with_its_message PRIVATE
                             ELEVSIM_TEST_MPI=1)
  add_test(NAME dem.comm.an_error_on_one_rank_stops_all_with_its_message.3_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 3
                   $<TARGET_FILE:t_dem_comm_an_error_on_one_rank_stops_all_with_its_message> 3)
  set_tests_properties(dem.comm.an_error_on_one_rank_stops_all_with_its_message.3_ranks
                       PROPERTIES LABELS "mpi" TIMEOUT 120)
endif()
