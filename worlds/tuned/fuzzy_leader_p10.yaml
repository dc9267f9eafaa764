# fuzzy controller of the leader step world, tuned by DPSO (population 10, 8 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 10 --iterations 8 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.151611
- -0.000366
- -0.01
- 0.0
- 0.01
- 0.000366
- 0.151611
- -0.927793
- -0.007854
- -0.15708
- 0.0
- 0.15708
- 0.007854
- 0.927793
- -0.210171
- -0.075688
- -0.143459
- 0.0
- 0.143459
- 0.075688
- 0.210171
- -0.97023
- -0.698881
- -0.866307
- 0.0
- 0.866307
- 0.698881
- 0.97023
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: leader
  world: worlds/step_leader.yaml
  population: 10
  iterations: 8
  seed: 0
  start_cost: 16.7134
  best_cost: 7.3762
  history:
  - 9.3539
  - 9.3539
  - 9.3539
  - 9.3539
  - 9.3539
  - 7.4097
  - 7.4097
  - 7.3762
  - 7.3762
  simulations: 90
  wall_time_s: 7.7
