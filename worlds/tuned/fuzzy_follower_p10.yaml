# fuzzy controller of the follower step world, tuned by DPSO (population 10, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 10 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.034291
- -0.0
- -0.1155
- 0.0
- 0.1155
- 0.0
- 0.034291
- -0.798471
- -0.0
- -1.920928
- 0.0
- 1.920928
- 0.0
- 0.798471
- -0.16801
- -0.0
- -0.020669
- 0.0
- 0.020669
- 0.0
- 0.16801
- -1.366388
- -0.0
- -2.285749
- 0.0
- 2.285749
- 0.0
- 1.366388
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: follower
  world: worlds/step_follower.yaml
  population: 10
  iterations: 8
  seed: 0
  start_cost: 12.7391
  best_cost: 9.4427
  history:
  - 12.7391
  - 12.7391
  - 12.7391
  - 12.7391
  - 11.1712
  - 10.4433
  - 9.7846
  - 9.4777
  - 9.4427
  simulations: 90
  wall_time_s: 12.7
