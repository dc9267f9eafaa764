# fuzzy controller of the follower step world, tuned by DPSO (population 40, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 40 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.007963
- -0.0
- -0.133355
- 0.0
- 0.133355
- 0.0
- 0.007963
- -1.124036
- -0.0
- -2.487792
- 0.0
- 2.487792
- 0.0
- 1.124036
- -0.191169
- -0.0049
- -0.051683
- 0.0
- 0.051683
- 0.0049
- 0.191169
- -1.088507
- -0.107055
- -1.867025
- 0.0
- 1.867025
- 0.107055
- 1.088507
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: follower
  world: worlds/step_follower.yaml
  population: 40
  iterations: 8
  seed: 0
  start_cost: 12.7391
  best_cost: 9.4112
  history:
  - 12.7391
  - 12.7391
  - 12.7391
  - 12.2715
  - 12.2715
  - 9.819
  - 9.6052
  - 9.4629
  - 9.4112
  simulations: 360
  wall_time_s: 64.4
