# fuzzy controller of the follower step world, tuned by DPSO (population 20, 5 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 20 --iterations 5 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.128703
- -0.0
- -0.088749
- 0.0
- 0.088749
- 0.0
- 0.128703
- -1.907083
- -0.0
- -0.485399
- 0.0
- 0.485399
- 0.0
- 1.907083
- -0.16241
- -0.007129
- -0.043598
- 0.0
- 0.043598
- 0.007129
- 0.16241
- -1.053165
- -0.0
- -1.281882
- 0.0
- 1.281882
- 0.0
- 1.053165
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
  population: 20
  iterations: 5
  seed: 0
  start_cost: 31.5769
  best_cost: 29.1656
  history:
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.2519
  - 31.131
  - 29.1656
  simulations: 360
  wall_time_s: 61.0
