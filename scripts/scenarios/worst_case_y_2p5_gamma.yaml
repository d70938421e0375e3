# Talos standing, robust controller, worst-case push (16) in y at 2.5 gamma_y, above the bound: the ZMP should reach the support edge.
robot: talos
controller: robust
duration_s: 4.0
gait: {type: stand}
pushes:
  - {start_s: 1.0, axis: y, energy_gamma: 2.5, profile: worst_case}
