# proportional controller of the follower step world, tuned by DPSO (population 20, 12 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds proportional --populations 20 --iterations 12 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: proportional
gains:
  k_d: 1.39972
  k_theta: 1.728986
tuning:
  target: follower
  world: worlds/step_follower.yaml
  scenarios: 4
  cost:
    free_pct: 0.5
    excess_s_per_pct:
    - 1.0
    - 1.0
    - 0.3
    itae_per_s: 0.5
  population: 20
  iterations: 12
  seed: 0
  start_cost: 41.3245
  best_cost: 39.3782
  history:
  - 41.3245
  - 41.3245
  - 40.4165
  - 40.0554
  - 40.0331
  - 40.0331
  - 40.0331
  - 39.7408
  - 39.4834
  - 39.4834
  - 39.4083
  - 39.3782
  - 39.3782
  simulations: 1040
  wall_time_s: 111.9
