# the book's circulation run (Figs 10.69-10.71): 25 000 ABS spheres fed by direct flow at 0.79 m/s,
# the discharge returned to the boot (elevsim fill --circulate), the buckets both filled from the
# feed chute and scooping the returned material from a boot shaped to their path
# Run: build/elevsim fill examples/circulation-25000-0.79.yaml --circulate     (docs/analyses.md)
elevsim: coupled-case-1
description: "circulation: 25 000 spheres by direct flow at 0.79 m/s, discharge back to the boot"
dem_case: circulation-25000-0.79.dem.yaml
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
  boot_clearance_m: 0.012      # the shaped boot of validation-scooping-boot-*.yaml [assumed]
summary:
  feed_height_m: 0.35
  G_scale: 0.01
