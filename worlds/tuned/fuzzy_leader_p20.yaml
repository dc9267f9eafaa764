# fuzzy controller of the leader step world, tuned by DPSO (population 20, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 20 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.150767
- -0.0005
- -0.01
- 0.0
- 0.01
- 0.0005
- 0.150767
- -0.646411
- -0.006639
- -0.15708
- 0.0
- 0.15708
- 0.006639
- 0.646411
- -0.184529
- -0.048729
- -0.127225
- 0.0
- 0.127225
- 0.048729
- 0.184529
- -0.727468
- -0.727468
- -1.207284
- 0.0
- 1.207284
- 0.727468
- 0.727468
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: leader
  world: worlds/step_leader.yaml
  population: 20
  iterations: 8
  seed: 0
  start_cost: 16.7134
  best_cost: 7.4115
  history:
  - 9.3539
  - 7.7402
  - 7.6191
  - 7.6191
  - 7.5872
  - 7.5872
  - 7.4506
  - 7.4506
  - 7.4115
  simulations: 180
  wall_time_s: 17.5
