# Talos standing, robust controller, a 0.1 s rectangle of 500 N at the CoM in +x (past the LIPM ankle ceiling of 373 N, and past what the rigid posture survives): the capture step.
robot: talos
controller: robust
duration_s: 3.0
gait: {type: stand}
pushes:
  - {start_s: 0.5, duration_s: 0.1, force_n: [500.0, 0.0, 0.0], profile: rectangle}
