# Materials fitted by elevsim calibrate-material from examples/material/lab-abs-walls.yaml
# (virtual lab tests at dt_fraction 0.25, sphere radius 0.003 m;
#  docs/material-calibration.md). Load with `materials_file:` in a DEM case.
elevsim: materials-1

materials:
  abs-particles:
    poisson: 0.35
    shear_modulus_Pa: 8.89e+08
    density_kg_m3: 1780
    density_certain: true
  steel:
    poisson: 0.3
    shear_modulus_Pa: 8.08e+10
    density_kg_m3: 7850
    density_certain: true
  glass:
    poisson: 0.19
    shear_modulus_Pa: 2.86e+10
    density_kg_m3: 1780
    density_certain: false
  plexiglas:
    poisson: 0.38
    shear_modulus_Pa: 8.26e+08
    density_kg_m3: 1180
    density_certain: true

interactions:
  - materials: [abs-particles, steel]
    restitution: 0.753051    # fitted: sd 0.00404, from bounce_height_m = 0.1733 +- 0.00189 (virtual 0.1733)
    static_friction: 0.439968    # fitted: sd 0.00701, from sliding_angle_deg = 23.75 +- 0.337 (virtual 23.75)
    rolling_friction: 0.0129491    # fitted: sd 0.000624, from rolling_angle_deg = 0.745 +- 0.0359 (virtual 0.745)
    rolling_model: cdt
    damping: exact
  - materials: [abs-particles, glass]
    restitution: 0.873963    # fitted: sd 0.0046, from bounce_height_m = 0.2323 +- 0.00233 (virtual 0.2323)
    static_friction: 0.500059    # fitted: sd 0.00735, from sliding_angle_deg = 26.57 +- 0.337 (virtual 26.57)
    rolling_friction: 0.00494965    # fitted: sd 0.00052, from rolling_angle_deg = 0.286333 +- 0.0301 (virtual 0.286333)
    rolling_model: cdt
    damping: exact
  - materials: [abs-particles, plexiglas]
    restitution: 0.785901    # fitted: sd 0.00428, from bounce_height_m = 0.1872 +- 0.00199 (virtual 0.1872)
    static_friction: 0.539969    # fitted: sd 0.00759, from sliding_angle_deg = 28.37 +- 0.337 (virtual 28.37)
    rolling_friction: 0.00395368    # fitted: sd 0.000517, from rolling_angle_deg = 0.229333 +- 0.0296 (virtual 0.229338)
    rolling_model: cdt
    damping: exact
  - materials: [abs-particles, abs-particles]
    restitution: 0.49    # from the input materials file
    static_friction: 0.4    # from the input materials file
    rolling_friction: 0.021    # from the input materials file
    rolling_model: cdt
    damping: exact
