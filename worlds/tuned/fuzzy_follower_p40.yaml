# fuzzy controller of the follower step world, tuned by DPSO (population 40, 12 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 40 --iterations 12 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.062815
- -0.0
- -0.041307
- 0.0
- 0.041307
- 0.0
- 0.062815
- -1.094493
- -0.0
- -1.845114
- 0.0
- 1.845114
- 0.0
- 1.094493
- -0.188355
- -0.083828
- -0.161481
- 0.0
- 0.161481
- 0.083828
- 0.188355
- -2.470771
- -0.144178
- -2.122936
- 0.0
- 2.122936
- 0.144178
- 2.470771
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
  population: 40
  iterations: 12
  seed: 0
  start_cost: 40.2154
  best_cost: 37.3384
  history:
  - 40.2154
  - 40.2154
  - 40.116
  - 39.8599
  - 39.1801
  - 38.7761
  - 38.6724
  - 38.0863
  - 38.0541
  - 37.4177
  - 37.3384
  - 37.3384
  - 37.3384
  simulations: 2080
  wall_time_s: 245.1
