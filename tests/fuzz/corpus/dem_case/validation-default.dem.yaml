# DEM part of the short default coupled run (examples/validation-default.yaml): the 6 mm ABS
# spheres of Tables 6.1/6.2 fed through the feed chute of the validation elevator at 0.3 kg/s.
# Format: docs/case-format.md. The casing and the buckets are added by the coupled case.
#
# STIFFNESS SCALED: the shear moduli of the particles and of the printed bucket are 1/100 of
# Table 6.1 (8.89e6 instead of 8.89e8 Pa) so that the time step is 10x longer (Rayleigh step
# ~ 1/sqrt(G)). The wall materials are scaled so that their own Rayleigh step is not shorter
# than the spheres' (the solver checks every material, walls included): steel G = 3.92e7 Pa
# (G/rho as the spheres'), Plexiglas 8.26e6 Pa (1/100). The sphere-wall contact stiffness is
# then still set mostly by the softer ABS. Restitution and friction (Table 6.2) are unchanged.
# The summary says so (G_scale).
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
  duration_s: 1.2
  dt_fraction: 0.19            # 10 steps per sphere-steel contact at 3 m/s (the solver's check)
  max_impact_speed_m_s: 3     # belt 0.79 m/s, fall from the chute ~ 1 m/s
  seed: 1
  threads: 1                  # the drive train (serial) dominates at this size
  domain: {lo_m: [-0.40, -0.10, -0.30], hi_m: [0.45, 0.10, 1.95]}

insert:
  - name: feed
    type: rectangle             # above the upper end of the feed chute (45 deg, x -0.30 .. -0.20)
    corner_m: [-0.29, -0.035, 0.47]
    edge1_m: [0.03, 0, 0]
    edge2_m: [0, 0.07, 0]
    mass_rate_kg_s: 0.3
    radius: {distribution: constant, radius_m: 0.003}
    velocity_m_s: [0.3, 0, -0.3]
    velocity_spread_m_s: 0.05
    material: abs-particles

output:
  prefix: ../out/validation-default
  snapshot_every_s: 0.05
