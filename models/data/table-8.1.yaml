# Table 8.1 of Gelnar & Zegzulka (2019): the empty validation rig at its 17 converter
# frequencies, drum speed by laser tachometer and the belt speed it gives on the 0.125 m pitch
# radius; with each speed the discharge regime the book observed there on the high-speed camera
# (ch. 10: gravity up to 0.69 m/s, mixed at 0.79, centrifugal from 0.89 m/s). Read by
# models/src/table81.c (mdl/table81.h, docs/analyses.md); unknown keys are errors.
table: "8.1"
# the rows `elevsim sweep discharge --speeds 3` runs: one speed of each regime
check_speeds_m_s: [0.59, 0.79, 1.19]
rows:
  - {frequency_Hz: 20,  drum_speed_rpm: 29.9,  belt_speed_m_s: 0.39, regime: gravity}
  - {frequency_Hz: 25,  drum_speed_rpm: 37.6,  belt_speed_m_s: 0.49, regime: gravity}
  - {frequency_Hz: 30,  drum_speed_rpm: 45.3,  belt_speed_m_s: 0.59, regime: gravity}
  - {frequency_Hz: 35,  drum_speed_rpm: 53,    belt_speed_m_s: 0.69, regime: gravity}
  - {frequency_Hz: 40,  drum_speed_rpm: 60.7,  belt_speed_m_s: 0.79, regime: mixed}
  - {frequency_Hz: 45,  drum_speed_rpm: 68.4,  belt_speed_m_s: 0.89, regime: centrifugal}
  - {frequency_Hz: 50,  drum_speed_rpm: 76,    belt_speed_m_s: 0.99, regime: centrifugal}
  - {frequency_Hz: 55,  drum_speed_rpm: 83.7,  belt_speed_m_s: 1.09, regime: centrifugal}
  - {frequency_Hz: 60,  drum_speed_rpm: 91.3,  belt_speed_m_s: 1.19, regime: centrifugal}
  - {frequency_Hz: 65,  drum_speed_rpm: 98.7,  belt_speed_m_s: 1.29, regime: centrifugal}
  - {frequency_Hz: 70,  drum_speed_rpm: 106.1, belt_speed_m_s: 1.38, regime: centrifugal}
  - {frequency_Hz: 75,  drum_speed_rpm: 113.6, belt_speed_m_s: 1.48, regime: centrifugal}
  - {frequency_Hz: 80,  drum_speed_rpm: 121.1, belt_speed_m_s: 1.58, regime: centrifugal}
  - {frequency_Hz: 85,  drum_speed_rpm: 128.5, belt_speed_m_s: 1.68, regime: centrifugal}
  - {frequency_Hz: 90,  drum_speed_rpm: 136.1, belt_speed_m_s: 1.78, regime: centrifugal}
  - {frequency_Hz: 95,  drum_speed_rpm: 143.5, belt_speed_m_s: 1.87, regime: centrifugal}
  - {frequency_Hz: 100, drum_speed_rpm: 150.6, belt_speed_m_s: 1.97, regime: centrifugal}
