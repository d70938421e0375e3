# Talos standing, robust controller, 0.2 s half-sine lateral push at the CoM with l2 energy 0.9 gamma_y.
robot: talos
controller: robust
duration_s: 3.0
gait: {type: stand}
pushes:
  - {start_s: 1.0, axis: y, energy_gamma: 0.9, profile: half_sine, duration_s: 0.2}
