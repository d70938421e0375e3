# Survival map of Talos on PyBullet (issue 11), beside talos_worst_case_directions_mujoco.yaml: the worst-case push (16) along 16
# horizontal directions, standing, the rigid controller only (one file per controller keeps each sweep near 20 min on the shared CPU:
# PyBullet runs at ~0.4 x real time). energy_gamma in units of gamma(theta) = min(gamma_x/|cos|, gamma_y/|sin|); 4 levels bracketing
# the MuJoCo map's thresholds. 16 x 4 = 64 cases of 6 s:
#   nice -n 10 wholebody sweep scripts/campaigns/talos_worst_case_directions_pybullet_rigid.yaml --out out/talos_worst_case_directions_pybullet_rigid --workers 1
name: talos_worst_case_directions_pybullet_rigid
base:
  robot: talos
  controller: rigid
  engine: pybullet
  duration_s: 6.0
  gait: {type: stand}
  pushes:
    - {start_s: 0.3, direction_deg: 0.0, energy_gamma: 1.0, profile: worst_case}
grid:
  pushes.0.direction_deg: [0, 22.5, 45, 67.5, 90, 112.5, 135, 157.5, 180, 202.5, 225, 247.5, 270, 292.5, 315, 337.5]
  pushes.0.energy_gamma: [1.5, 2.5, 3.5, 5.0]
