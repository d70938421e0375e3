# Issue 12 margins on MuJoCo: the cases of realism_model_scale.yaml (PyBullet) with engine: mujoco;
# oracle, the controller's LIPM mass x0.5, CoM height x1.2.
# Tables side by side with PyBullet and curves: scripts/realism_margins.py (docs/realism.md).
#   wholebody sweep scripts/campaigns/realism_model_scale_mujoco.yaml --out out/realism_model_scale_mujoco --workers 1
name: realism_model_scale_mujoco
base:
  robot: talos
  controller: robust
  engine: mujoco
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  model_error: [{"mass_scale": 0.5}, {"com_height_scale": 1.2}]
