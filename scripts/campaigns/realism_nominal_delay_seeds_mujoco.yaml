# Issue 12 margins on MuJoCo: the cases of realism_nominal_delay_seeds.yaml (PyBullet) with engine: mujoco;
# nominal profile, 3, 5, 10 ms, seeds 0, 1, 2. Tables side by side with PyBullet: scripts/realism_margins.py.
#   wholebody sweep scripts/campaigns/realism_nominal_delay_seeds_mujoco.yaml --out out/realism_nominal_delay_seeds_mujoco --workers 1
name: realism_nominal_delay_seeds_mujoco
base:
  robot: talos
  controller: robust
  engine: mujoco
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
  sensing: {"estimator": "estimated", "noise": "nominal"}
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  sensing.delay_ms: [3, 5, 10]
  seed: [0, 1, 2]
