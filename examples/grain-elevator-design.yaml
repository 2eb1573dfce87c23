# The design answer for the grain elevator (examples/grain-elevator.machine.yaml): 24 t/h of wheat
# at 50 Hz (2.5 m/s). A drive case (its machine, schedule and load) with a `design:` section.
#   elevsim design examples/grain-elevator-design.yaml -o out/grain
# Open out/grain_design.html in a browser. docs/design.md says what every key means.
machine: grain-elevator.machine.yaml
run:
  duration_s: 12
  initial_speed_m_s: 2.5
schedule:
  - [0, 50]
load:
  mass_rate_t_h: 24            # [given]
  material: wheat              # bulk density from models/data/bulk-materials.yaml
  drop_height_m: 0.3           # [assumed] fall from the feed chute into the bucket
  chute_angle_deg: 45
  direct_flow: true
design:
  power_margin: 0.15           # installed >= 1.15 x the motor's shaft power
  belt_safety_factor_min: 10   # textile belt, bucket elevator [assumed]
  deflection_limit_m: 0.025    # [assumed] half the 50 mm clearance from the bucket lips to the casing
  ramp_s: 5                    # the converter's acceleration ramp
  takeup_min_N: 800
  takeup_max_N: 6000
  takeup_step_N: 400
  uncertainty_rel: 0.2         # every [assumed] input of the machine file +/- 20 % ...
  uncertainty:
    belt_drum_friction: 0.3    # ... friction +/- 30 % (wet grain dust on the lagging)
