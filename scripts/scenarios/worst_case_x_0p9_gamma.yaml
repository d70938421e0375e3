# Talos standing, robust controller, worst-case push (16) in x at 0.9 gamma_x: the bound says peak ZMP error <= sigma_x.
robot: talos
controller: robust
duration_s: 4.5
gait: {type: stand}
pushes:
  - {start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}   # lasts 3.1 s: ends (and peaks) at 3.6 s
