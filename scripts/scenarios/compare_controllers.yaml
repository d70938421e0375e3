# Controller comparison (paper Tables II/III on the full body): `wholebody compare scripts/scenarios/compare_controllers.yaml --controllers robust,hinf1,hinf2,hinf3,hinf4,dcm,rigid`.
robot: talos
controller: robust
duration_s: 4.0
gait: {type: stand}
pushes:
  - {start_s: 1.0, duration_s: 0.1, force_n: [0.0, 60.0, 0.0], profile: rectangle}
  - {start_s: 2.5, duration_s: 0.1, force_n: [50.0, 0.0, 0.0], profile: rectangle}
