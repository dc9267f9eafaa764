# proportional controller of the follower step world, tuned by DPSO (population 20, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds proportional --populations 20 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: proportional
gains:
  k_d: 10.0
  k_theta: 1.722833
tuning:
  target: follower
  world: worlds/step_follower.yaml
  population: 20
  iterations: 8
  seed: 0
  start_cost: 15.2209
  best_cost: 8.8978
  history:
  - 10.7938
  - 10.7938
  - 9.9521
  - 9.2061
  - 9.1738
  - 9.0599
  - 8.9574
  - 8.8978
  - 8.8978
  simulations: 180
  wall_time_s: 21.7
