# wear of the buckets scooping a 3000-sphere boot at 1.97 m/s (the book's paint test, ch. 12:
# the front edge and the front inner surface wear most). Spheres of 4.5 mm radius so that the
# bed is as deep as the 10 000 x 3 mm boot of validation-scooping-1.58 (same volume).
# Run: build/elevsim run examples/wear-scooping-1.97.yaml --settle-s 0.3   (docs/analyses.md, Wear)
elevsim: coupled-case-1
description: "bucket wear map, scooping a 3000-sphere boot at 1.97 m/s (book ch. 12 paint test)"
dem_case: wear-scooping-1.97.dem.yaml
machine: validation-elevator
drive:
  frequency_Hz: 100             # 1.97 m/s (Table 8.1 scaled linearly from 80 Hz at 1.58 m/s)
  initial_speed_m_s: 1.97
# The belt as a DEM surface, on the legs and under each bucket's plate (the rig's machine file
# leaves it out for its validated runs). Without the belt under the plate, the wedge between a
# bucket's flat back and the boot drum on the wrap traps spheres: pinched to 0.3 R and more,
# they rattle there and their contacts' dissipation is ten times what the energy balance
# allows (docs/analyses.md, Wear).
belt_legs_in_dem: true
coupling:
  exchange_every: 1
bucket:
  material: abs-printed
casing:
  walls_material: steel
  covers_material: plexiglas
wear:                           # Archard energy form, dem/wear.h; constants [assumed]:
  k_w: 1.0e-3                   # the region shares do not depend on them
  hardness_Pa: 1.5e8            # ABS, ~15 HV
  parts: [buckets, casing]
summary:
  feed_height_m: 0.35
  G_scale: 0.01
