# fuzzy controller of the leader step world, tuned by DPSO (population 40, 6 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds fuzzy --populations 40 --iterations 6 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: fuzzy
vector:
- -0.130147
- -0.000379
- -0.01
- 0.0
- 0.01
- 0.000379
- 0.130147
- -1.380063
- -0.005225
- -0.15708
- 0.0
- 0.15708
- 0.005225
- 1.380063
- -0.211091
- -0.088879
- -0.1735
- 0.0
- 0.1735
- 0.088879
- 0.211091
- -0.271185
- -0.032727
- -0.163636
- 0.0
- 0.163636
- 0.032727
- 0.271185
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
  population: 40
  iterations: 6
  seed: 0
  start_cost: 18.1466
  best_cost: 7.8541
  history:
  - 9.8391
  - 9.8391
  - 9.8391
  - 9.8391
  - 9.8391
  - 7.8541
  - 7.8541
  simulations: 560
  wall_time_s: 46.8
