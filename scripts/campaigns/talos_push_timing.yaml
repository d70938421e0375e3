# Talos, robust controller: lateral 0.1 s pushes (rectangle or half-sine, same peak) at random onsets and magnitudes (sampled
# entries): 2 shapes x 24 draws, seed 0.
#   wholebody sweep scripts/campaigns/talos_push_timing.yaml --out out/talos_push_timing
name: talos_push_timing
base:
  robot: talos
  controller: robust
  duration_s: 2.5
  gait: {type: stand}
  pushes:
    - {start_s: 0.5, duration_s: 0.1, profile: rectangle, force_n: [0.0, 100.0, 0.0]}
grid:
  pushes.0.profile: [rectangle, half_sine]
  pushes.0.start_s: {low: 0.3, high: 1.0}
  pushes.0.magnitude_n: {low: 50.0, high: 300.0}
  pushes.0.direction_deg: {choices: [90, 270]}
samples: 24
seed: 0
