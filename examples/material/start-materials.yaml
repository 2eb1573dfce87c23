# Starting guesses for lab-abs-bulk.yaml: the shipped abs-particles and steel (Table 6.1) with
# the particle-particle friction deliberately off (0.25 / 0.01 instead of Table 6.2's 0.40 /
# 0.021), so that the fit has to find it. Format: docs/case-format.md (materials-1).
elevsim: materials-1
materials:
  steel: {poisson: 0.30, shear_modulus_Pa: 8.08e10, density_kg_m3: 7850, density_certain: true}
  abs-particles: {poisson: 0.35, shear_modulus_Pa: 8.89e8, density_kg_m3: 1780, density_certain: true}
interactions:
  - {materials: [abs-particles, steel], restitution: 0.76, static_friction: 0.44, rolling_friction: 0.013}
  - {materials: [abs-particles, abs-particles], restitution: 0.49, static_friction: 0.25, rolling_friction: 0.01}
