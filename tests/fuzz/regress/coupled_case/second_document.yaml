# The short default coupled run (README): the validation elevator (models/data/
# validation-elevator.yaml) at 40 Hz (belt ~0.79 m/s, Table 8.1), fed with 0.3 kg/s of 6 mm ABS
# spheres through the feed chute (direct flow), 1.2 s: buckets fill at the chute and rise (the
# first filled bucket reaches the head at ~1.6 s: run the direct-flow cases for discharge).
# A few minutes on 2 cores.
#   build/elevsim run examples/validation-default.yaml
# Format: docs/coupled-run.md.
elevsim: coupled-case-1
description: short default coupled run, direct-flow feeding at 0.79 m/s
dem_case: validation-default.dem.yaml
machine: validation-elevator
drive:
  frequency_Hz: 40
  initial_speed_m_s: 0.79      # start at speed (no start-up transient)
coupling:
  exchange_every: 1
bucket:
  material: abs-printed        # the sheet's parametric bucket (machine file buckets.shape)
casing:
  walls_material: steel
  covers_material: plexiglas
summary:
  feed_height_m: 0.35
  G_scale: 0.01
---
elevsim: coupled-case-1
