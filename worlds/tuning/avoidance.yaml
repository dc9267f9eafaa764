# avoidance: the 16 Braitenberg weights tuned by noise-resistant PSO with the Floreano–Mondada
# fitness in the simplified avoidance world, each of the four robots running its own candidate
# (public individual heterogeneous), as the EPFL DIS course does (Pugh, Zhang & Martinoli 2005).
#   nice python scripts/tune.py worlds/tuning/avoidance.yaml --workers 2
name: avoidance
description: 16 Braitenberg weights, Floreano–Mondada fitness, individual heterogeneous
world: ../pso_avoidance.yaml
parameters:
  - {path: wanderer.weights, lower: -100, upper: 100}
fitness: floreano_mondada
strategy: individual_heterogeneous
particles: 8
iterations: 25
runs_per_evaluation: 1
spawn: random
initial: hand_tuned
initial_spread: 0.2
noise_resistant: true
final_runs: 5
seed: 0
