# Particle-particle friction of the 6 mm ABS spheres from an angle of repose and a bulk density
# (format: docs/material-calibration.md). Slow: every evaluation pours two piles of 1000
# spheres (about 1 min of CPU), and Levenberg-Marquardt needs ~10 of them.
#
#   build/elevsim calibrate-material -o fitted-abs-bulk.yaml examples/material/lab-abs-bulk.yaml
#
# The "measured" values are synthetic: the virtual tests' own results at Table 6.2's ABS-ABS
# mu_s = 0.40, mu_r = 0.021 (repose 14.45 deg, core bulk density 955.97 kg/m3 with 1000
# spheres, seed 1), so the fit should return those from the deliberately wrong start in
# start-materials.yaml (0.25 / 0.01). The tray and the cylinder are steel (the first wall).
# Caveat (docs/material-calibration.md): the repose angle of a pile this small scatters by ~2 deg
# and jumps with tiny parameter changes, so the fitted mu_r in particular is weakly determined;
# the reported sd covers the measurements' uncertainty only.
elevsim: lab-values-1
materials_file: start-materials.yaml
particle: abs-particles
radius_m: 0.003
dt_fraction: 0.25
fit: [static_friction, rolling_friction]
walls:
  - material: steel          # no measurements: only the tray's and the cylinder's material
particle_particle:
  n_particles: 1000
  repose:       {angles_deg: [14.447], uncertainty_deg: 1.0}
  bulk_density: {values_kg_m3: [955.97], uncertainty_kg_m3: 10}
