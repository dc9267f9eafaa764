# fuzzy controller of the follower step world, tuned by DPSO (population 20, 12 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets follower --kinds fuzzy --populations 20 --iterations 12 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.125802
- -0.0
- -0.050881
- 0.0
- 0.050881
- 0.0
- 0.125802
- -1.58295
- -0.0
- -1.677027
- 0.0
- 1.677027
- 0.0
- 1.58295
- -0.134028
- -0.042177
- -0.105547
- 0.0
- 0.105547
- 0.042177
- 0.134028
- -1.565779
- -0.0
- -1.655634
- 0.0
- 1.655634
- 0.0
- 1.565779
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
  population: 20
  iterations: 12
  seed: 0
  start_cost: 40.2154
  best_cost: 38.7132
  history:
  - 40.2154
  - 40.2154
  - 40.2154
  - 40.2154
  - 40.2154
  - 39.8228
  - 39.8228
  - 39.5992
  - 39.106
  - 38.9222
  - 38.9222
  - 38.9222
  - 38.7132
  simulations: 1040
  wall_time_s: 113.8
