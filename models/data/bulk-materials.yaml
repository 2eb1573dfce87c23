# elevsim bulk materials: what a bucket elevator carries, as the duty and the summaries need it
# (bulk density for capacity and filling factor, particle density for a DEM model of it, angle
# of repose and wall friction for chutes). Read by models/src/duty.c (docs/case-format.md, "Bulk
# materials"); a case names one with `material: NAME` or gives the values itself.
#
# Sources (each value says which; a value picked inside a published range is marked [assumed]):
#   [CEMA]     CEMA Standard No. 550-2003, "Classification and Definitions of Bulk Materials",
#              and the material characteristics table of CEMA, "Belt Conveyors for Bulk
#              Materials", 6th ed. (2005), Table 3-3: loose bulk density ranges (lb/ft3, here
#              converted at 16.018 kg/m3 per lb/ft3) and angles of repose.
#   [Mohsenin] N. N. Mohsenin, "Physical Properties of Plant and Animal Materials", 2nd ed.,
#              Gordon and Breach 1986: kernel (particle) densities of grains.
#   [book]     the source book of the validation elevator, Table 6.1 (ABS particle density
#              1780 kg/m3, measured 0.15 kg in 0.084 L).
#   [mineral]  handbook densities of the mineral (quartz 2650 kg/m3; Portland clinker ~3150).
# The ranges are wide because moisture, grading and compaction move them; use a measured value
# of your own material where you have one.
elevsim: bulk-materials-1

materials:
  wheat:
    bulk_density_kg_m3: 770       # CEMA 45-48 lb/ft3 = 721-769; 770 [assumed], dry, loose
    particle_density_kg_m3: 1400  # Mohsenin 1290-1430 [assumed inside the range]
    repose_angle_deg: 28          # CEMA
    wall_friction_steel: 0.35     # [assumed] (grain on smooth steel 0.3-0.4)
    abrasive: false
  maize:
    bulk_density_kg_m3: 720       # CEMA shelled corn 45 lb/ft3 = 721
    particle_density_kg_m3: 1300  # Mohsenin 1190-1390 [assumed inside the range]
    repose_angle_deg: 21          # CEMA shelled corn
    wall_friction_steel: 0.30     # [assumed]
    abrasive: false
  cement-clinker:
    bulk_density_kg_m3: 1360      # CEMA 75-95 lb/ft3 = 1200-1520; 1360 [assumed], mid-range
    particle_density_kg_m3: 3150  # mineral
    repose_angle_deg: 35          # CEMA 30-40 [assumed mid-range]
    wall_friction_steel: 0.50     # [assumed]
    abrasive: true
  sand:
    bulk_density_kg_m3: 1600      # CEMA dry sand 90-110 lb/ft3 = 1440-1760; 1600 [assumed]
    particle_density_kg_m3: 2650  # mineral (quartz)
    repose_angle_deg: 34          # CEMA dry sand 30-35 [assumed]
    wall_friction_steel: 0.45     # [assumed]
    abrasive: true
  abs-particles:                  # the book's 6 mm ABS calibration spheres
    bulk_density_kg_m3: 1068      # 0.60 x 1780: random loose packing of spheres [assumed]
    particle_density_kg_m3: 1780  # book
    repose_angle_deg: 24          # [assumed]: about the friction angle on steel, atan 0.44
    wall_friction_steel: 0.44     # book, Table 6.2
    abrasive: false
