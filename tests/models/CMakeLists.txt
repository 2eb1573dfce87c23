elevsim_add_test(mdl.cfg.errors_name_file_line_key cfg_errors.c VALGRIND)
# the content's lever arm on the belt (closed form) against the bucket mesh's interior
elevsim_add_test(mdl.bucket.content_offset_against_the_mesh_interior bucket_content_offset.c)
elevsim_add_test(mdl.dem_case.bad_input_names_file_line_key dem_case_errors.c)
elevsim_add_test(mdl.dem_case.example_box_fill_loads_and_runs dem_case_example.c)
elevsim_add_test(mdl.dem_case.parts_built_as_described dem_case_parts.c VALGRIND)
elevsim_add_test(mdl.dem_case.interactions_reach_the_contact_law dem_case_interactions.c)
# The command itself on the example (a few steps, outputs in the build tree), and on a missing
# case file: exit status 1 and a message naming the file.
add_test(NAME cmd.dem.example_box_fill_exits_0
  COMMAND $<TARGET_FILE:elevsim> dem ${PROJECT_SOURCE_DIR}/examples/dem-box-fill.yaml
          --steps 1500 --output ${CMAKE_CURRENT_BINARY_DIR}/out/dem-box-fill)
add_test(NAME cmd.dem.missing_case_exits_1_naming_the_file
  COMMAND sh -c "\"$0\" dem \"$1\" 2>&1; echo \"exit status $?\""
          $<TARGET_FILE:elevsim> ${CMAKE_CURRENT_BINARY_DIR}/no-such-case.yaml)
set_tests_properties(cmd.dem.example_box_fill_exits_0 cmd.dem.missing_case_exits_1_naming_the_file
  PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
set_tests_properties(cmd.dem.missing_case_exits_1_naming_the_file PROPERTIES
  PASS_REGULAR_EXPRESSION "no-such-case.yaml: cannot open[^\n]*\nexit status 1")
add_test(NAME cmd.dem.restart_resumes_with_the_same_summary
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cmd_dem_restart.sh $<TARGET_FILE:elevsim>
          ${CMAKE_CURRENT_BINARY_DIR}/cmd_dem_restart)
set_tests_properties(cmd.dem.restart_resumes_with_the_same_summary
  PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
elevsim_add_test(mdl.cfg.hostile_yaml_refused_fast_with_line_and_cause cfg_limits.c VALGRIND)
# the motor's circuit from its nameplate, checked against the plate and the declared
# circuit of the validation elevator
elevsim_add_test(mdl.motor.nameplate_estimate_meets_the_rated_point motor_nameplate.c VALGRIND)
# Table 8.1 of the data directory (mdl/table81.h): rows, regime boundaries, refusals.
elevsim_add_test(mdl.table81.rows_regimes_and_refusals table81.c)
elevsim_add_test(mdl.bucket.catalogue_entries_match_the_prism_volume_and_refusals_name_the_key bucket_catalogue.c VALGRIND)
