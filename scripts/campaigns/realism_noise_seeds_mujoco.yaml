# Issue 12 margins on MuJoCo: the cases of realism_noise_seeds.yaml (PyBullet) with engine: mujoco;
# estimated state, 0-4 x nominal noise (0: the estimator without noise), no delay, seeds 0, 1, 2; seed 0 is the noise knob.
# Tables side by side with PyBullet and curves: scripts/realism_margins.py (docs/realism.md).
#   wholebody sweep scripts/campaigns/realism_noise_seeds_mujoco.yaml --out out/realism_noise_seeds_mujoco --workers 1
name: realism_noise_seeds_mujoco
base:
  robot: talos
  controller: robust
  engine: mujoco
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
  sensing: {"estimator": "estimated", "noise": {"scale": 1.0}}
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  sensing.noise.scale: [0.0, 1.0, 2.0, 4.0]
  seed: [0, 1, 2]
