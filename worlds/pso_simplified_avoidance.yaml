# pso_simplified_avoidance: the simplified obstacle-avoidance world the seed paper tunes the
# 16 Braitenberg weights in ("pso_world_simplified_avoidance", section V-1): one e-puck wanders
# for 38.4 s (600 steps of 64 ms in the paper) in a walled 1 m arena with six posts, on the
# course weights. The fitness is Floreano & Mondada's V (1 - sqrt(dV)) (1 - i), computed from
# the run's wheel commands and IR readings by the tuning tool. Parameter to tune:
# agents.wanderer.weights (16 numbers).
name: pso_simplified_avoidance
description: one Braitenberg e-puck wanders among six posts (tuning world for avoidance)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 38.4, stop: duration}
arena: {size: [1.0, 1.0], walls: true}
obstacles:
  - {shape: cylinder, center: [-0.25, -0.25], radius: 0.05}
  - {shape: cylinder, center: [0.25, -0.25], radius: 0.05}
  - {shape: cylinder, center: [0.0, 0.0], radius: 0.05}
  - {shape: cylinder, center: [-0.25, 0.25], radius: 0.05}
  - {shape: cylinder, center: [0.25, 0.25], radius: 0.05}
  - {shape: box, center: [0.0, 0.36], size: [0.2, 0.04]}
robots:
  - {name: epuck, role: wanderer, pose: [-0.38, 0.0, 0.0]}
agents:
  wanderer: {stack: braitenberg}
sensors:
  wanderer: {ring: null, gps: null}
