# tests/coupling/: the coupled loop (cpl_sim) and the coupled case model.
elevsim_add_test(cpl.bucket_pose.follows_belt_finite_difference bucket_pose_fd.c
  LIBS elevsim_coupling)
elevsim_add_test(cpl.energy.audit_closes_within_2_percent energy_audit.c LIBS elevsim_coupling)
elevsim_add_test(cpl.drums.particle_torque_on_drums_reaches_drive drum_loads.c LIBS elevsim_coupling)
elevsim_add_test(cpl.belt_legs.sphere_on_moving_leg_rolls_at_two_sevenths_and_work_reaches_drive
  belt_legs.c LIBS elevsim_coupling)
elevsim_add_test(cpl.belt_legs.belt_under_bucket_fills_wedge_on_wraps bucket_backing.c
  LIBS elevsim_coupling)
elevsim_add_test(cpl.belt_legs.end_segment_leaves_drum_tangentially_when_span_bends_in
  belt_legs_ends.c LIBS elevsim_coupling)
elevsim_add_test(cpl.belt_legs.spheres_inside_the_loop_leave_with_their_energy
  belt_legs_loop.c LIBS elevsim_coupling)
elevsim_add_test(cpl.exchange_interval.m10_matches_m1 exchange_interval.c LIBS elevsim_coupling
  TIMEOUT 600)
elevsim_add_test(cpl.consistency.stiff_belt_loads_equal_prescribed consistency.c
  LIBS elevsim_coupling TIMEOUT 900)
elevsim_add_test(mdl.casing.buckets_clear_all_walls casing_clearance.c LIBS elevsim_coupling)
elevsim_add_test(mdl.casing.boot_trough_follows_bucket_sweep scooping_boot.c LIBS elevsim_coupling)
# refusals of derived or given casing dimensions, capacities and motor circuits
elevsim_add_test(mdl.casing.refusals_name_file_line_key_and_what_fits casing_refusals.c
  LIBS elevsim_coupling VALGRIND)
elevsim_add_test(mdl.elevator_case.reads_default_and_names_errors elevator_case.c
  LIBS elevsim_coupling)
# Validation against the book (long: hours on 2 cores; ctest -L long).
elevsim_add_test(cpl.validation.scooping_power_ratio_vs_book validation_scooping.c
  LIBS elevsim_coupling LABELS long TIMEOUT 36000)
# elevsim design: breakdown vs the drive's account, hand rule, capstan, a set with a gap
elevsim_add_test(cpl.design.grain_hand_rule_capstan_and_takeup_gap design.c
  LIBS elevsim_coupling TIMEOUT 900)
# elevsim design --coupled: the fast path against the coupled run at 0.79 m/s (long: ~5 min)
elevsim_add_test(cpl.design.coupled_directflow_0.79_within_10pct design_coupled.c
  LIBS elevsim_coupling LABELS long TIMEOUT 3600)
# the circulated boot: one run per speed (ctest -j2 runs them at once), then their ratio
elevsim_add_test(cpl.validation.scooping_circulated.ratio_vs_book
  validation_scooping_circulated.c LIBS elevsim_coupling LABELS long ARGS ratio)
