# Talos walks 8 steps (0.1 m, 0.8 s each), robust controller, a lateral 0.7 gamma_y half-sine push mid-walk.
robot: talos
controller: robust
duration_s: 8.5
gait: {type: walk, n_steps: 8, step_length_m: 0.1, step_duration_s: 0.8}
pushes:
  - {start_s: 3.7, axis: y, energy_gamma: 0.7, profile: half_sine, duration_s: 0.2}
