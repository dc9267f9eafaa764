# fuzzy controller of the follower step world, tuned by DPSO (population 30, 5 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 30 --iterations 5 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.095069
- -0.0
- -0.08108
- 0.0
- 0.08108
- 0.0
- 0.095069
- -1.307941
- -0.00614
- -0.297116
- 0.0
- 0.297116
- 0.00614
- 1.307941
- -0.149633
- -0.000991
- -0.101293
- 0.0
- 0.101293
- 0.000991
- 0.149633
- -2.221894
- -0.352986
- -1.838474
- 0.0
- 1.838474
- 0.352986
- 2.221894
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
  population: 30
  iterations: 5
  seed: 0
  start_cost: 31.5769
  best_cost: 29.0645
  history:
  - 31.5769
  - 31.5769
  - 31.5769
  - 31.5284
  - 30.8399
  - 29.0645
  simulations: 540
  wall_time_s: 55.4