foreach(v 0.39 1.58)
  add_test(NAME cpl.validation.scooping_circulated.steady_${v}_vs_book
    COMMAND t_cpl_validation_scooping_circulated_ratio_vs_book ${v}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(cpl.validation.scooping_circulated.steady_${v}_vs_book PROPERTIES
    LABELS long TIMEOUT 36000 FIXTURES_SETUP scooping_circulated
    ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};ELEVSIM_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endforeach()
set_tests_properties(cpl.validation.scooping_circulated.ratio_vs_book PROPERTIES
  FIXTURES_REQUIRED scooping_circulated)
elevsim_add_test(cpl.validation.discharge_regime_vs_table_8_1 validation_discharge.c
  LIBS elevsim_coupling LABELS long TIMEOUT 72000)
elevsim_add_test(mdl.bucket_stl.reads_back_parametric_bucket bucket_stl.c LIBS elevsim_coupling)
elevsim_add_test(cpl.settle.parked_bed_settles_and_audit_restarts settle.c LIBS elevsim_coupling)
elevsim_add_test(cpl.checkpoint.resume_bit_identical checkpoint_resume.c LIBS elevsim_coupling VALGRIND)
elevsim_add_test(cpl.validation.directflow_drag_vs_eq_4_11 validation_directflow.c
  LIBS elevsim_coupling LABELS long TIMEOUT 36000)
# wear (cpl/wear_map.h): the bucket wear map against sliding spheres
elevsim_add_test(cpl.wear.map_sums_buckets_into_regions wear_map.c LIBS elevsim_coupling)
elevsim_add_test(cpl.wear.run_applies_machine_effects_and_writes_wear wear_run.c
  LIBS elevsim_coupling)
add_dependencies(t_cpl_wear_run_applies_machine_effects_and_writes_wear elevsim)
elevsim_add_test(cpl.wear.scooping_front_edge_wears_most_ch12 wear_scooping.c
  LIBS elevsim_coupling LABELS long TIMEOUT 3600)
add_dependencies(t_cpl_wear_scooping_front_edge_wears_most_ch12 elevsim)
# the coupled run's channel tables, reducers and writers (cpl/run.h)
elevsim_add_test(cpl.run.summary_channels_reduce_the_series_and_reach_every_writer run_summary.c
  LIBS elevsim_coupling VALGRIND)
elevsim_add_test(cpl.directflow.stream_drag_matches_eq_4_11_momentum stream_drag.c
  LIBS elevsim_coupling)
# a sphere squeezed between a driven sheet and a wall stays on its side (dem_part_set_sheet_side)
elevsim_add_test(cpl.sheet.squeezed_sphere_stays_on_its_side_and_energy_closes sheet_squeeze.c
  LIBS elevsim_coupling)
# book ch. 11 Fig. 11.3: the force on a filling bucket, scooping against direct flow
elevsim_add_test(cpl.validation.fill_force_scooping_vs_directflow validation_fill_methods.c
  LIBS elevsim_coupling LABELS long TIMEOUT 7200)
add_dependencies(t_cpl_validation_fill_force_scooping_vs_directflow elevsim)
# the coupled subcommands' command line: a bad value or option is named, exit 2, nothing written
add_test(NAME cmd.run_fill.bad_options_name_option_and_text_exit_2
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cmd_options.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cmd_options)
set_tests_properties(cmd.run_fill.bad_options_name_option_and_text_exit_2
  PROPERTIES LABELS unit TIMEOUT 120)
# settings that would never advance or would run past the request: file:line or option, exit 1,
# nothing written
add_test(NAME cmd.dem_run.intervals_below_the_step_and_long_exchanges_refused
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cmd_refusals.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cmd_refusals)
set_tests_properties(cmd.dem_run.intervals_below_the_step_and_long_exchanges_refused
  PROPERTIES LABELS unit TIMEOUT 120 ENVIRONMENT OMP_NUM_THREADS=1)
# a family of machines (drum radius 0.1-0.6 m, centres 1.6-40 m, 18-400 buckets,
# 0.5-4 m/s) with derived casing, motor circuit and gear ratio loads and runs a short coupled case
add_test(NAME cpl.family.any_machine_builds_its_casing_and_runs
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/machine_family.sh $<TARGET_FILE:elevsim>
          ${CMAKE_CURRENT_BINARY_DIR}/machine_family)
set_tests_properties(cpl.family.any_machine_builds_its_casing_and_runs
  PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
# one convention for every subcommand: --help on stdout (exit 0), --version, the new option
# names and the old ones with a deprecation message (docs/command-line.md)
add_test(NAME cmd.every_command_help_version_and_option_names
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cmd_convention.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cmd_convention)
set_tests_properties(cmd.every_command_help_version_and_option_names
  PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
# a coupled run killed at 30 / 60 / 90 % resumes from its checkpoint to the uninterrupted
# run's outputs, byte for byte; SIGTERM writes a checkpoint and a valid partial summary
add_test(NAME cmd.run.killed_run_resumes_to_the_uninterrupted_outputs
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_kill.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/checkpoint_kill)
set_tests_properties(cmd.run.killed_run_resumes_to_the_uninterrupted_outputs
  PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
add_test(NAME cmd.fill.killed_fill_resumes_to_the_uninterrupted_outputs
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/fill_checkpoint.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fill_checkpoint)
set_tests_properties(cmd.fill.killed_fill_resumes_to_the_uninterrupted_outputs
  PROPERTIES LABELS slow TIMEOUT 900 ENVIRONMENT OMP_NUM_THREADS=1)
elevsim_add_test(mdl.elevator_case.duty_sets_the_dem_feed duty_feed.c LIBS elevsim_coupling)
# a coupled run stops at the DEM case's run.max_overlap_R, with no summary
add_test(NAME cmd.run.contact_deeper_than_max_overlap_stops_the_run
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/overlap_stop.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/overlap_stop)
set_tests_properties(cmd.run.contact_deeper_than_max_overlap_stops_the_run
  PROPERTIES LABELS unit TIMEOUT 300)
# the energy-gain stop (run.max_energy_gain): spheres pinched in the plate-drum wedge
add_test(NAME cmd.run.pinched_spheres_creating_energy_stop_the_run
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/energy_gain_stop.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/energy_gain_stop)
set_tests_properties(cmd.run.pinched_spheres_creating_energy_stop_the_run
  PROPERTIES LABELS slow TIMEOUT 1800)
# white-box tests: the internal test hook of coupling/src/lib/sim_testing.h
foreach(t t_cpl_drums_particle_torque_on_drums_reaches_drive
          t_cpl_belt_legs_sphere_on_moving_leg_rolls_at_two_sevenths_and_work_reaches_drive
          t_cpl_belt_legs_end_segment_leaves_drum_tangentially_when_span_bends_in)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR}/coupling/src/lib)
endforeach()
# --branch: a checkpoint continued with the case's material values (docs/command-line.md)
add_test(NAME cmd.fill.branch_takes_the_cases_friction_from_a_checkpoint
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/fill_branch.sh $<TARGET_FILE:elevsim>
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/fill_branch)
set_tests_properties(cmd.fill.branch_takes_the_cases_friction_from_a_checkpoint
  PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT OMP_NUM_THREADS=1)
