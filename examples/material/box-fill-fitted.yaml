# The fitted materials in use: the DEM box fill of examples/dem-box-fill.yaml, reduced, with the
# materials file written by calibrate-material (run it first, from the repository root:
#   build/elevsim calibrate-material -o examples/material/fitted-abs.yaml examples/material/lab-abs-walls.yaml
#   build/elevsim dem examples/material/box-fill-fitted.yaml
elevsim: dem-case-1
materials_file: fitted-abs.yaml      # relative to this file
materials: [abs-particles, plexiglas, steel]
run:
  duration_s: 0.2
  dt_fraction: 0.25                  # the step the materials were fitted for
  gravity: earth
  max_impact_speed_m_s: 3
  seed: 1
  threads: 1
  domain: {lo_m: [-0.05, -0.05, -0.05], hi_m: [0.15, 0.15, 0.40]}
parts:
  - {type: plane, point_m: [0, 0, 0],    normal: [0, 0, 1],  material: steel}
  - {type: plane, point_m: [0, 0, 0],    normal: [1, 0, 0],  material: plexiglas}
  - {type: plane, point_m: [0.1, 0, 0],  normal: [-1, 0, 0], material: plexiglas}
  - {type: plane, point_m: [0, 0, 0],    normal: [0, 1, 0],  material: plexiglas}
  - {type: plane, point_m: [0, 0.1, 0],  normal: [0, -1, 0], material: plexiglas}
insert:
  - name: cloud
    type: box
    lo_m: [0, 0, 0.01]
    hi_m: [0.1, 0.1, 0.10]
    count: 500
    radius: {distribution: constant, radius_m: 0.003}
    velocity_m_s: [0, 0, 0]
    material: abs-particles
