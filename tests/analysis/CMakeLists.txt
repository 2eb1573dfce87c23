# tests/analysis/: the book's design analyses from a run (issue #6): filling (boot), discharge
# (head). Each engineer appends their own tests.
elevsim_add_test(ana.filling.bucket_volume_vs_level_matches_analytic filling_volume.c)
elevsim_add_test(ana.filling.observer_counts_spheres_and_work_equals_lift filling_observer.c
  LIBS elevsim_coupling)
# >>> discharge (head): observer cpl/discharge.h, sweep `elevsim sweep discharge`
elevsim_add_test(ana.discharge.throw_follows_eq_4_9_4_10_within_1pct discharge_throw.c
  LIBS elevsim_coupling)
elevsim_add_test(ana.discharge.pole_method_and_eq_4_8_match_bucket_geometry discharge_pole.c
  LIBS elevsim_coupling)
# <<< discharge
