# Issue 12 margins: a bias of the controller's CoM model alone (oracle), +-3 cm on both axes, with the
# CoM model bias estimator (wholebody/control/com_bias.py: tau_b 0.5 s, frozen above 5 mm/s of CoM speed and above 15 N of observed force: the recommended setting)
# started from the static equilibrium at reset (com_bias_initialise: true), then the rest-gated integrator.
# Per value: the 0.9 gamma worst case on x and on y (criterion a: ZMP inside, peak <= sigma) and
# standing unpushed 5 s (criterion b: no fall). Tables and curves: scripts/realism_margins.py (docs/realism.md).
#   wholebody sweep scripts/campaigns/realism_com_offset_estimate_gated.yaml --out out/realism_com_offset_estimate_gated --workers 1
name: realism_com_offset_estimate_gated
base:
  robot: talos
  controller: robust
  duration_s: 5.0
  gait: {type: stand}
  pushes: [{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}]
  controller_options: {com_bias_time_constant_s: 0.5, com_bias_rest_speed_mps: 0.005, com_bias_initialise: true, com_bias_rest_force_n: 15.0}
grid:
  pushes: [[{start_s: 0.5, axis: x, energy_gamma: 0.9, profile: worst_case}], [{start_s: 0.5, axis: y, energy_gamma: 0.9, profile: worst_case}], []]
  model_error.com_offset_m: [[-0.03, -0.03], [-0.005, -0.005], [0.002, 0.002], [0.005, 0.005], [0.01, 0.01], [0.03, 0.03]]
