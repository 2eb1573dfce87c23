# elevsim bucket catalogue: the bucket families elevator makers sell, as the parametric bucket
# of the machine file (docs/machine-format.md, "Buckets"; models/src/bucket_catalogue.c reads
# it). A machine names one with
#     buckets: {shape: {catalogue: din15234-deep, size: 160}}
# and any of width_m, projection_m, height_m, front_tilt_deg, wall_m given next to it overrides
# the catalogue's value. The water volume and V(h) come from the geometry (mdl/bucket_volume.h),
# never from this file.
#
# Sources. The families and their names are those of the German standards DIN 15231 (shallow),
# DIN 15233 (medium-deep) and DIN 15234 (deep, flat rear wall), all 1980-04, which the source
# book of the validation elevator cites (Gelnar & Zegzulka 2019, ch. 3, refs 3-7). The
# standards' own tables are not reproduced here: every dimension below is [assumed], built from
# one rule per family so that the shapes differ as the families do (a shallow bucket wide open,
# a deep one tall with a steep front):
#   nominal width W [mm] from the Renard R10 series (80 ... 630) that DIN sizes follow;
#   projection = a W, height along the belt = h x projection, front tilt fixed per family,
#   rounded to the millimetre; wall 2 mm up to W = 200, 3 mm up to 400, 4 mm above.
# For a real machine, take the maker's drawing of the bucket you buy and give its dimensions
# (or its STL) in the machine file: catalogue values are a starting point for a design study.
elevsim: buckets-1

families:
  din15231-shallow:
    standard: "DIN 15231 (1980-04), shallow buckets"
    rule: "projection 0.45 W, height 0.75 x projection, front tilt 35 deg [assumed]"
    front_tilt_deg: 35
    sizes:                # nominal width [mm]: dimensions [m] [assumed]
      80: {width_m: 0.080, projection_m: 0.036, height_m: 0.027, wall_m: 0.002}
      100: {width_m: 0.100, projection_m: 0.045, height_m: 0.034, wall_m: 0.002}
      125: {width_m: 0.125, projection_m: 0.056, height_m: 0.042, wall_m: 0.002}
      160: {width_m: 0.160, projection_m: 0.072, height_m: 0.054, wall_m: 0.002}
      200: {width_m: 0.200, projection_m: 0.090, height_m: 0.068, wall_m: 0.002}
      250: {width_m: 0.250, projection_m: 0.112, height_m: 0.084, wall_m: 0.003}
      315: {width_m: 0.315, projection_m: 0.142, height_m: 0.106, wall_m: 0.003}
      400: {width_m: 0.400, projection_m: 0.180, height_m: 0.135, wall_m: 0.003}
  din15233-medium:
    standard: "DIN 15233 (1980-04), medium-deep buckets"
    rule: "projection 0.55 W, height 1.00 x projection, front tilt 25 deg [assumed]"
    front_tilt_deg: 25
    sizes:                # nominal width [mm]: dimensions [m] [assumed]
      100: {width_m: 0.100, projection_m: 0.055, height_m: 0.055, wall_m: 0.002}
      125: {width_m: 0.125, projection_m: 0.069, height_m: 0.069, wall_m: 0.002}
      160: {width_m: 0.160, projection_m: 0.088, height_m: 0.088, wall_m: 0.002}
      200: {width_m: 0.200, projection_m: 0.110, height_m: 0.110, wall_m: 0.002}
      250: {width_m: 0.250, projection_m: 0.138, height_m: 0.138, wall_m: 0.003}
      315: {width_m: 0.315, projection_m: 0.173, height_m: 0.173, wall_m: 0.003}
      400: {width_m: 0.400, projection_m: 0.220, height_m: 0.220, wall_m: 0.003}
      500: {width_m: 0.500, projection_m: 0.275, height_m: 0.275, wall_m: 0.004}
  din15234-deep:
    standard: "DIN 15234 (1980-04), deep buckets with flat rear wall"
    rule: "projection 0.65 W, height 1.10 x projection, front tilt 15 deg [assumed]"
    front_tilt_deg: 15
    sizes:                # nominal width [mm]: dimensions [m] [assumed]
      125: {width_m: 0.125, projection_m: 0.081, height_m: 0.089, wall_m: 0.002}
      160: {width_m: 0.160, projection_m: 0.104, height_m: 0.114, wall_m: 0.002}
      200: {width_m: 0.200, projection_m: 0.130, height_m: 0.143, wall_m: 0.002}
      250: {width_m: 0.250, projection_m: 0.162, height_m: 0.178, wall_m: 0.003}
      315: {width_m: 0.315, projection_m: 0.205, height_m: 0.226, wall_m: 0.003}
      400: {width_m: 0.400, projection_m: 0.260, height_m: 0.286, wall_m: 0.003}
      500: {width_m: 0.500, projection_m: 0.325, height_m: 0.358, wall_m: 0.004}
      630: {width_m: 0.630, projection_m: 0.410, height_m: 0.451, wall_m: 0.004}
