# DEM part of the grain elevator's short coupled run (examples/grain-elevator.yaml): wheat fed
# through the feed chute at 24 t/h (6.67 kg/s).
# Format: docs/case-format.md. The casing, drums and buckets are added by the coupled case.
#
# COARSE-GRAINED AND STIFFNESS SCALED: a wheat kernel (about 4 mm equivalent sphere) is modelled
# by 10 mm spheres of the kernel density (1400 kg/m3, models/data/bulk-materials.yaml), and the
# shear moduli are 1e7 Pa (a kernel is ~1e9 Pa) so that the time step is about 2e-5 s. The walls
# keep G/rho of the spheres (the solver checks each material's own step). Interactions: typical
# DEM values for wheat [assumed]: restitution 0.5, static friction 0.5 grain-grain and 0.35 on
# steel (models/data/bulk-materials.yaml), rolling friction 0.02. The summary says so (G_scale).
elevsim: dem-case-1

materials:
  - {name: wheat, poisson: 0.30, shear_modulus_Pa: 1.0e7, density_kg_m3: 1400}
  - {name: polyethylene, poisson: 0.40, shear_modulus_Pa: 1.0e7, density_kg_m3: 950}
  - {name: steel, poisson: 0.30, shear_modulus_Pa: 5.6e7, density_kg_m3: 7850}
  - {name: glass, poisson: 0.22, shear_modulus_Pa: 1.8e7, density_kg_m3: 2500}

interactions:
  - {materials: [wheat, wheat], restitution: 0.5, static_friction: 0.5, rolling_friction: 0.02}
  - {materials: [wheat, polyethylene], restitution: 0.5, static_friction: 0.3, rolling_friction: 0.02}
  - {materials: [wheat, steel], restitution: 0.5, static_friction: 0.35, rolling_friction: 0.02}
  - {materials: [wheat, glass], restitution: 0.5, static_friction: 0.3, rolling_friction: 0.02}

run:
  duration_s: 1.0
  dt_fraction: 0.18
  max_impact_speed_m_s: 5      # buckets at 2.5 m/s meet grain falling from the chute
  seed: 1
  threads: 1
  domain: {lo_m: [-0.80, -0.20, -0.60], hi_m: [1.10, 0.20, 12.60]}

insert:
  - name: feed
    type: rectangle             # above the upper end of the feed chute (45 deg)
    corner_m: [-0.62, -0.08, 0.90]
    edge1_m: [0.06, 0, 0]
    edge2_m: [0, 0.16, 0]
    mass_rate_kg_s: 6.67
    radius: {distribution: constant, radius_m: 0.005}
    velocity_m_s: [0.5, 0, -0.5]
    velocity_spread_m_s: 0.05
    material: wheat

output:
  prefix: ../out/grain-elevator
  snapshot_every_s: 0.05
