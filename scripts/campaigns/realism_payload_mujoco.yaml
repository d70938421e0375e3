# Issue 12 margins on MuJoCo: the cases of realism_payload.yaml (PyBullet) with engine: mujoco;
# oracle, 5 and 10 kg 10 cm above torso_2_link, a spec body welded to the torso.
# Tables side by side with PyBullet and curves: scripts/realism_margins.py (docs/realism.md).
#   wholebody sweep scripts/campaigns/realism_payload_mujoco.yaml --out out/realism_payload_mujoco --workers 1
name: realism_payload_mujoco
base:
  robot: talos
  controller: robust
  engine: mujoco
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  payload: [{"mass_kg": 5.0, "offset_m": [0.0, 0.0, 0.1]}, {"mass_kg": 10.0, "offset_m": [0.0, 0.0, 0.1]}]
