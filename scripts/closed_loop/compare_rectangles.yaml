# Controller comparison under short pushes: 0.1 s rectangles of 150 N at the CoM, +x at 0.3 s then +y at 1.5 s.
# wholebody compare scripts/closed_loop/compare_rectangles.yaml --controllers robust,hinf1,hinf2,hinf3,hinf4,dcm,rigid
robot: talos
controller: robust
duration_s: 3.0
gait: {type: stand}
pushes:
  - {start_s: 0.3, duration_s: 0.1, force_n: [150.0, 0.0, 0.0], profile: rectangle}
  - {start_s: 1.5, duration_s: 0.1, force_n: [0.0, 150.0, 0.0], profile: rectangle}
