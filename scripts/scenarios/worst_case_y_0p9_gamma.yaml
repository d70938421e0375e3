# Talos standing, robust controller, worst-case push (16) in y at 0.9 gamma_y: the bound says peak ZMP error <= sigma_y.
robot: talos
controller: robust
duration_s: 4.0
gait: {type: stand}
pushes:
  - {start_s: 1.0, axis: y, energy_gamma: 0.9, profile: worst_case}
