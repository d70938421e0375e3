# Admissible push energy in units of gamma_certified, per axis and push shape, on the paper's LIPM
# (robot: paper). Grid entries apply in file order: the whole push first, then its axis and energy.
#   wholebody sweep scripts/campaigns/paper_energy_axes.yaml --out out/paper_energy_axes
name: paper_energy_axes
base:
  robot: paper
  controller: robust
  duration_s: 8.0
  gait: {type: stand}
  pushes:
    - {start_s: 1.0, axis: x, energy_gamma: 1.0, profile: worst_case}
grid:
  controller: [robust, hinf1, hinf2, hinf3, hinf4, dcm]
  pushes.0: [{start_s: 1.0, axis: x, energy_gamma: 1.0, profile: worst_case},
             {start_s: 1.0, axis: x, energy_gamma: 1.0, profile: rectangle, duration_s: 0.1},
             {start_s: 1.0, axis: x, energy_gamma: 1.0, profile: half_sine, duration_s: 0.2}]
  pushes.0.axis: [x, y]
  pushes.0.energy_gamma: [0.25, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0]
