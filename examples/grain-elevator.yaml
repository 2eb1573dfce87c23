# The grain elevator's short coupled run with its casing (all derived from the machine file
# examples/grain-elevator.machine.yaml: outer walls 63 mm outside the buckets, the feed chute's
# outlet 3 mm outside the up-leg buckets two bucket heights above the boot sweep, ...): wheat
# fed at 24 t/h at 2.5 m/s. 1 s: the fed buckets fill and rise past the filling factor's
# reference height (feed + 2.4 r); a start, not a steady state. Format: docs/coupled-run.md.
#   build/elevsim run examples/grain-elevator.yaml
elevsim: coupled-case-1
description: grain elevator, 12 m, wheat at 24 t/h, 2.5 m/s
dem_case: grain-elevator.dem.yaml
machine: grain-elevator.machine.yaml
drive:
  frequency_Hz: 50
  initial_speed_m_s: 2.5
coupling:
  exchange_every: 1
bucket:
  material: polyethylene
casing:
  walls_material: steel
  covers_material: glass
duty:
  mass_rate_t_h: 24            # sets the DEM feed (6.67 kg/s); full buckets carry 33.6 t/h
summary:
  material: wheat              # bulk density 770 kg/m3 (models/data/bulk-materials.yaml)
  G_scale: 0.01
