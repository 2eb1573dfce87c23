# Measured lab values of the book's 6 mm ABS calibration spheres against three wall materials,
# for `elevsim calibrate-material` (format: docs/material-calibration.md).
#
#   build/elevsim calibrate-material -o fitted-abs.yaml examples/material/lab-abs-walls.yaml
#
# The readings are constructed from Gelnar & Zegzulka (2019) Table 6.2 -- the book publishes the
# resulting e, mu_s, mu_r, not its readings: three drops from 0.3 m with bounce heights
# e^2 H (+-1.5 %), three sliding angles atan(mu_s) (+-0.3 deg), three rolling angles
# atan(mu_r) (+-5 %). The fit returns the DEM parameters that make the virtual tests give these
# readings at the DEM step of the runs (dt_fraction), with standard deviations. Runs in about
# 3 min of CPU (docs/material-calibration.md gives the figures).
elevsim: lab-values-1
particle: abs-particles          # elastic constants and density from the materials file
radius_m: 0.003
dt_fraction: 0.25                # the step of the DEM runs the fitted values are for
fit: [restitution, static_friction, rolling_friction]
walls:
  - material: steel
    drop:    {drop_height_m: 0.3, bounce_heights_m: [0.1707, 0.1733, 0.1759], uncertainty_m: 0.002}
    sliding: {angles_deg: [23.45, 23.75, 24.05], uncertainty_deg: 0.5}
    rolling: {angles_deg: [0.708, 0.745, 0.782], uncertainty_deg: 0.05}
  - material: glass
    drop:    {drop_height_m: 0.3, bounce_heights_m: [0.2288, 0.2323, 0.2358], uncertainty_m: 0.002}
    sliding: {angles_deg: [26.27, 26.57, 26.87], uncertainty_deg: 0.5}
    rolling: {angles_deg: [0.272, 0.286, 0.301], uncertainty_deg: 0.05}
  - material: plexiglas
    drop:    {drop_height_m: 0.3, bounce_heights_m: [0.1844, 0.1872, 0.1900], uncertainty_m: 0.002}
    sliding: {angles_deg: [28.07, 28.37, 28.67], uncertainty_deg: 0.5}
    rolling: {angles_deg: [0.218, 0.229, 0.241], uncertainty_deg: 0.05}
---
elevsim: lab-values-1
