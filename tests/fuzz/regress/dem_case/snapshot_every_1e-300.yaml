# A DEM-only example: fill a small transparent box (Plexiglas walls, printed-ABS floor) with the
# book's 6 mm ABS calibration spheres -- 2000 dropped at once from a cloud above the box, then
# 0.1 kg more poured through a chute inlet at 1 kg/s -- and let them settle.
# Runs in well under a minute on one core:   build/elevsim dem examples/dem-box-fill.yaml
# Format: docs/case-format.md. Materials and pair values: models/data/materials.yaml
# (Gelnar & Zegzulka 2019, Tables 6.1 and 6.2).
elevsim: dem-case-1

materials: [abs-particles, plexiglas, abs-printed]

run:
  duration_s: 0.25
  dt_fraction: 0.3            # of the Rayleigh step (EDEM users run at 0.2-0.4)
  gravity: earth
  max_impact_speed_m_s: 3     # the cloud falls at most ~0.25 m
  seed: 1
  threads: 1
  domain: {lo_m: [-0.05, -0.05, -0.05], hi_m: [0.15, 0.15, 0.40]}

parts:
  - {type: plane, point_m: [0, 0, 0],    normal: [0, 0, 1],  material: abs-printed}  # floor
  - {type: plane, point_m: [0, 0, 0],    normal: [1, 0, 0],  material: plexiglas}
  - {type: plane, point_m: [0.1, 0, 0],  normal: [-1, 0, 0], material: plexiglas}
  - {type: plane, point_m: [0, 0, 0],    normal: [0, 1, 0],  material: plexiglas}
  - {type: plane, point_m: [0, 0.1, 0],  normal: [0, -1, 0], material: plexiglas}

particles:                    # two marked spheres, logged below (ids 1 and 2)
  - {position_m: [0.05, 0.05, 0.25], velocity_m_s: [0, 0, -1], radius_m: 0.003, material: abs-particles}
  - {position_m: [0.02, 0.08, 0.25], spin_rad_s: [0, 50, 0], radius_m: 0.003, material: abs-particles}

insert:
  - name: cloud
    type: box
    lo_m: [0, 0, 0.01]
    hi_m: [0.1, 0.1, 0.20]
    count: 2000
    radius: {distribution: normal, mean_m: 0.003, sd_m: 0.0001}
    velocity_m_s: [0, 0, 0]
    material: abs-particles
  - name: chute
    type: rectangle
    corner_m: [0.03, 0.03, 0.23]
    edge1_m: [0.04, 0, 0]
    edge2_m: [0, 0.04, 0]
    mass_rate_kg_s: 1.0
    start_s: 0.05
    duration_s: 0.1
    radius: {distribution: constant, radius_m: 0.003}
    velocity_m_s: [0, 0, -1.0]
    velocity_spread_m_s: 0.05
    material: abs-particles

output:
  prefix: ../out/dem-box-fill  # relative to this file
  snapshot_every_s: 1e-300
  restart_every_s: 0.1         # <prefix>_restart.h5, rewritten; resume with --restart
  part_loads_every_s: 0.005
  log_particles: [1, 2]
  log_every_s: 0.005
  log_format: csv
