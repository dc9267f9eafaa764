# proportional controller of the leader step world, tuned by DPSO (population 20, 6 iterations, seed 0):
# PYTHONPATH=. python scripts/tune_fuzzy.py --targets leader --kinds proportional --populations 20 --iterations 6 --seed 0
# Load it in a world with  tuned_file: worlds/tuned/<this file>
controller: proportional
gains:
  k_d: 2.852436
  k_theta: 15.0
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
  start_cost: 18.4812
  best_cost: 9.1856
  history:
  - 10.1709
  - 9.4604
  - 9.1977
  - 9.1977
  - 9.1856
  - 9.1856
  - 9.1856
  simulations: 280
  wall_time_s: 17.5
