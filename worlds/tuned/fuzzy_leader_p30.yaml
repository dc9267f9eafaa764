# fuzzy controller of the leader step world, tuned by DPSO (population 30, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 30 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.119498
- -0.000374
- -0.01
- 0.0
- 0.01
- 0.000374
- 0.119498
- -0.093286
- -0.093286
- -0.692177
- 0.0
- 0.692177
- 0.093286
- 0.093286
- -0.145133
- -0.034151
- -0.125399
- 0.0
- 0.125399
- 0.034151
- 0.145133
- -1.744514
- -0.311263
- -0.568406
- 0.0
- 0.568406
- 0.311263
- 1.744514
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: leader
  world: worlds/step_leader.yaml
  population: 30
  iterations: 8
  seed: 0
  start_cost: 16.7134
  best_cost: 7.2809
  history:
  - 9.3539
  - 9.3539
  - 9.3539
  - 7.7049
  - 7.5181
  - 7.5181
  - 7.4942
  - 7.2809
  - 7.2809
  simulations: 270
  wall_time_s: 23.6
