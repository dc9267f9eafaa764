# fuzzy controller of the follower step world, tuned by DPSO (population 50, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 50 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.037501
- -0.0
- -0.156145
- 0.0
- 0.156145
- 0.0
- 0.037501
- -1.984105
- -0.0
- -1.610489
- 0.0
- 1.610489
- 0.0
- 1.984105
- -0.073982
- -0.001508
- -0.010555
- 0.0
- 0.010555
- 0.001508
- 0.073982
- -2.68388
- -0.476148
- -1.311063
- 0.0
- 1.311063
- 0.476148
- 2.68388
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: follower
  world: worlds/step_follower.yaml
  population: 50
  iterations: 8
  seed: 0
  start_cost: 12.7391
  best_cost: 9.3026
  history:
  - 12.7391
  - 12.7391
  - 11.1814
  - 11.1814
  - 9.8746
  - 9.5792
  - 9.3667
  - 9.3026
  - 9.3026
  simulations: 450
  wall_time_s: 61.3
