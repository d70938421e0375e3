# Issue 12 targets on three seeds and both engines: commanded vs measured ZMP during a 100 N, 0.1 s
# rectangle at the CoM along x and y, nominal profile with 3 ms of delay, i.e. the scenarios
# scripts/scenarios/realism/nominal_3ms_rectangle_{x,y}.yaml with seed 0, 1, 2 on PyBullet and MuJoCo.
#   wholebody sweep scripts/campaigns/realism_targets_rectangle_seeds.yaml --out out/realism_targets_rectangle_seeds --workers 1
name: realism_targets_rectangle_seeds
base: ../scenarios/realism/nominal_3ms_rectangle_x.yaml
grid:
  pushes: [[{start_s: 0.3, duration_s: 0.1, force_n: [100, 0, 0], profile: rectangle}], [{start_s: 0.3, duration_s: 0.1, force_n: [0, 100, 0], profile: rectangle}]]
  engine: [pybullet, mujoco]
  seed: [0, 1, 2]
