# tests/analysis/: the book's design analyses from a run: filling (boot), discharge
# (head). Each engineer appends their own tests.
elevsim_add_test(ana.filling.bucket_volume_vs_level_matches_analytic filling_volume.c VALGRIND)
elevsim_add_test(ana.filling.observer_counts_spheres_and_work_equals_lift filling_observer.c
  LIBS elevsim_coupling)
# >>> discharge (head): observer cpl/discharge.h, sweep `elevsim sweep discharge`
elevsim_add_test(ana.discharge.throw_follows_eq_4_9_4_10_within_1pct discharge_throw.c
  LIBS elevsim_coupling)
elevsim_add_test(ana.discharge.pole_method_and_eq_4_8_match_bucket_geometry discharge_pole.c
  LIBS elevsim_coupling)
elevsim_add_test(ana.discharge.regimes_at_3_speeds_vs_book_and_eq_4_8 discharge_regimes.c
  LIBS elevsim_coupling)
elevsim_add_test(ana.discharge.speed_field_rigid_speed_and_hdf5_round_trip discharge_field_io.c
  LIBS elevsim_coupling PkgConfig::HDF5)
set_tests_properties(ana.discharge.speed_field_rigid_speed_and_hdf5_round_trip PROPERTIES
  FIXTURES_SETUP cpl_discharge_field)
elevsim_add_test(ana.discharge.bucket_tilt_continuous_across_span_grid discharge_bucket_tilt.c
  LIBS elevsim_coupling)
# Long: the full sweep over Table 8.1 through `elevsim sweep discharge` (~10 CPU min).
elevsim_add_test(ana.discharge.sweep_17_speeds_vs_book discharge_sweep.c
  LABELS long TIMEOUT 14400)
# <<< discharge
