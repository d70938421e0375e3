# Survival map of Talos (full body, PyBullet) per controller: a 0.1 s rectangular push at the
# CoM in 8 directions, 50..400 N, standing. 7 x 8 x 8 = 448 cases of 2 s (several seconds each):
#   wholebody sweep scripts/campaigns/talos_directions.yaml --out out/talos_directions --workers 2
#   wholebody sweep scripts/campaigns/talos_directions.yaml --out out/talos_directions --scheduler tcp://HOST:8786
name: talos_directions
base:
  robot: talos
  controller: robust
  duration_s: 2.0
  gait: {type: stand}
  pushes:
    - {start_s: 0.3, duration_s: 0.1, profile: rectangle, force_n: [0.0, 0.0, 0.0]}
grid:
  controller: [robust, hinf1, hinf2, hinf3, hinf4, dcm, rigid]
  pushes.0.direction_deg: [0, 45, 90, 135, 180, 225, 270, 315]
  pushes.0.magnitude_n: [50, 100, 150, 200, 250, 300, 350, 400]
