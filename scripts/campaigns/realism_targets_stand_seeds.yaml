# Issue 12 target on three seeds and both engines: standing unpushed 5 s with 10 ms of delay under the
# nominal profile, i.e. scripts/scenarios/realism/nominal_10ms_stand.yaml with seed 0, 1, 2 on PyBullet and MuJoCo.
#   wholebody sweep scripts/campaigns/realism_targets_stand_seeds.yaml --out out/realism_targets_stand_seeds --workers 1
name: realism_targets_stand_seeds
base: ../scenarios/realism/nominal_10ms_stand.yaml
grid:
  engine: [pybullet, mujoco]
  seed: [0, 1, 2]
