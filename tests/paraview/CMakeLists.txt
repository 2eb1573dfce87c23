# ParaView opens what the solver writes (label `paraview`). pvpython needs a display: it runs
# under xvfb-run (Debian's build crashes with --force-offscreen-rendering). Without ParaView the
# test reports itself skipped with the packages to install. Two `xvfb-run -a` starting at once
# can pick the same display number (one then aborts with "bad X server connection"): every
# test that runs under xvfb-run holds the resource lock `xvfb` and runs alone (RUN_SERIAL). The
# coupled run's render view still failed to reach its X server now and then on a loaded machine
# (1 time in 4, also alone; not traced): that test runs through xvfb_retry.sh, which runs the
# script once more, saying so, when that is how it ended.
#   apt-get install -y paraview python3-paraview xvfb
find_program(PVPYTHON_EXE pvpython)
find_program(XVFB_RUN_EXE xvfb-run)
if(PVPYTHON_EXE AND XVFB_RUN_EXE)
  add_test(NAME paraview.coupled_run_opens_with_cells_times_names_and_renders
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/xvfb_retry.sh ${XVFB_RUN_EXE} ${PVPYTHON_EXE}
            ${CMAKE_CURRENT_SOURCE_DIR}/coupled_run.py
            $<TARGET_FILE:elevsim> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/coupled_run)
  add_test(NAME paraview.discharge_field_opens_with_cell_values_per_angle
    COMMAND ${XVFB_RUN_EXE} -a ${PVPYTHON_EXE} ${CMAKE_CURRENT_SOURCE_DIR}/discharge_field.py
            ${PROJECT_BINARY_DIR}/tests/analysis)
  set_tests_properties(paraview.discharge_field_opens_with_cell_values_per_angle PROPERTIES
    LABELS paraview TIMEOUT 300 FIXTURES_REQUIRED cpl_discharge_field RESOURCE_LOCK xvfb RUN_SERIAL TRUE)
else()
  add_test(NAME paraview.coupled_run_opens_with_cells_times_names_and_renders
    COMMAND sh -c "echo 'skipped: pvpython or xvfb-run not found (apt-get install -y paraview python3-paraview xvfb, then re-run cmake)'; exit 77")
endif()
set_tests_properties(paraview.coupled_run_opens_with_cells_times_names_and_renders PROPERTIES
  LABELS paraview TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK xvfb RUN_SERIAL TRUE
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
