# formation: the Laplacian followers' K_u, K_ω and their two avoidance thresholds (enter above,
# leave below an IR reading) tuned by noise-resistant PSO with the course's formation metric in
# the simplified formation world, every follower running the same set (public group
# homogeneous), starting around the hand-tuned values (EPFL DIS course project, PSO section;
# Pugh, Zhang & Martinoli 2005).
#   nice python scripts/tune.py worlds/tuning/formation.yaml --workers 2
name: formation
description: follower K_u, K_ω, avoid_enter, avoid_leave; formation metric; group homogeneous
world: ../pso_simplified_formation.yaml
parameters:
  - {path: follower.gains.k_u, lower: 0.2, upper: 5.0}
  - {path: follower.gains.k_omega, lower: 0.5, upper: 6.0}
  - {path: follower.avoid_enter, lower: 200, upper: 3000}
  - {path: follower.avoid_leave, lower: 10, upper: 190}
fitness: formation
strategy: group_homogeneous
particles: 8
iterations: 10
spawn: fixed
initial: hand_tuned
initial_spread: 0.2
noise_resistant: true
final_runs: 3
seed: 0
