# Survival map of every controller on the paper's LIPM (robot: paper, milliseconds per case):
# a 0.1 s rectangular push at the CoM in 12 directions, magnitude 10..300 N.
#   wholebody sweep scripts/campaigns/paper_directions.yaml --out out/paper_directions
name: paper_directions
base:
  robot: paper
  controller: robust
  duration_s: 4.0
  gait: {type: stand}
  pushes:
    - {start_s: 1.0, duration_s: 0.1, profile: rectangle, force_n: [0.0, 0.0, 0.0]}
grid:
  controller: [robust, hinf1, hinf2, hinf3, hinf4, dcm, rigid]
  pushes.0.direction_deg: [0, 30, 60, 90, 120, 150, 180, 210, 240, 270, 300, 330]
  pushes.0.magnitude_n: [10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 120, 140, 160, 180, 200, 250, 300]
