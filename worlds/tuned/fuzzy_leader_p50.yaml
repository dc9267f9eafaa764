# fuzzy controller of the leader step world, tuned by DPSO (population 50, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 50 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.115651
- -0.000309
- -0.01
- 0.0
- 0.01
- 0.000309
- 0.115651
- -0.556603
- -0.00406
- -0.15708
- 0.0
- 0.15708
- 0.00406
- 0.556603
- -0.189859
- -0.027853
- -0.14589
- 0.0
- 0.14589
- 0.027853
- 0.189859
- -1.31253
- -0.098995
- -0.24275
- 0.0
- 0.24275
- 0.098995
- 1.31253
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: leader
  world: worlds/step_leader.yaml
  population: 50
  iterations: 8
  seed: 0
  start_cost: 16.7134
  best_cost: 7.4423
  history:
  - 9.3539
  - 9.3539
  - 9.3539
  - 7.7453
  - 7.4499
  - 7.4499
  - 7.4462
  - 7.4423
  - 7.4423
  simulations: 450
  wall_time_s: 54.9
