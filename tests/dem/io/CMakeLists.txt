# dem/ output and restart: bit-identical restarts, determinism, snapshots + XDMF, atomic writes.
# Tests named *_io.c read the files back with the HDF5 C API (docs/style.md §5: only *_io.c files
# include hdf5.h).
elevsim_add_test(dem.io.restart_continues_bit_identically restart_bitwise.c TIMEOUT 600)
elevsim_add_test(dem.io.restart_refuses_another_contact_law_or_its_parameter restart_law.c VALGRIND)
elevsim_add_test(dem.io.branch_continues_a_restart_with_the_cases_friction_and_stiffness
  restart_branch.c VALGRIND)
elevsim_add_test(dem.io.snapshot_xdmf_datasets_shapes_values snapshot_xdmf_io.c
  LIBS PkgConfig::HDF5)
set_tests_properties(dem.io.snapshot_xdmf_datasets_shapes_values PROPERTIES
  FIXTURES_SETUP dem_io_snapshots)

# ParaView opens the series (only where pvpython is installed; it is not a build dependency).
find_program(PVPYTHON_EXE pvpython)
find_program(XVFB_RUN_EXE xvfb-run)
if(PVPYTHON_EXE AND XVFB_RUN_EXE)
  add_test(NAME dem.io.snapshot_series_opens_in_paraview
    COMMAND ${XVFB_RUN_EXE} -a ${PVPYTHON_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/paraview_open.py
            ${CMAKE_CURRENT_BINARY_DIR}/snapxdmf)
  set_tests_properties(dem.io.snapshot_series_opens_in_paraview PROPERTIES
    FIXTURES_REQUIRED dem_io_snapshots LABELS "unit;paraview" TIMEOUT 300 RESOURCE_LOCK xvfb RUN_SERIAL TRUE)
endif()
elevsim_add_test(dem.io.same_seed_and_threads_give_identical_snapshots determinism_io.c
  LIBS PkgConfig::HDF5)
elevsim_add_test(dem.io.failed_writes_leave_old_files_and_bad_restarts_are_refused atomic_io.c
  LIBS PkgConfig::HDF5 VALGRIND)
elevsim_add_test(dem.io.part_and_state_logs_round_trip logs_io.c LIBS PkgConfig::HDF5 VALGRIND)
elevsim_add_test(dem.io.resumed_run_writes_the_straight_runs_snapshots_and_logs resume_io.c
  LIBS PkgConfig::HDF5)
elevsim_add_test(dem.io.restart_with_a_flipped_byte_is_refused_or_harmless bitflip_io.c
  LIBS PkgConfig::HDF5)
# HDF5 1.10 leaks a block inside the library when it closes after refusing a damaged file
# ("infinite loop closing library"); ASan keeps checking memory errors there, only leak
# detection is off for this one test.
set_property(TEST dem.io.restart_with_a_flipped_byte_is_refused_or_harmless APPEND PROPERTY
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
elevsim_add_test(dem.io.wear_maps_h5_xdmf_cell_fields wear_io.c LIBS PkgConfig::HDF5)
set_tests_properties(dem.io.wear_maps_h5_xdmf_cell_fields PROPERTIES FIXTURES_SETUP dem_io_wear)
if(PVPYTHON_EXE AND XVFB_RUN_EXE)
  add_test(NAME dem.io.wear_maps_open_in_paraview_with_cell_fields
    COMMAND ${XVFB_RUN_EXE} -a ${PVPYTHON_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/paraview_wear.py
            ${CMAKE_CURRENT_BINARY_DIR}/wearmap)
  set_tests_properties(dem.io.wear_maps_open_in_paraview_with_cell_fields PROPERTIES
    FIXTURES_REQUIRED dem_io_wear LABELS "unit;paraview" TIMEOUT 300 RESOURCE_LOCK xvfb RUN_SERIAL TRUE)
endif()
