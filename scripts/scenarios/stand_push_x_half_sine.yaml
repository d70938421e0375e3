# Talos standing, robust controller, 0.2 s half-sine push in +x at the CoM with l2 energy 0.9 gamma_x.
robot: talos
controller: robust
duration_s: 3.0
gait: {type: stand}
pushes:
  - {start_s: 1.0, axis: x, energy_gamma: 0.9, profile: half_sine, duration_s: 0.2}
