# DEM verification suite: Chung & Ooi (2011) impact tests, Ai et al. (2011) rolling
# resistance, conservation and determinism. Public dem headers only; tolerances and sources are
# in each test's opening comment and in docs/verification.md. Label "slow": skipped under ASan.
set(V dem.verification)
# The Chung & Ooi set-ups are the case files in tests/dem/cases, loaded through mdl/dem_case.h.
add_compile_definitions(VF_CASE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../cases")
elevsim_add_test(${V}.co1_sphere_pair_hertz_force_overlap_duration_within_1pct co1_normal_spheres.c
  LABELS verification)
elevsim_add_test(${V}.co2_sphere_plane_hertz_force_overlap_duration_within_1pct co2_normal_wall.c
  LABELS verification)
elevsim_add_test(${V}.co3_sphere_plane_restitution_0.2_to_1_within_1pct co3_restitution_wall.c
  LABELS verification)
elevsim_add_test(${V}.co4_oblique_angles_gross_sliding_within_2pct co4_oblique_angle_wall.c
  LABELS verification)
elevsim_add_test(${V}.co5_oblique_tangential_speeds_gross_sliding_within_2pct
  co5_oblique_tangential_wall.c LABELS verification)
# Tests 6-8 run twice: at Chung & Ooi's e = 0.5, and at e = 1 (no damping), which checks the
# Coulomb impulse alone. The e = 0.5 runs guard the sliding reset (docs/verification.md,
# "What the tests guard").
foreach(t co6_spinning_sphere_plane:co6_oblique_spin_wall
          co7_equal_spheres_spinning:co7_spheres_spin
          co8_unequal_spheres_spinning:co8_spheres_unequal)
  string(REPLACE ":" ";" parts ${t})
  list(GET parts 0 name)
  list(GET parts 1 src)
  add_executable(t_${src} ${src}.c)
  target_include_directories(t_${src} PRIVATE ${ELEVSIM_TEST_SUPPORT})
  target_link_libraries(t_${src} PRIVATE elevsim_models elevsim_dem ${MATH_LIB})
  foreach(e 0.5 1)
    if(e STREQUAL "0.5")
      set(tn ${V}.${name}_gross_sliding_within_2pct)
    else()
      set(tn ${V}.${name}_undamped_e1_gross_sliding_within_2pct)
    endif()
    add_test(NAME ${tn} COMMAND t_${src} ${e} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(${tn} PROPERTIES LABELS verification TIMEOUT 300
      ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")
  endforeach()
endforeach()
elevsim_add_test(${V}.rolling_type_a_stopping_time_and_distance_within_2pct rolling_cdt_stop.c
  LABELS verification)
elevsim_add_test(${V}.rolling_type_c_holds_ball_below_mu_r_rolls_above rolling_epsd_slope.c
  LABELS verification)
elevsim_add_test(${V}.elastic_gas_in_box_keeps_energy_1e-4_over_1e5_steps gas_energy.c
  LABELS verification slow)
elevsim_add_test(${V}.pair_contacts_conserve_momentum_to_roundoff momentum_pairs.c
  LABELS verification slow)
elevsim_add_test(${V}.same_threads_bit_identical_1_vs_2_threads_roundoff threads_bit_identity.c
  LABELS verification slow)
# The 2-thread runs: OpenMP threads that spin at barriers crawl on a loaded CI machine (26 s
# instead of 3 s measured at load 17 on 2 cores); passive waiting changes no result.
foreach(tn ${V}.pair_contacts_conserve_momentum_to_roundoff
           ${V}.same_threads_bit_identical_1_vs_2_threads_roundoff)
  set_tests_properties(${tn} PROPERTIES ENVIRONMENT
    "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};ELEVSIM_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endforeach()
