# fuzzy controller of the leader step world, tuned by DPSO (population 20, 6 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 20 --iterations 6 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.085849
- -0.000638
- -0.012256
- 0.0
- 0.012256
- 0.000638
- 0.085849
- -0.560012
- -0.003733
- -0.15708
- 0.0
- 0.15708
- 0.003733
- 0.560012
- -0.198164
- -0.05352
- -0.132367
- 0.0
- 0.132367
- 0.05352
- 0.198164
- -0.595488
- -0.48764
- -0.785455
- 0.0
- 0.785455
- 0.48764
- 0.595488
fuzzy:
  v_max: 0.129
  omega_max: 2.0
  d_scale_m: 0.1
  grid_points: 201
  rules: standard
tuning:
  target: leader
  world: worlds/step_leader.yaml
  scenarios: 2
  cost:
    free_pct: 0.5
    excess_s_per_pct: 0.5
    itae_per_s: 0.5
  population: 20
  iterations: 6
  seed: 0
  start_cost: 18.1466
  best_cost: 7.642
  history:
  - 9.8391
  - 9.8391
  - 9.8391
  - 9.1348
  - 9.1348
  - 7.9327
  - 7.642
  simulations: 280
  wall_time_s: 25.1
