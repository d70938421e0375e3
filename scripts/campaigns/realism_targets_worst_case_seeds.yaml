# Issue 12 targets on three seeds and both engines: the 0.9 gamma worst cases on x and y under the
# nominal profile (estimated state, nominal noise) with 3 ms of delay, i.e. the scenarios
# scripts/scenarios/realism/nominal_3ms_worst_case_{x,y}.yaml with seed 0, 1, 2 (other noise draws,
# other sensor biases) on PyBullet and MuJoCo. Tables: scripts/realism_margins.py (docs/realism.md).
#   wholebody sweep scripts/campaigns/realism_targets_worst_case_seeds.yaml --out out/realism_targets_worst_case_seeds --workers 1
name: realism_targets_worst_case_seeds
base: ../scenarios/realism/nominal_3ms_worst_case_x.yaml
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}]]
  engine: [pybullet, mujoco]
  seed: [0, 1, 2]
