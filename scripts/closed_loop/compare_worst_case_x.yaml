# Controller comparison under the worst-case push (16) of the robust K at 0.9 gamma_x (standing).
# wholebody compare scripts/closed_loop/compare_worst_case_x.yaml --controllers robust,hinf1,hinf2,hinf3,hinf4,dcm,rigid
robot: talos
controller: robust
duration_s: 3.8
gait: {type: stand}
pushes:
  - {start_s: 0.3, axis: x, energy_gamma: 0.9, profile: worst_case}
