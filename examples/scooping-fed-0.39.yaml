# the book's scooping rig as it was (ch. 11): the shaped boot FED FROM ABOVE at 0.54 t/h, scooped at 0.39 m/s
# until the bed and the lifted mass per bucket are steady; the belt as a DEM surface (on the legs
# and under each bucket's plate: without it spheres pinched in the plate-drum wedge create energy)
# Run: build/elevsim run examples/scooping-fed-0.39.yaml --duration-s 6     (docs/validation.md)
elevsim: coupled-case-1
description: "fed scooping boot at 0.39 m/s (book ch. 11: extra input ~6 W at 0.39, ~143 W at 1.58 m/s)"
dem_case: scooping-fed.dem.yaml
machine: validation-elevator
belt_legs_in_dem: true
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
  boot_clearance_m: 0.012      # the shaped boot of validation-scooping-boot-*.yaml [assumed]
duty:
  mass_rate_t_h: 0.54            # the feed into the boot (0.15 kg/s) [assumed: about what the buckets lift]
summary:
  feed_height_m: 0.35
  G_scale: 0.01
