# single-bucket discharge, 150 g (regime vs Table 8.1 speeds, start angle vs eq 4.8)
# Run: build/elevsim run examples/validation-discharge.yaml     (docs/coupled-run.md)
# Discharge analysis over the 17 speeds of Table 8.1 (start/end angle, regimes, pole method,
# eq 4.8, chute vs return-shaft mass, speed fields, gravity presets; docs/analyses.md):
#      build/elevsim sweep discharge [--speeds 3] [--field] [--gravity all]
elevsim: coupled-case-1
description: "single-bucket discharge, 150 g (regime vs Table 8.1 speeds, start angle vs eq 4.8)"
dem_case: validation-discharge.dem.yaml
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
