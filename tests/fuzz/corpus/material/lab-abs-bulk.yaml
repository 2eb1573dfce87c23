# Particle-particle friction of the 6 mm ABS spheres from an angle of repose, a bulk density and
# the book's tilting plane for the pair (a plate of glued spheres on a plate of the spheres'
# material), format: docs/material-calibration.md.
#
#   build/elevsim calibrate-material -o fitted-abs-bulk.yaml examples/material/lab-abs-bulk.yaml
#
# The "measured" values are synthetic, those of tests/labtest/pp_fit.c: the virtual tests at
# mu_s = 0.40, mu_r = 0.05 (G/100, dt 0.19 T_R), three pours of 1000 spheres with seeds 101-103
# (not the fit's seeds: an independent sample of the pile's chaos, as a real pile is) and one
# tilt. The fit starts from start-materials-g100.yaml (0.28 / 0.025). Why the tilt is there:
# the repose angle and the bulk density respond to mu_s and mu_r in nearly the same ratio, so on
# their own they fix one combination of the two (docs). Cost: 2-3 star designs of 5 points x 4
# seeds, each a repose and a bulk pour (~7 s CPU together): 5-7 min CPU.
elevsim: lab-values-1
materials_file: start-materials-g100.yaml
particle: abs-particles
radius_m: 0.003
dt_fraction: 0.19            # the machine cases' step (>= 10 steps per contact at G/100)
fit: [static_friction, rolling_friction]
walls:
  - material: steel          # first: the tray's and the cylinder's material (no measurements)
  - material: abs-particles  # the pair itself on the tilting plane
    sliding: {angles_deg: [21.8207], uncertainty_deg: 0.5}
particle_particle:
  n_particles: 1000
  seeds: [1, 2, 3, 4]
  bootstrap: 400
  repose:       {angles_deg: [20.701, 18.813, 18.023], uncertainty_deg: 0.5}
  bulk_density: {values_kg_m3: [945.07, 947.47, 938.36], uncertainty_kg_m3: 3}
