# Issue 12 margins on MuJoCo: the cases of realism_com_offset.yaml (PyBullet) with engine: mujoco;
# oracle, CoM model bias +-3 cm on both axes.
# Tables side by side with PyBullet and curves: scripts/realism_margins.py (docs/realism.md).
#   wholebody sweep scripts/campaigns/realism_com_offset_mujoco.yaml --out out/realism_com_offset_mujoco --workers 1
name: realism_com_offset_mujoco
base:
  robot: talos
  controller: robust
  engine: mujoco
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  model_error.com_offset_m: [[-0.03, -0.03], [-0.005, -0.005], [0.002, 0.002], [0.005, 0.005], [0.01, 0.01], [0.03, 0.03]]
