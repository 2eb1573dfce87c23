# the book's scooping rig in a steady state (ch. 11): the shaped boot scooped at 0.39 m/s while the
# discharged material returns into the down shaft above the boot (elevsim fill --circulate); the belt
# as a DEM surface (on the legs, under each bucket's plate, and what falls inside the loop taken out)
# Run: build/elevsim fill examples/scooping-circulated-0.39.yaml --circulate --duration-s 24 --measure-from 12
elevsim: coupled-case-1
description: "circulated scooping boot at 0.39 m/s (book ch. 11: extra input ~6 W at 0.39, ~143 W at 1.58 m/s)"
dem_case: scooping-circulated.dem.yaml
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
summary:
  feed_height_m: 0.35
  G_scale: 0.01
