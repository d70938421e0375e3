# Issue 12 margins: sensing delay under the nominal profile (estimated state, nominal noise) on three seeds
# (0, 1, 2: other noise draws and other sensor biases), at the delays up to the seed-0 margin (3, 5, 10 ms);
# realism_nominal_delay.yaml is the seed-0 subset (and has 20 ms). Tables: scripts/realism_margins.py.
#   wholebody sweep scripts/campaigns/realism_nominal_delay_seeds.yaml --out out/realism_nominal_delay_seeds --workers 1
name: realism_nominal_delay_seeds
base:
  robot: talos
  controller: robust
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
  sensing: {"estimator": "estimated", "noise": "nominal"}
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  sensing.delay_ms: [3, 5, 10]
  seed: [0, 1, 2]
