# DEM part of validation-scooping-boot-0.39.yaml / -1.58.yaml: the book's scooping test (ch. 11), 10 000
# ABS spheres (2.0 kg) in a boot SHAPED TO THE BUCKETS' PATH (casing.boot_clearance_m: a half-cylinder
# trough about the boot drum axis, 12 mm below the buckets' sweep; [assumed], docs/coupled-run.md).
# Placed at t = 0 in four boxes inscribed in the trough (every corner within 0.217 m of the axis, so
# no sphere starts outside the trough), in proportion to the free volume of each; no feed.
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
  duration_s: 3.0
  dt_fraction: 0.19            # 10 steps per sphere-steel contact at 3 m/s (the solver's check)
  max_impact_speed_m_s: 3
  seed: 1
  threads: 1
  domain: {lo_m: [-0.40, -0.10, -0.30], hi_m: [0.45, 0.10, 1.95]}

insert:
  - {name: boot-fill-top, type: box, lo_m: [-0.21, -0.085, -0.054], hi_m: [0.21, 0.085, -0.004], count: 2600,
     radius: {distribution: constant, radius_m: 0.003}, material: abs-particles}
  - {name: boot-fill-upper, type: box, lo_m: [-0.175, -0.085, -0.125], hi_m: [0.175, 0.085, -0.054], count: 3300,
     radius: {distribution: constant, radius_m: 0.003}, material: abs-particles}
  - {name: boot-fill-lower, type: box, lo_m: [-0.11, -0.085, -0.187], hi_m: [0.11, 0.085, -0.125], count: 3500,
     radius: {distribution: constant, radius_m: 0.003}, material: abs-particles}
  - {name: boot-fill-bottom, type: box, lo_m: [-0.05, -0.085, -0.211], hi_m: [0.05, 0.085, -0.187], count: 600,
     radius: {distribution: constant, radius_m: 0.003}, material: abs-particles}

output:
  prefix: ../out/validation-scooping-boot
  snapshot_every_s: 0.1
