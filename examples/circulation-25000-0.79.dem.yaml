# DEM part of circulation-25000-0.79.yaml: 25 000 spheres fed at 0.5 kg/s (2490 per s, 10 s) of ABS spheres down the feed chute
# (outlet 0.35 m above the boot axis, 45 deg, sheet [assumed]).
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
  duration_s: 14.0
  dt_fraction: 0.19            # 10 steps per sphere-steel contact at 3 m/s (the solver's check)
  max_impact_speed_m_s: 3
  seed: 1
  threads: 1
  domain: {lo_m: [-0.40, -0.10, -0.30], hi_m: [0.45, 0.10, 1.95]}

insert:
  - name: feed
    type: rectangle           # above the upper end of the feed chute
    corner_m: [-0.29, -0.035, 0.47]
    edge1_m: [0.03, 0, 0]
    edge2_m: [0, 0.07, 0]
    count: 25000
    count_per_s: 2490         # 0.5 kg/s: the 25 000 are in after 10 s
    radius: {distribution: constant, radius_m: 0.003}
    velocity_m_s: [0.3, 0, -0.8]  # faster than the direct-flow case: 2490 per s must clear the rectangle
    velocity_spread_m_s: 0.05
    material: abs-particles

output:
  prefix: ../out/circulation-25000-0.79
  snapshot_every_s: 0.25
