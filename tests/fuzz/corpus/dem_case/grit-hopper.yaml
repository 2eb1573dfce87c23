# Steel grit (the book's 5 x 5 x 8 mm grain, clump preset grit_5x5x8: 16 spheres; Gelnar &
# Zegzulka 2019, ch. 6) discharging from a small flat-bottomed hopper: 48 x 48 mm, a square
# orifice of 28 mm (3.5 grain lengths). 60 grains dropped at once, then 0.05 kg more poured in
# from above at 0.25 kg/s (a clump mass-rate inserter). 90 of the 112 grains run out; the last
# ~20 end in an arch over the orifice (elongated grains interlock where spheres of the same
# volume would still flow at D/d ~ 5).
# Steel with G / 10 000 (8.08e6 Pa) so that the step is 24 us, as is common for flow studies
# (stiffness hardly changes a dense flow; it does change contact forces and wear: do not use
# these for loads). Runs in a few seconds on one core:
#   build/elevsim dem examples/clumps/grit-hopper.yaml
# Format: docs/case-format.md (clumps: docs/clumps.md).
elevsim: dem-case-1

materials:
  - {name: grit-soft, poisson: 0.30, shear_modulus_Pa: 8.08e6, density_kg_m3: 7850}
  - {name: wall, poisson: 0.30, shear_modulus_Pa: 8.08e6, density_kg_m3: 7850}
interactions:              # steel on steel (no table value in the book for grit: typical ones)
  - {materials: [grit-soft, grit-soft], restitution: 0.4, static_friction: 0.5, rolling_friction: 0.05}
  - {materials: [grit-soft, wall], restitution: 0.4, static_friction: 0.4, rolling_friction: 0.05}

clumps:
  grit: {material: grit-soft, preset: grit_5x5x8}

run:
  duration_s: 0.6
  dt_fraction: 0.18
  gravity: earth
  max_impact_speed_m_s: 2
  seed: 1
  threads: 1
  domain: {lo_m: [-0.1, -0.1, -0.05], hi_m: [0.1, 0.1, 0.3]}

parts:                     # side walls (planes), bottom: four plates around the orifice
  - {type: plane, point_m: [-0.024, 0, 0], normal: [1, 0, 0], material: wall}
  - {type: plane, point_m: [0.024, 0, 0], normal: [-1, 0, 0], material: wall}
  - {type: plane, point_m: [0, -0.024, 0], normal: [0, 1, 0], material: wall}
  - {type: plane, point_m: [0, 0.024, 0], normal: [0, -1, 0], material: wall}
  - {type: box, lo_m: [-0.03, -0.03, -0.005], hi_m: [-0.014, 0.03, 0], material: wall}
  - {type: box, lo_m: [0.014, -0.03, -0.005], hi_m: [0.03, 0.03, 0], material: wall}
  - {type: box, lo_m: [-0.014, -0.03, -0.005], hi_m: [0.014, -0.014, 0], material: wall}
  - {type: box, lo_m: [-0.014, 0.014, -0.005], hi_m: [0.014, 0.03, 0], material: wall}

insert:
  - {name: fill, type: box, clump: grit, count: 60, lo_m: [-0.024, -0.024, 0.012],
     hi_m: [0.024, 0.024, 0.09]}
  - {name: pour, type: box, clump: grit, mass_rate_kg_s: 0.25, start_s: 0.05, duration_s: 0.2,
     lo_m: [-0.02, -0.02, 0.10], hi_m: [0.02, 0.02, 0.13], velocity_m_s: [0, 0, -0.5]}

output:
  prefix: ../../out/grit-hopper   # relative to this file
  snapshot_every_s: 0.05
