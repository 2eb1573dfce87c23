# Machine parts through ODE: contact with planes, meshes and moving parts, STL input.
elevsim_add_test(dem.parts.resting_sphere_tessellated_plane_equals_analytic_within_0_5pct resting.c)
elevsim_add_test(dem.parts.rolling_across_edges_and_vertices_normal_force_within_0_5pct rolling.c)
elevsim_add_test(dem.parts.stl_ascii_binary_round_trip_and_broken_files_named stl.c VALGRIND)
elevsim_add_test(dem.parts.moving_part_velocity_enters_contact moving.c)
elevsim_add_test(dem.parts.part_load_equals_weight_and_torque_r_cross_f load.c)
elevsim_add_test(dem.parts.box_cylinder_mesh_edges_corners_match_plane_impact_within_0_5pct geometry.c)
elevsim_add_test(dem.parts.restart_state_restores_pose_and_contact_history state.c)
# unit test of an internal interface (the restart writer's): needs the private headers
target_include_directories(t_dem_parts_restart_state_restores_pose_and_contact_history PRIVATE
                           ${PROJECT_SOURCE_DIR}/dem/src)
elevsim_add_test(dem.parts.warm_step_with_part_contacts_allocates_nothing warm.c LABELS unit nosan)
elevsim_add_test(dem.parts.wear_sliding_work_mu_m_g_distance_on_crossed_triangles_within_1pct wear.c)
elevsim_add_test(dem.parts.part_contacts_bit_identical_on_1_and_2_threads threads.c)
elevsim_add_test(dem.parts.threaded_part_loads_weight_coulomb_wear_and_deterministic loads_threads.c)
# 2 threads: spinning OpenMP threads crawl on a loaded machine (26 s instead of 0.3 s at load
# 4.6); passive waiting changes no result (as tests/dem/verification)
set_tests_properties(dem.parts.threaded_part_loads_weight_coulomb_wear_and_deterministic PROPERTIES
  ENVIRONMENT "ELEVSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};ELEVSIM_BINARY_DIR=${PROJECT_BINARY_DIR};OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
