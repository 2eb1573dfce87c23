# Multi-sphere clumps (dem/clump.h, docs/clumps.md): mass properties, the free rigid body,
# resting on a face with the energy account, same-body exclusion, restart, and the case keys.
elevsim_add_test(dem.clump.mass_and_inertia_of_sphere_unions_match_analytic_and_monte_carlo
  clump_mass.c LIBS PkgConfig::GSL)
elevsim_add_test(dem.clump.free_body_conserves_energy_and_momentum_and_flips_about_the_middle_axis
  clump_free_body.c LIBS PkgConfig::GSL)
elevsim_add_test(dem.clump.cube8_dropped_on_a_plane_rests_on_a_face_and_energy_account_closes
  clump_drop.c)
elevsim_add_test(dem.clump.members_of_one_body_never_touch clump_exclusion.c)
elevsim_add_test(dem.clump.restart_with_clumps_continues_bit_identically clump_restart.c)
elevsim_add_test(dem.clump.case_keys_load_clumps_and_errors_name_file_line_key clump_case.c)
elevsim_add_test(dem.clump.coarse_graining_keeps_the_beverloo_hopper_flow_s1_vs_s2 clump_cg_hopper.c
  LABELS long TIMEOUT 3600)
elevsim_add_test(dem.clump.snapshots_write_body_poses clump_snapshot_io.c LIBS PkgConfig::HDF5)
elevsim_add_test(dem.clump.step_check_uses_the_members_mass_share clump_timestep.c)

elevsim_add_test(dem.clump.member_contact_mass_is_the_body_mass_rebounds_of_dumbbell_and_face_down_cube8
  clump_rebound.c)
elevsim_add_test(dem.clump.rate_inserters_follow_mass_and_count_schedules_without_overlap
  clump_rate_insert.c)
