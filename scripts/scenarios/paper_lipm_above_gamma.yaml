# Paper robot on its LIPM, robust controller, worst-case pushes (16) at 2.0 gamma on x and y: the paper's Fig. 3 case (ii), the ZMP leaves the support.
robot: paper
controller: robust
duration_s: 4.0
gait: {type: stand}
pushes:
  - {start_s: 0.5, axis: x, energy_gamma: 2.0, profile: worst_case}
  - {start_s: 0.5, axis: y, energy_gamma: 2.0, profile: worst_case}
