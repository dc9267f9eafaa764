# fuzzy controller of the follower step world, tuned by DPSO (population 10, 5 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 10 --iterations 5 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.074178
- -0.0
- -0.050302
- 0.0
- 0.050302
- 0.0
- 0.074178
- -1.956062
- -0.0
- -1.808773
- 0.0
- 1.808773
- 0.0
- 1.956062
- -0.11633
- -0.0
- -0.103122
- 0.0
- 0.103122
- 0.0
- 0.11633
- -2.204645
- -0.0
- -1.404775
- 0.0
- 1.404775
- 0.0
- 2.204645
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
  population: 10
  iterations: 5
  seed: 0
  start_cost: 31.5769
  best_cost: 31.3339
  history:
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.3339
  simulations: 180
  wall_time_s: 24.3
