# fuzzy controller of the leader step world, tuned by DPSO (population 50, 6 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 50 --iterations 6 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.083446
- -0.000271
- -0.01
- 0.0
- 0.01
- 0.000271
- 0.083446
- -0.594587
- -0.003516
- -0.15708
- 0.0
- 0.15708
- 0.003516
- 0.594587
- -0.151683
- -0.064368
- -0.097868
- 0.0
- 0.097868
- 0.064368
- 0.151683
- -0.39152
- -0.39152
- -0.522998
- 0.0
- 0.522998
- 0.39152
- 0.39152
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: leader
  world: worlds/step_leader.yaml
  scenarios: 2
  cost:
    free_pct: 0.5
    excess_s_per_pct: 0.5
    itae_per_s: 0.5
  population: 50
  iterations: 6
  seed: 0
  start_cost: 18.1466
  best_cost: 7.674
  history:
  - 9.8391
  - 9.8391
  - 9.8391
  - 9.7208
  - 7.7129
  - 7.7129
  - 7.674
  simulations: 700
  wall_time_s: 54.9
