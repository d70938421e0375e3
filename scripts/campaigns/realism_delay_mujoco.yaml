# Issue 12 margins on MuJoCo: sensing delay alone (oracle state, no noise), 0-20 ms (1 ms added in issue 12 follow-up); the same
# cases as realism_delay.yaml (PyBullet) with engine: mujoco (the delay schedule's lead = servo_time_constant_s).
#   wholebody sweep scripts/campaigns/realism_delay_mujoco.yaml --out out/realism_delay_mujoco --workers 1
name: realism_delay_mujoco
base:
  robot: talos
  controller: robust
  engine: mujoco
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  sensing.delay_ms: [0, 1, 3, 5, 10, 20]
