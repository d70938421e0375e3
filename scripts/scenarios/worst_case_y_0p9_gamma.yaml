# Talos standing, robust controller, worst-case push (16) in y at 0.9 gamma_y: the bound says peak ZMP error <= sigma_y.
robot: talos
controller: robust
duration_s: 4.5
gait: {type: stand}
pushes:
  - {start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}   # lasts 3.1 s: ends (and peaks) at 3.6 s
