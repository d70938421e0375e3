# Issue 12 margins on MuJoCo: sensing delay under the nominal profile (estimated state, nominal noise),
# 3-20 ms (5 ms added later); the cases of realism_nominal_delay.yaml (PyBullet) with engine: mujoco.
#   wholebody sweep scripts/campaigns/realism_nominal_delay_mujoco.yaml --out out/realism_nominal_delay_mujoco --workers 1
name: realism_nominal_delay_mujoco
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
  sensing.delay_ms: [3, 5, 10, 20]
