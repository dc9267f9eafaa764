# fuzzy controller of the follower step world, tuned by DPSO (population 30, 12 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 30 --iterations 12 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.16118
- -0.0
- -0.058351
- 0.0
- 0.058351
- 0.0
- 0.16118
- -1.791809
- -0.0
- -0.314602
- 0.0
- 0.314602
- 0.0
- 1.791809
- -0.09761
- -0.013341
- -0.055817
- 0.0
- 0.055817
- 0.013341
- 0.09761
- -1.338669
- -0.250857
- -1.557186
- 0.0
- 1.557186
- 0.250857
- 1.338669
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
  population: 30
  iterations: 12
  seed: 0
  start_cost: 40.2154
  best_cost: 36.1359
  history:
  - 40.2154
  - 40.2154
  - 40.2154
  - 39.8427
  - 39.7987
  - 39.7987
  - 37.8817
  - 36.2441
  - 36.2441
  - 36.2441
  - 36.1761
  - 36.1761
  - 36.1359
  simulations: 1560
  wall_time_s: 184.5
