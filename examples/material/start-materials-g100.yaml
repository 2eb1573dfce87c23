# Start values for examples/material/lab-abs-bulk.yaml: the ABS spheres and the steel tray with
# the shear moduli scaled 1/100, as the machine cases run them (validation-discharge.dem.yaml):
# the angle of repose and the bulk density do not depend on G while the overlaps stay small
# (< 1e-3 R here), and a pour costs a tenth (dt grows as 1/sqrt(G)). The ABS-ABS friction is a
# deliberately wrong start (mu_s 0.28, mu_r 0.025) for the fit to move from.
elevsim: materials-1
materials:
  steel: {poisson: 0.30, shear_modulus_Pa: 8.08e8, density_kg_m3: 7850, density_certain: true}
  abs-particles: {poisson: 0.35, shear_modulus_Pa: 8.89e6, density_kg_m3: 1780, density_certain: true}
interactions:
  - {materials: [abs-particles, steel], restitution: 0.76, static_friction: 0.44, rolling_friction: 0.013}
  - {materials: [abs-particles, abs-particles], restitution: 0.49, static_friction: 0.28, rolling_friction: 0.025}
