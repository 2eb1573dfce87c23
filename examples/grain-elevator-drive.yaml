# The grain elevator (examples/grain-elevator.machine.yaml) at 50 Hz with the analytic load of
# wheat given as a capacity: 24 t/h (the filling factor follows from the 2 L buckets every
# 0.431 m at the run's speed; 50 t/h is refused: full buckets carry 33.6 t/h at 2.5 m/s).
#   elevsim drive examples/grain-elevator-drive.yaml
#   elevsim sweep --case examples/grain-elevator-drive.yaml --out out/grain-sweep
machine: grain-elevator.machine.yaml
run:
  duration_s: 12               # one belt loop is 10.4 s
  output_interval_s: 0.02
  initial_speed_m_s: 2.5
schedule:
  - [0, 50]
load:
  mass_rate_t_h: 24
  material: wheat              # bulk density from models/data/bulk-materials.yaml
  drop_height_m: 0.3           # [assumed] fall from the feed chute into the bucket
  chute_angle_deg: 45
  direct_flow: true
output:
  dir: out
