# Survival map of Talos on MuJoCo (issue 11) under the worst-case push (16) along 16 horizontal directions, standing, robust vs rigid.
# energy_gamma is in units of the direction's certified gamma(theta) = min(gamma_x/|cos|, gamma_y/|sin|) (wholebody.disturbances.direction_gamma);
# the push lasts 3.1 s (0.3 .. 3.4 s, its peak at the end), 2.6 s after it (falls were still being detected at 4.59 s in 4.6 s runs). 2 x 16 x 9 = 288 cases of 6 s:
#   nice -n 10 wholebody sweep scripts/campaigns/talos_worst_case_directions_mujoco.yaml --out out/talos_worst_case_directions_mujoco --workers 1
name: talos_worst_case_directions_mujoco
base:
  robot: talos
  controller: robust
  engine: mujoco
  duration_s: 6.0
  gait: {type: stand}
  pushes:
    - {start_s: 0.3, direction_deg: 0.0, energy_gamma: 1.0, profile: worst_case}
grid:
  controller: [robust, rigid]
  pushes.0.direction_deg: [0, 22.5, 45, 67.5, 90, 112.5, 135, 157.5, 180, 202.5, 225, 247.5, 270, 292.5, 315, 337.5]
  pushes.0.energy_gamma: [1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0]
