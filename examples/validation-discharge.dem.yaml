# DEM part of validation-discharge.yaml: the book's single-bucket discharge test -- one bucket pre-filled
# with 150 g of spheres (746), carried over the head; the 17 speeds of Table 8.1 are run with
# `elevsim run examples/validation-discharge.yaml --frequency-Hz F --speed V` (docs/coupled-run.md)
# or all at once, observed by the discharge analysis, with `elevsim sweep discharge`
# (docs/analyses.md).
# The fill box is the cavity of bucket 12 at t = 0 (attachment point (-0.125, 0, 0.467) m on
# the up leg), up to 6 cm above its rim; spheres above the rim settle into it.
# STIFFNESS SCALED as in validation-default.dem.yaml: particle and bucket G = 8.89e6 Pa (1/100 of
# Table 6.1), steel 3.92e7 Pa, Plexiglas 8.26e6 Pa; Table 6.2 friction and restitution as printed.
elevsim: dem-case-1

materials:
  - {name: abs-particles, poisson: 0.35, shear_modulus_Pa: 8.89e6, density_kg_m3: 1780}
  - {name: abs-printed, poisson: 0.35, shear_modulus_Pa: 8.89e6, density_kg_m3: 2180}
  - {name: steel, poisson: 0.30, shear_modulus_Pa: 3.92e7, density_kg_m3: 7850}
  - {name: plexiglas, poisson: 0.38, shear_modulus_Pa: 8.26e6, density_kg_m3: 1180}

interactions:                 # Table 6.2: the ABS spheres against each material
  - {materials: [abs-particles, abs-particles], restitution: 0.49, static_friction: 0.40, rolling_friction: 0.021}
  - {materials: [abs-particles, abs-printed], restitution: 0.34, static_friction: 0.54, rolling_friction: 0.024}
  - {materials: [abs-particles, steel], restitution: 0.76, static_friction: 0.44, rolling_friction: 0.013}
  - {materials: [abs-particles, plexiglas], restitution: 0.79, static_friction: 0.54, rolling_friction: 0.004}

run:
  duration_s: 2.0
  dt_fraction: 0.19            # 10 steps per sphere-steel contact at 3 m/s (the solver's check)
  max_impact_speed_m_s: 3     # belt 1.58 m/s + fall; the steel-Plexiglas pair (never in contact) limits it
  seed: 1
  threads: 1
  domain: {lo_m: [-0.40, -0.10, -0.30], hi_m: [0.45, 0.10, 1.95]}

insert:
  - name: bucket-fill
    type: box
    lo_m: [-0.174, -0.045, 0.472]
    hi_m: [-0.132, 0.045, 0.60]
    count: 746
    radius: {distribution: constant, radius_m: 0.003}
    velocity_m_s: [0, 0, 0.79]
    material: abs-particles

output:
  prefix: ../out/validation-discharge
  snapshot_every_s: 0.02
