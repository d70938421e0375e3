# Talos standing, robust controller, worst-case push (16) in y at 2.5 gamma_y, above the bound: the ZMP should reach the support edge.
robot: talos
controller: robust
duration_s: 4.5
gait: {type: stand}
pushes:
  - {start_s: 0.5, axis: y, energy_gamma: 2.5, profile: worst_case}   # lasts 3.1 s: ends (and peaks) at 3.6 s
