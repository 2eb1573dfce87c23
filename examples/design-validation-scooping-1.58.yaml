# The design answer for the validation elevator at 1.58 m/s (80 Hz) scooping a circulated boot at
# the coupled run's steady duty (examples/scooping-circulated-1.58.yaml, elevsim fill --circulate,
# window 3-7 s: k_phi 0.39 of the 0.371 L interior, 28 passes). The digging map is that run's
# (elevsim design --fit-digging scirc_1.58_fill_summary.json): 1.99 N over the 1.30 m zone, which
# includes lifting the content to the zone's exit, so the lift starts there (feed_height_m 0.65).
#   elevsim design examples/design-validation-scooping-1.58.yaml -o out/val158
machine: validation-elevator
run:
  duration_s: 6
  initial_speed_m_s: 1.58
schedule:
  - [0, 80]
load:
  filling_factor: 0.389636
  bucket_volume_m3: 3.70915575e-4
  bulk_density_kg_m3: 1068
  feed_height_m: 0.65
  drop_height_m: 0.01
  direct_flow: false
design:
  uncertainty_rel: 0
  takeup_min_N: 100
  takeup_max_N: 300
  takeup_step_N: 100
  digging:                      # 28 passes at 1 speed; standard errors F0 0.0412 N, c 0 N s2/m2
    F0_N: 1.99192
    c_N_s2_m2: 0
    path_m: 1.29906
    speed_range_m_s: [1.539, 1.539]
    source: "elevsim fill: 1 run"
