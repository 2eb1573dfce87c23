# tests/calibrate: the measurement loop: recordings, synth, residuals, attribution, fit.
elevsim_add_test(mdl.recording.bad_files_name_file_line_column recording_errors.c VALGRIND)

# Identification on synthetic recordings with an undeclared effect (three take-up forces fitted
# together, a fourth recording cross-checked). One executable, one case per test.
add_executable(t_mdl_calibrate_identify identify.c)
target_include_directories(t_mdl_calibrate_identify PRIVATE ${ELEVSIM_TEST_SUPPORT})
target_link_libraries(t_mdl_calibrate_identify PRIVATE elevsim_models elevsim_dem elevsim_drive ${MATH_LIB})
function(cal_case name)
  cmake_parse_arguments(C "" "" "LABELS;ARGS" ${ARGN})
  add_test(NAME mdl.calibrate.${name} COMMAND t_mdl_calibrate_identify ${C_ARGS}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set(labels ${C_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  # the sanitized Debug build takes about 7x the plain one (the coupled churning case: 60 s
  # plain, 407 s sanitized on 2 cores), more on a loaded machine
  set_tests_properties(mdl.calibrate.${name} PROPERTIES LABELS "${labels}" TIMEOUT 900
    ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")
endfunction()
cal_case(no_hidden_effect_says_none_found ARGS none power,current,speed none)
cal_case(finds_bearing_friction_ci_holds_truth
  ARGS bearing_friction:friction_coefficient=0.03,viscous_N_m_s=0.005 power,current,speed found)
cal_case(finds_drum_bending_ci_holds_truth LABELS slow
  ARGS drum_bending:tension_coefficient=0.004,constant_force_N=1 power,current,speed found)
cal_case(finds_gear_churning_ci_holds_truth
  ARGS gear_churning:torque_N_m=0.02,viscous_N_m_s=1e-4 power,current,speed found)
cal_case(finds_gear_load_efficiency_under_feed_load
  ARGS gear_load_efficiency:slope=0.4 power,current,speed found feed=1)
cal_case(finds_air_drag_ci_holds_truth ARGS air_drag:drag_coefficient=4 power,current,speed found)
cal_case(finds_belt_creep_with_belt_speed ARGS belt_creep:factor=100 power,current,speed,belt found)
cal_case(finds_sensor_gain_ci_holds_truth ARGS sensor:power_gain=1.05,speed_gain=1.01 power,current,speed found LABELS slow)
cal_case(two_effects_found_in_order_of_size
  ARGS gear_churning:torque_N_m=0.02,viscous_N_m_s=1e-4+air_drag:drag_coefficient=4 power,current,speed found
       order=gear_churning,air_drag LABELS slow)
cal_case(effect_outside_library_is_unresolved ARGS ripple:0.5 power,current,speed unresolved LABELS slow)
# One take-up force: the motor-side churning and a drum-side drag differ only through the
# gearbox (the mesh carries the drum's drag, not the churning); with the efficiency refitted
# under its prior the bearing friction is left 293 above N in chi^2 against 46 for the churning
# (3 sqrt(2N) = 201): the data still tell them apart, and the churning is found.
cal_case(one_takeup_force_still_tells_motor_from_drum_drag
  ARGS gear_churning:torque_N_m=0.02,viscous_N_m_s=1e-4 power,current,speed found forces=1)
# Coupled recordings (header filling: direct-flow), replayed with their head-shaft torque as the
# known load (fast: the rigid generator with a 0.3 kg/s feed stands in for the coupled run; the
# coupled run itself: coupled.sh, ctest -L long). A gearbox loss in front of the shaft is found;
# a bearing friction behind it is inside the recorded torque: "no missing effect found".
cal_case(coupled_torque_driven_finds_gear_churning
  ARGS gear_churning:torque_N_m=0.02,viscous_N_m_s=1e-4 power,current,speed,torque found feed=0.3 coupled=1)
cal_case(coupled_torque_driven_bearing_friction_behind_shaft_is_none
  ARGS bearing_friction:friction_coefficient=0.03,viscous_N_m_s=0.005 power,current,speed,torque none feed=0.3 coupled=1)

# Real data: the book's Table 8.1 (drum speed of the empty rig at 17 frequencies).
elevsim_add_test(mdl.calibrate.table81_empty_rig_near_synchronous_speed table81.c)

# Identification-rate study (ctest -L long): every case again over four more noise seeds.
foreach(seed 2000 3000 4000 5000)
  cal_case(rate.s${seed}.none ARGS none power,current,speed none seed=${seed} LABELS long)
  cal_case(rate.s${seed}.bearing_friction
    ARGS bearing_friction:friction_coefficient=0.03,viscous_N_m_s=0.005 power,current,speed found seed=${seed} LABELS long)
  cal_case(rate.s${seed}.drum_bending
    ARGS drum_bending:tension_coefficient=0.004,constant_force_N=1 power,current,speed found seed=${seed} LABELS long)
  cal_case(rate.s${seed}.gear_churning
    ARGS gear_churning:torque_N_m=0.02,viscous_N_m_s=1e-4 power,current,speed found seed=${seed} LABELS long)
  cal_case(rate.s${seed}.gear_load_efficiency
    ARGS gear_load_efficiency:slope=0.4 power,current,speed found feed=1 seed=${seed} LABELS long)
  cal_case(rate.s${seed}.air_drag ARGS air_drag:drag_coefficient=4 power,current,speed found seed=${seed} LABELS long)
  cal_case(rate.s${seed}.belt_creep ARGS belt_creep:factor=100 power,current,speed,belt found seed=${seed} LABELS long)
  cal_case(rate.s${seed}.sensor ARGS sensor:power_gain=1.05,speed_gain=1.01 power,current,speed found seed=${seed} LABELS long)
  cal_case(rate.s${seed}.ripple ARGS ripple:0.5 power,current,speed unresolved seed=${seed} LABELS long)
endforeach()

# The commands: a bad recording is refused naming file, line and column; Table 8.1 through
# `elevsim calibrate` writes its reports; `elevsim synth` lists the effects on a bad name.
add_test(NAME mdl.calibrate.cli_bad_recording_names_file_line_column
         COMMAND $<TARGET_FILE:elevsim> calibrate -o cli-bad ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-time.csv
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.calibrate.cli_bad_recording_names_file_line_column PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "bad-time.csv:9:1 \\(time_s\\): time 0.01 not after 0.02")
add_test(NAME mdl.calibrate.cli_table81_writes_reports
         COMMAND $<TARGET_FILE:elevsim> calibrate -o cli-t81 ${PROJECT_SOURCE_DIR}/examples/calibrate/table-8.1-empty-rig.csv
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.calibrate.cli_table81_writes_reports PROPERTIES LABELS unit TIMEOUT 900
  PASS_REGULAR_EXPRESSION "drum_speed_rpm.*0\\.92[0-9]* -> 0\\.0[0-9]*.*reports in cli-t81/")
add_test(NAME mdl.calibrate.cli_coupled_recording_without_torque_refused
         COMMAND $<TARGET_FILE:elevsim> calibrate -o cli-nt ${CMAKE_CURRENT_SOURCE_DIR}/data/coupled-no-torque.csv
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.calibrate.cli_coupled_recording_without_torque_refused PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "coupled-no-torque.csv: filling 'direct-flow' \\(a coupled recording\\) needs a shaft_torque_Nm column")
add_test(NAME mdl.calibrate.cli_synth_unknown_effect_lists_known
         COMMAND $<TARGET_FILE:elevsim> synth -o cli-x.csv --effect no_such_effect
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.calibrate.cli_synth_unknown_effect_lists_known PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "unknown effect 'no_such_effect' \\(known: bearing_friction, drum_bending")

# The machine file's effects: section (docs/machine-format.md) and the fitted machine file of
# `elevsim calibrate`: read back with the same values, and the drive train with it reproduces a
# recording better than with the declared file.
elevsim_add_test(mdl.machine.effects_section_errors_name_file_line_key machine_effects.c ARGS errors VALGRIND)
elevsim_add_test(mdl.calibrate.fitted_machine_file_round_trips_and_beats_declared_in_drive machine_effects.c
  ARGS roundtrip)

# A coupled recording (elevsim synth --coupled: DEM + drive, 1.2 s of direct-flow feeding, about
# a minute) with a hidden tachometer gain, replayed with its head-shaft torque as the known load.
add_test(NAME mdl.calibrate.coupled_recording_finds_tach_gain_ci_holds_truth
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/coupled.sh $<TARGET_FILE:elevsim> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/coupled)
set_tests_properties(mdl.calibrate.coupled_recording_finds_tach_gain_ci_holds_truth
  PROPERTIES LABELS long TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)

# Identification on recordings of the independent rig model (rig_model.c): one case per test in
# the default suite for a library effect, a null and an off-library effect; the whole set with
# its confusion table and rates under `ctest -L long`.
add_executable(t_mdl_calibrate_rig rig_rate.c rig_model.c)
target_include_directories(t_mdl_calibrate_rig PRIVATE ${ELEVSIM_TEST_SUPPORT})
target_link_libraries(t_mdl_calibrate_rig PRIVATE elevsim_models elevsim_dem elevsim_drive PkgConfig::GSL ${MATH_LIB})
function(rig_case name)
  cmake_parse_arguments(C "" "" "LABELS" ${ARGN})
  set(labels ${C_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  add_test(NAME mdl.calibrate.rig.${name} COMMAND t_mdl_calibrate_rig ${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(mdl.calibrate.rig.${name} PROPERTIES LABELS "${labels}" TIMEOUT 1800
    ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")
endfunction()

# The walk-through as the README gives it, run from another directory with -o.
add_test(NAME mdl.calibrate.walkthrough_runs_from_any_directory_under_o
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/walkthrough_anywhere.sh $<TARGET_FILE:elevsim> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/walkthrough)
set_tests_properties(mdl.calibrate.walkthrough_runs_from_any_directory_under_o
  PROPERTIES LABELS "unit;slow" TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1 PASS_REGULAR_EXPRESSION "1 passed, 0 failed")

# A library effect, a null and an off-library effect of the rig set in the default suite.
# (label slow: a minute or more each; the sanitized build skips them)
rig_case(bearing_large LABELS unit slow)
rig_case(null_a LABELS unit slow)
rig_case(ripple_0.6 LABELS unit slow)
rig_case(all LABELS long)

# A recording whose converter frequency the machine cannot run is refused before any replay.
add_test(NAME mdl.calibrate.cli_frequency_outside_converter_refused
         COMMAND $<TARGET_FILE:elevsim> calibrate -o cli-vfd ${PROJECT_SOURCE_DIR}/tests/fuzz/regress/recording/vfd_1e6.csv
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.calibrate.cli_frequency_outside_converter_refused PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "vfd_1e6.csv:6:2 \\(vfd_frequency_Hz\\): 1000000 outside the converter's range")
