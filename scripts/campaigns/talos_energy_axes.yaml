# Talos: admissible push energy in units of gamma_certified of the robust controller, per axis
# and shape (worst case (16), 0.1 s rectangle, 0.2 s half-sine), at the CoM, standing.
#   wholebody sweep scripts/campaigns/talos_energy_axes.yaml --out out/talos_energy_axes --workers 2
name: talos_energy_axes
base:
  robot: talos
  controller: robust
  duration_s: 6.0
  gait: {type: stand}
  pushes:
    - {start_s: 0.5, axis: x, energy_gamma: 1.0, profile: worst_case}
grid:
  controller: [robust, hinf1, hinf2, hinf3, hinf4, dcm, rigid]
  pushes.0: [{start_s: 0.5, axis: x, energy_gamma: 1.0, profile: worst_case},
             {start_s: 0.5, axis: x, energy_gamma: 1.0, profile: rectangle, duration_s: 0.1},
             {start_s: 0.5, axis: x, energy_gamma: 1.0, profile: half_sine, duration_s: 0.2}]
  pushes.0.axis: [x, y]
  pushes.0.energy_gamma: [0.5, 0.9, 1.25, 1.5, 2.0, 2.5, 3.0]
