# Issue 12: walking under realistic sensing. The 8-step walk of scripts/scenarios/walk_8_steps_lateral_push.yaml
# (0.1 m, 0.8 s steps, robust, the lateral 0.7 gamma_y half-sine mid-walk) under the nominal profile (estimated state, nominal noise) with 3 ms of sensing delay.
#   wholebody run scripts/scenarios/realism/nominal_3ms_walk_8_steps_lateral_push.yaml
robot: talos
controller: robust
duration_s: 8.5
gait: {type: walk, n_steps: 8, step_length_m: 0.1, step_duration_s: 0.8}
pushes:
  - {start_s: 3.7, axis: y, energy_gamma: 0.7, profile: half_sine, duration_s: 0.2}
sensing: {estimator: estimated, noise: nominal, delay_ms: 3}
