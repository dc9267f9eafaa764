# fuzzy controller of the follower step world, tuned by DPSO (population 10, 12 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 10 --iterations 12 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.122269
- -0.0
- -0.047033
- 0.0
- 0.047033
- 0.0
- 0.122269
- -1.900529
- -0.0
- -1.939118
- 0.0
- 1.939118
- 0.0
- 1.900529
- -0.092312
- -0.0
- -0.113383
- 0.0
- 0.113383
- 0.0
- 0.092312
- -2.382528
- -0.0
- -1.521201
- 0.0
- 1.521201
- 0.0
- 2.382528
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: decoupled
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
  population: 10
  iterations: 12
  seed: 0
  start_cost: 40.2154
  best_cost: 38.688
  history:
  - 40.2154
  - 40.2154
  - 39.9267
  - 39.9267
  - 39.9267
  - 38.7832
  - 38.7832
  - 38.7832
  - 38.7832
  - 38.7832
  - 38.7832
  - 38.7287
  - 38.688
  simulations: 520
  wall_time_s: 62.3
