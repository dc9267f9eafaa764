# fuzzy controller of the leader step world, tuned by DPSO (population 30, 6 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 30 --iterations 6 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.116864
- -0.000357
- -0.01
- 0.0
- 0.01
- 0.000357
- 0.116864
- -0.109989
- -0.109989
- -0.727296
- 0.0
- 0.727296
- 0.109989
- 0.109989
- -0.17897
- -0.051033
- -0.143682
- 0.0
- 0.143682
- 0.051033
- 0.17897
- -1.165785
- -0.185236
- -0.361499
- 0.0
- 0.361499
- 0.185236
- 1.165785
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
  population: 30
  iterations: 6
  seed: 0
  start_cost: 18.1466
  best_cost: 8.5001
  history:
  - 9.8391
  - 9.8391
  - 9.8391
  - 9.8391
  - 8.5001
  - 8.5001
  - 8.5001
  simulations: 420
  wall_time_s: 34.3
