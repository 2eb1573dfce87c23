# tests/labtest: the virtual lab tests of the material calibration and `elevsim calibrate-material`
# (docs/material-calibration.md).
elevsim_add_test(mdl.labtest.drop_recovers_restitution_within_1pct drop.c)
elevsim_add_test(mdl.labtest.tilting_plane_slide_recovers_mu_s_within_1pct slide.c)
elevsim_add_test(mdl.labtest.tilting_plane_roll_recovers_type_a_mu_r_within_2pct roll.c)
elevsim_add_test(mdl.labtest.calibrate_recovers_e_and_mu_s_from_synthetic_lab_values calibrate.c)
add_test(NAME mdl.labtest.calibrate_recovers_e_mu_s_mu_r_G_from_synthetic_lab_values
         COMMAND t_mdl_labtest_calibrate_recovers_e_and_mu_s_from_synthetic_lab_values full
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.labtest.calibrate_recovers_e_mu_s_mu_r_G_from_synthetic_lab_values
  PROPERTIES LABELS long TIMEOUT 1200
  ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")

# The command: a bad lab file is refused naming file, line and key.
add_test(NAME mdl.labtest.cli_bad_lab_file_names_file_line_key
         COMMAND $<TARGET_FILE:elevsim> calibrate-material -o cli-bad.yaml ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-angle.yaml
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.labtest.cli_bad_lab_file_names_file_line_key PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "bad-angle.yaml:9: angles_deg = 95: must be in \\[0.01, 80\\]")

# The pouring tests: physical bulk density, friction trends of density and repose (four pours).
elevsim_add_test(mdl.labtest.pour_bulk_density_and_repose_respond_to_friction pour.c LABELS long TIMEOUT 3000)

# The book's rolling set-up: a loaded plate on loose spheres (1 g, 0.05 T_R: see roll.c).
add_test(NAME mdl.labtest.tilting_plane_roll_plate_on_spheres_recovers_mu_r
         COMMAND t_mdl_labtest_tilting_plane_roll_recovers_type_a_mu_r_within_2pct plate
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(mdl.labtest.tilting_plane_roll_plate_on_spheres_recovers_mu_r
  PROPERTIES LABELS long TIMEOUT 1200 ENVIRONMENT "OMP_NUM_THREADS=1")

# The pile reading (sectors of visible sphere tops) on constructed cones: exact angle known.
elevsim_add_test(mdl.labtest.repose_reading_recovers_cone_angle_within_half_degree repose_read.c)
# The repose angle rises with mu_s and with mu_r (12 pours of 1000 spheres, G/100).
elevsim_add_test(mdl.labtest.repose_angle_rises_with_mu_s_and_mu_r repose_sensitivity.c
  LABELS long TIMEOUT 3000)
# The particle-particle fit (planes over star designs of pours, 4 seeds, bootstrap) recovers
# mu_s = 0.40, mu_r = 0.05 from synthetic repose + bulk values inside its 95 % intervals.
elevsim_add_test(mdl.labtest.calibrate_recovers_particle_pair_from_repose_and_bulk pp_fit.c
  LABELS long TIMEOUT 7200)
