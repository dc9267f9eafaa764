# flocking_avoidance: the flocking parameters and the 16 Braitenberg weights of the flockers'
# avoidance tuned together, the fitness being the flocking metric times the Floreano–Mondada
# avoidance fitness, in the corridor flocking world (EPFL DIS course project, PSO section,
# setup 4; the report found this product hard to balance and tuned the behaviours separately).
#   nice python scripts/tune.py worlds/tuning/flocking_avoidance.yaml --workers 2
name: flocking_avoidance
description: flocking weights + avoidance weights together; flocking × Floreano–Mondada
world: ../swarm_flocking.yaml
parameters:
  - {path: flocker.cohesion_weight, lower: 0.0, upper: 0.5}
  - {path: flocker.cohesion_threshold_m, lower: 0.0, upper: 0.5}
  - {path: flocker.separation_weight, lower: 0.0, upper: 0.02}
  - {path: flocker.separation_threshold_m, lower: 0.05, upper: 0.6}
  - {path: flocker.migration_weight, lower: 0.001, upper: 0.1}
  - {path: flocker.avoidance.weights, lower: -100, upper: 100}
fitness: flocking_avoidance
strategy: group_homogeneous
particles: 8
iterations: 10
spawn: fixed
initial: hand_tuned
initial_spread: 0.2
noise_resistant: true
final_runs: 3
seed: 0
