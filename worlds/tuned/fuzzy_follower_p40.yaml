# fuzzy controller of the follower step world, tuned by DPSO (population 40, 5 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 40 --iterations 5 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.09143
- -0.0
- -0.067333
- 0.0
- 0.067333
- 0.0
- 0.09143
- -1.525252
- -0.0
- -1.758238
- 0.0
- 1.758238
- 0.0
- 1.525252
- -0.08694
- -0.0
- -0.11487
- 0.0
- 0.11487
- 0.0
- 0.08694
- -1.585969
- -0.0
- -1.728604
- 0.0
- 1.728604
- 0.0
- 1.585969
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
  population: 40
  iterations: 5
  seed: 0
  start_cost: 31.5769
  best_cost: 31.176
  history:
  - 31.5769
  - 31.5769
  - 31.3745
  - 31.3745
  - 31.3745
  - 31.176
  simulations: 720
  wall_time_s: 86.1
