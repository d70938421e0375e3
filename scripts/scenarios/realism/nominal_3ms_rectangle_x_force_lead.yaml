# Issue 12 target with the push-force lead given explicitly (docs/realism.md "The 3 ms rectangle"): commanded
# vs measured ZMP during a 100 N, 0.1 s x rectangle at the CoM (<= 3 mm RMS), nominal profile, 3 ms of delay.
# PyBullet: 2.93 mm, the same as nominal_3ms_rectangle_x.yaml (the lead is PyBullet's default standing push
# setting at 3 ms since "The 3 ms rectangle by default"; with push_schedule: false and no lead: 3.90 mm).
robot: talos
controller: robust
duration_s: 1.5
gait: {type: stand}
pushes:
  - {start_s: 0.3, duration_s: 0.1, force_n: [100, 0, 0], profile: rectangle}
sensing: {estimator: estimated, noise: nominal, delay_ms: 3}
controller_options: {force_lead_x_s2: 3.0e-5}
