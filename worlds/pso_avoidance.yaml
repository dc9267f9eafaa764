# pso_avoidance: the simplified avoidance world of the DIS-course PSO tuning (Pugh, Zhang &
# Martinoli 2005; EPFL DIS course "pso_world_simplified_avoidance"): four e-pucks wander with
# Braitenberg IR avoidance in a small walled arena with six pillars. Tuned by
# worlds/tuning/avoidance.yaml (16 Braitenberg weights, Floreano–Mondada fitness, each robot
# running its own candidate).
name: pso_avoidance
description: four Braitenberg wanderers among pillars, for PSO tuning of the 16 weights
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 20, stop: duration}
arena: {size: [1.0, 1.0], walls: true}
obstacles:
  - {shape: cylinder, center: [-0.2, 0.25], radius: 0.05}
  - {shape: cylinder, center: [0.22, 0.2], radius: 0.04}
  - {shape: cylinder, center: [0.0, -0.05], radius: 0.06}
  - {shape: box, center: [-0.28, -0.28], size: [0.1, 0.1], yaw: 0.4}
  - {shape: cylinder, center: [0.3, -0.3], radius: 0.05}
  - {shape: box, center: [0.32, 0.0], size: [0.04, 0.16]}
robots:
  - {name: w1, role: wanderer, pose: [-0.35, 0.0, 0.0]}
  - {name: w2, role: wanderer, pose: [0.0, 0.36, -1.57]}
  - {name: w3, role: wanderer, pose: [0.02, -0.36, 1.57]}
  - {name: w4, role: wanderer, pose: [0.36, 0.36, 3.14]}
agents:
  wanderer: {stack: braitenberg}
sensors:
  wanderer: {ring: null, gps: null, accelerometer: null}
