# flocking: the Reynolds cohesion weight and threshold, separation weight and threshold and the
# migration weight tuned by noise-resistant PSO with the course's flocking metric in the
# simplified flocking world, every robot running the same set (public group homogeneous),
# starting around the hand-tuned values (EPFL DIS course project, PSO section).
#   nice python scripts/tune.py worlds/tuning/flocking.yaml --workers 2
name: flocking
description: cohesion/separation weights and thresholds, migration weight; flocking metric
world: ../pso_simplified_flocking.yaml
parameters:
  - {path: flocker.cohesion_weight, lower: 0.0, upper: 0.5}
  - {path: flocker.cohesion_threshold_m, lower: 0.0, upper: 0.5}
  - {path: flocker.separation_weight, lower: 0.0, upper: 0.02}
  - {path: flocker.separation_threshold_m, lower: 0.05, upper: 0.6}
  - {path: flocker.migration_weight, lower: 0.001, upper: 0.1}
fitness: flocking
strategy: group_homogeneous
particles: 8
iterations: 10
spawn: fixed
initial: hand_tuned
initial_spread: 0.2
noise_resistant: true
final_runs: 3
seed: 0
