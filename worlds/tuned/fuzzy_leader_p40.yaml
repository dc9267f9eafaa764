# fuzzy controller of the leader step world, tuned by DPSO (population 40, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 40 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.128603
- -0.000356
- -0.01
- 0.0
- 0.01
- 0.000356
- 0.128603
- -0.30864
- -0.004191
- -0.15708
- 0.0
- 0.15708
- 0.004191
- 0.30864
- -0.211091
- -0.017448
- -0.062116
- 0.0
- 0.062116
- 0.017448
- 0.211091
- -1.375377
- -1.375377
- -1.521076
- 0.0
- 1.521076
- 1.375377
- 1.375377
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: leader
  world: worlds/step_leader.yaml
  population: 40
  iterations: 8
  seed: 0
  start_cost: 16.7134
  best_cost: 7.2657
  history:
  - 9.3539
  - 8.4972
  - 7.577
  - 7.3892
  - 7.3892
  - 7.3675
  - 7.3217
  - 7.2989
  - 7.2657
  simulations: 360
  wall_time_s: 30.8
