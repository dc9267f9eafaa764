# fuzzy controller of the follower step world, tuned by DPSO (population 50, 12 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 50 --iterations 12 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.083846
- -0.0
- -0.01
- 0.0
- 0.01
- 0.0
- 0.083846
- -2.413783
- -0.0
- -0.22912
- 0.0
- 0.22912
- 0.0
- 2.413783
- -0.122999
- -0.0
- -0.152929
- 0.0
- 0.152929
- 0.0
- 0.122999
- -1.754067
- -0.801991
- -1.351981
- 0.0
- 1.351981
- 0.801991
- 1.754067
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
  population: 50
  iterations: 12
  seed: 0
  start_cost: 40.2154
  best_cost: 36.4051
  history:
  - 40.2154
  - 40.2154
  - 40.2154
  - 39.3181
  - 39.3181
  - 38.4114
  - 38.22
  - 37.1295
  - 36.635
  - 36.4685
  - 36.4685
  - 36.4374
  - 36.4051
  simulations: 2600
  wall_time_s: 345.9
