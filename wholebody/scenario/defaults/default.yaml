# The main job (`wholebody run` with no argument): Talos standing, robust controller, a lateral worst-case push at 0.9 gamma_y.
robot: talos
controller: robust
duration_s: 4.5
gait: {type: stand}
pushes:
  - {start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}   # lasts 3.1 s: ends (and peaks) at 3.6 s
