# proportional controller of the follower step world, tuned by DPSO (population 20, 5 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds proportional --populations 20 --iterations 5 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: proportional
gains:
  k_d: 3.661092
  k_theta: 1.745312
tuning:
  target: follower
  world: worlds/step_follower.yaml
  scenarios: 3
  cost:
    free_pct: 2.0
    excess_s_per_pct: 0.1
    itae_per_s: 0.5
  population: 20
  iterations: 5
  seed: 0
  start_cost: 33.2711
  best_cost: 30.6142
  history:
  - 33.2711
  - 33.2711
  - 30.6775
  - 30.6142
  - 30.6142
  - 30.6142
  simulations: 360
  wall_time_s: 44.3
