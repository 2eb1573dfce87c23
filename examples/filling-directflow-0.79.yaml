# filling analyses (elevsim fill) of direct-flow filling at 0.79 m/s, 0.3 kg/s
# Run: build/elevsim fill examples/filling-directflow-0.79.yaml --fall-height 0.12     (docs/analyses.md, section Filling)
elevsim: coupled-case-1
description: "filling analyses of direct-flow filling at 0.79 m/s, 0.3 kg/s: direct-flow force per bucket vs eq 4.11, k_phi, Q_h (eq 4.1) vs measured"
dem_case: validation-directflow-0.79.dem.yaml
machine: validation-elevator
drive:
  frequency_Hz: 40              # Table 8.1: 0.79 m/s
  initial_speed_m_s: 0.79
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
