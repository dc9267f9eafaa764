# fuzzy controller of the follower step world, tuned by DPSO (population 30, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 30 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.088763
- -0.0
- -0.114746
- 0.0
- 0.114746
- 0.0
- 0.088763
- -1.610046
- -0.0
- -1.096552
- 0.0
- 1.096552
- 0.0
- 1.610046
- -0.116103
- -0.0
- -0.010555
- 0.0
- 0.010555
- 0.0
- 0.116103
- -0.602528
- -0.116355
- -1.649503
- 0.0
- 1.649503
- 0.116355
- 0.602528
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: follower
  world: worlds/step_follower.yaml
  population: 30
  iterations: 8
  seed: 0
  start_cost: 12.7391
  best_cost: 9.5655
  history:
  - 12.7391
  - 12.7391
  - 12.7391
  - 12.7391
  - 12.561
  - 11.0239
  - 10.3957
  - 9.8074
  - 9.5655
  simulations: 270
  wall_time_s: 49.7
