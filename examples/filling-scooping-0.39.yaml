# filling analyses (elevsim fill) while scooping a 10 000-sphere boot at 0.39 m/s (book ch. 11)
# Run: build/elevsim fill examples/filling-scooping-0.39.yaml     (docs/analyses.md, section Filling)
elevsim: coupled-case-1
description: "filling analyses while scooping the 10 000-sphere boot at 0.39 m/s: digging force per bucket, A = int F ds, A_h (eq 4.15), k_phi, Q_h (eq 4.1)"
dem_case: validation-scooping-0.39.dem.yaml
machine: validation-elevator
drive:
  frequency_Hz: 20              # Table 8.1: 0.39 m/s
  initial_speed_m_s: 0.39
coupling:
  exchange_every: 1
bucket:
  material: abs-printed
casing:
  walls_material: steel
  covers_material: plexiglas
summary:
  feed_height_m: 0.35
  G_scale: 0.01
