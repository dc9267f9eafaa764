# fuzzy controller of the follower step world, tuned by DPSO (population 50, 5 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 50 --iterations 5 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.103623
- -0.0
- -0.08309
- 0.0
- 0.08309
- 0.0
- 0.103623
- -1.569483
- -0.0
- -1.780561
- 0.0
- 1.780561
- 0.0
- 1.569483
- -0.113859
- -0.0
- -0.099006
- 0.0
- 0.099006
- 0.0
- 0.113859
- -1.599247
- -0.0
- -1.707083
- 0.0
- 1.707083
- 0.0
- 1.599247
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: follower
  world: worlds/step_follower.yaml
  scenarios: 3
  cost:
    free_pct: 2.0
    excess_s_per_pct: 0.1
    itae_per_s: 0.5
  population: 50
  iterations: 5
  seed: 0
  start_cost: 31.5769
  best_cost: 31.3137
  history:
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.3137
  simulations: 900
  wall_time_s: 125.4
