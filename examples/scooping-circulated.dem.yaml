# DEM part of scooping-circulated-*.yaml: the shaped scooping boot of validation-scooping-boot.dem.yaml
# (10 000 ABS spheres of 3 mm, 2.0 kg, placed at t = 0 in the trough) and 1.2 kg more fed into the
# down shaft above the boot over the first 2 s (0.6 kg/s, x 0.21 .. 0.245 m between the down-leg
# buckets' reach and the outer wall, z 0.30 m). `elevsim fill --circulate` returns what the chute
# discharges into the same shaft, so 3.2 kg circulate and the boot keeps a bed the buckets dig in a
# steady state, as in the book's circulation runs.
# STIFFNESS SCALED as in validation-default.dem.yaml (G / 100); Table 6.2 friction and restitution.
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
  duration_s: 6.0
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

  - name: boot-feed
    type: rectangle
    corner_m: [0.21, -0.06, 0.30]
    edge1_m: [0.035, 0, 0]
    edge2_m: [0, 0.12, 0]
    mass_rate_kg_s: 0.6
    duration_s: 2.0
    radius: {distribution: constant, radius_m: 0.003}
    velocity_m_s: [0, 0, -0.5]
    velocity_spread_m_s: 0.05
    material: abs-particles

output:
  prefix: ../out/scooping-circulated
  snapshot_every_s: 0.1
