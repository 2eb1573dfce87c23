# scooping a 10 000-sphere boot at 0.39 m/s (book ch. 11: extra input ~6 W at 0.39, ~143 W at 1.58 m/s)
# a boot shaped to the buckets' path (half-cylinder trough 12 mm under the sweep, [assumed])
# Run: build/elevsim run examples/validation-scooping-boot-0.39.yaml     (docs/coupled-run.md)
elevsim: coupled-case-1
description: "scooping a 10 000-sphere boot at 0.39 m/s (book ch. 11: extra input ~6 W at 0.39, ~143 W at 1.58 m/s)"
dem_case: validation-scooping-boot.dem.yaml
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
  boot_clearance_m: 0.012      # trough radius 0.209 + 0.012 = 0.221 m about the boot axis (2 sphere diameters)
summary:
  feed_height_m: 0.35
  G_scale: 0.01
