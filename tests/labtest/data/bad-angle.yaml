# A lab-values file with a sliding angle out of range (line 9): refused naming file, line, key.
elevsim: lab-values-1
particle: abs-particles
radius_m: 0.003
walls:
  - material: steel
    drop: {drop_height_m: 0.3, bounce_heights_m: [0.17], uncertainty_m: 0.002}
    sliding:
      angles_deg: [95]
      uncertainty_deg: 0.5
