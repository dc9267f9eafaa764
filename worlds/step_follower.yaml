# step_follower: Tutuko et al. 2019 Table III / Fig. 9 — a follower's step response: it starts off its slot
# (6 cm further back, 4 cm to the side, 0.3 rad off heading) behind a leader driving a straight line
# at 0.05 m/s, and closes the x, y and θ errors of its slot. Short (6 s sim), no ranging sensors,
# wheel odometry: cheap enough to be simulated thousands of times by scripts/tune_fuzzy.py.
name: step_follower
description: follower step response to its slot behind a straight-driving leader (Tutuko et al. 2019 Table III)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 6.0, stop: duration}
arena: {size: [2.0, 1.0], walls: false}
robots:
  - {name: leader, role: leader, pose: [-0.6, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-0.81, -0.04, 0.3]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: step_probe, estimator: odometry, legs: [{duration_s: 60.0, v_mps: 0.05}]}
  follower: {stack: formation_follower, estimator: odometry, controller: proportional, fuzzy: {rules: decoupled}}
sensors:
  leader: {ring: null, ir: null, gps: null}
  follower: {ring: null, ir: null, gps: null}
