# step_leader: Tutuko et al. 2019 Table III / Fig. 9 — the leader's step response: sent from rest to a
# waypoint 20 cm ahead and 12 cm to the left, it closes the x, y and θ (heading) steps with its
# error controller. Short (5 s sim), no ranging sensors, wheel odometry, for scripts/tune_fuzzy.py.
name: step_leader
description: leader step response to a fixed waypoint (Tutuko et al. 2019 Table III)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 5.0, stop: duration}
arena: {size: [1.0, 1.0], walls: false}
robots:
  - {name: leader, role: leader, pose: [-0.1, -0.06, 0.0]}
agents:
  leader: {stack: step_probe, estimator: odometry, waypoint: [0.1, 0.06], controller: proportional}
sensors:
  leader: {ring: null, ir: null, gps: null}
