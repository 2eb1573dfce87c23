# A coupled "rig" for closing the loop on a coupled recording (examples/calibrate/README.md,
# docs/calibrate.md "Coupled recordings"): the short default coupled run (the validation
# elevator at 40 Hz, 0.79 m/s, fed with 0.3 kg/s of 6 mm ABS spheres through the feed chute,
# 1.2 s; examples/validation-default.yaml) used by
#   elevsim synth --coupled examples/calibrate/coupled-direct-flow.yaml -o rec.csv --effect ...
# About a minute on a loaded 2-core machine. Format: docs/coupled-run.md.
elevsim: coupled-case-1
description: coupled rig for elevsim synth --coupled (direct-flow feeding at 0.79 m/s)
dem_case: ../validation-default.dem.yaml
machine: validation-elevator
drive:
  frequency_Hz: 40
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
