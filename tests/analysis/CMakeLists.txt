# tests/analysis/: the book's design analyses from a run (issue #6): filling (boot), discharge
# (head). Each engineer appends their own tests.
elevsim_add_test(ana.filling.bucket_volume_vs_level_matches_analytic filling_volume.c)
