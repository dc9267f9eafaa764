# fuzzy controller of the leader step world, tuned by DPSO (population 10, 6 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 10 --iterations 6 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.085724
- -0.001175
- -0.019352
- 0.0
- 0.019352
- 0.001175
- 0.085724
- -0.557429
- -0.004647
- -0.15708
- 0.0
- 0.15708
- 0.004647
- 0.557429
- -0.138834
- -0.060771
- -0.105653
- 0.0
- 0.105653
- 0.060771
- 0.138834
- -0.445383
- -0.403564
- -1.153681
- 0.0
- 1.153681
- 0.403564
- 0.445383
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
  population: 10
  iterations: 6
  seed: 0
  start_cost: 18.1466
  best_cost: 8.2915
  history:
  - 9.8391
  - 9.8391
  - 9.8391
  - 9.8391
  - 9.3371
  - 8.8485
  - 8.2915
  simulations: 140
  wall_time_s: 16.4
