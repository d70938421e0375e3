# Talos standing, robust controller, 0.1 s rectangular push of 60 N backward (-x) at the CoM.
robot: talos
controller: robust
duration_s: 3.0
gait: {type: stand}
pushes:
  - {start_s: 1.0, duration_s: 0.1, force_n: [-60.0, 0.0, 0.0], profile: rectangle}
