# tests/analysis/: the book's design analyses from a run (issue #6): filling (boot), discharge
# (head). Each engineer appends their own tests.
elevsim_add_test(ana.filling.bucket_volume_vs_level_matches_analytic filling_volume.c)
elevsim_add_test(ana.filling.observer_counts_spheres_and_work_equals_lift filling_observer.c
  LIBS elevsim_coupling)
