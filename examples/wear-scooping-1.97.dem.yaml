# DEM part of wear-scooping-1.97.yaml: the boot filled with 3000 ABS spheres of 4.5 mm radius (the bed
# volume of the 10 000 x 3 mm boot of ch. 11), placed at t = 0 in the trough under the boot drum.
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
  duration_s: 1.5
  dt_fraction: 0.19            # 10 steps per sphere-steel contact at 3 m/s (the solver's check)
  max_impact_speed_m_s: 3     # belt 1.97 m/s + fall; the steel-Plexiglas pair (never in contact) limits it
  seed: 1
  threads: 1
  domain: {lo_m: [-0.40, -0.10, -0.30], hi_m: [0.45, 0.10, 1.95]}

insert:
  - name: boot-fill
    type: box                 # under the boot drum, between the 45-degree boot slopes
    lo_m: [-0.22, -0.085, -0.226]
    hi_m: [0.22, 0.085, -0.06]
    count: 2963
    radius: {distribution: constant, radius_m: 0.0045}
    material: abs-particles

output:
  prefix: ../out/wear-scooping-1.97
  snapshot_every_s: 0.25
