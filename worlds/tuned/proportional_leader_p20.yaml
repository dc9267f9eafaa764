# proportional controller of the leader step world, tuned by DPSO (population 20, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds proportional --populations 20 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: proportional
gains:
  k_d: 2.666668
  k_theta: 15.0
tuning:
  target: leader
  world: worlds/step_leader.yaml
  population: 20
  iterations: 8
  seed: 0
  start_cost: 16.8104
  best_cost: 9.0103
  history:
  - 10.0592
  - 9.3546
  - 9.0144
  - 9.0144
  - 9.0144
  - 9.0113
  - 9.0113
  - 9.0104
  - 9.0103
  simulations: 180
  wall_time_s: 25.4
