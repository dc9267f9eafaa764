# fuzzy controller of the follower step world, tuned by DPSO (population 20, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 20 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.010925
- -0.0
- -0.098495
- 0.0
- 0.098495
- 0.0
- 0.010925
- -1.270968
- -0.0
- -0.933827
- 0.0
- 0.933827
- 0.0
- 1.270968
- -0.14442
- -0.0
- -0.0684
- 0.0
- 0.0684
- 0.0
- 0.14442
- -1.589555
- -0.328897
- -1.814808
- 0.0
- 1.814808
- 0.328897
- 1.589555
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: follower
  world: worlds/step_follower.yaml
  population: 20
  iterations: 8
  seed: 0
  start_cost: 12.7391
  best_cost: 9.487
  history:
  - 12.7391
  - 12.7391
  - 12.7391
  - 12.7391
  - 11.4009
  - 10.037
  - 9.6512
  - 9.487
  - 9.487
  simulations: 180
  wall_time_s: 31.7
