# validation-elevator: the project's reference machine, value for value from
# the machine sheet (marks: [book] or [assumed]). SI units; the unit is in
# each key. Read by models/src/machine.c (docs/machine-format.md); unknown keys are errors.
machine: validation-elevator
gravity_m_s2: 9.81
drums:
  radius_m: 0.125              # pitch radius of both drums, to the belt centre line [book]
  head_height_m: 1.60          # head drum axis above the boot drum axis [assumed]
  head_inertia_kg_m2: 0.020    # [assumed]
  boot_inertia_kg_m2: 0.020    # [assumed]
belt:
  material: PVC
  width_m: 0.12
  thickness_m: 0.004
  mass_kg_m: 0.60              # [assumed]
  EA_N: 1.0e5                  # axial stiffness [assumed]
  retardation_s: 0.002         # Kelvin-Voigt c/EA [assumed]
  length_m: 3.9854             # closed loop on the pitch line, 2*1.60 + 2*pi*0.125 [derived]
  drum_friction: 0.30          # PVC on aluminium, unlagged [assumed]
  wrap_deg: 180
buckets:
  count: 18                    # [book]
  mass_kg: 0.080               # 3D-printed ABS [assumed]
  shape:                       # read by the DEM geometry, not by the drive train [assumed]
    width_m: 0.100
    projection_m: 0.070
    height_m: 0.070
    front_tilt_deg: 15
    wall_m: 0.002
takeup:
  type: gravity                # gravity | spring
  force_N: 200                 # total, on the boot drum axle, downward [assumed]
  carriage_mass_kg: 5.0        # [assumed]
  travel_min_m: -0.05          # about nominal, positive down [assumed]
  travel_max_m: 0.05
motor:
  poles: 4                     # [book]
  rated_power_W: 180           # [book]
  rated_speed_rpm: 1350        # [book]
  rated_voltage_V: 400         # Y connection [book]
  rated_frequency_Hz: 50       # [book]
  Rs_ohm: 60                   # per phase at 50 Hz [assumed]
  Rr_ohm: 50
  Xls_ohm: 40
  Xlr_ohm: 40
  Xm_ohm: 400
  Rfe_ohm: 4000                # constant; parallel to X_m (docs/drive.md)
  inertia_kg_m2: 4.0e-4        # rotor + motor side [assumed]
gearbox:
  ratio: 0x10 # 20                    # [book]
  efficiency: 0.75             # constant, declared model [assumed]
vfd:
  f_min_Hz: 20                 # [assumed]
  f_max_Hz: 100
  V_rated_V: 400               # V/f linear to 400 V at 50 Hz, constant above
  f_rated_Hz: 50
  boost_V: 0
