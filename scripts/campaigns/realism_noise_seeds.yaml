# Issue 12 margins: sensor noise alone (estimated state, no delay), 0-4 x nominal, three seeds (0, 1, 2:
# other noise draws and other sensor biases); realism_noise.yaml is the seed-0 subset.
#   wholebody sweep scripts/campaigns/realism_noise_seeds.yaml --out out/realism_noise_seeds --workers 1
name: realism_noise_seeds
base:
  robot: talos
  controller: robust
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
  sensing: {"estimator": "estimated", "noise": {"scale": 1.0}}
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  sensing.noise.scale: [0.0, 1.0, 2.0, 4.0]
  seed: [0, 1, 2]
