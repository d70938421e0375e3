# Talos standing, robust controller, 0.1 s rectangular lateral push of 80 N (+y) at the CoM.
robot: talos
controller: robust
duration_s: 3.0
gait: {type: stand}
pushes:
  - {start_s: 1.0, duration_s: 0.1, force_n: [0.0, 80.0, 0.0], profile: rectangle}
