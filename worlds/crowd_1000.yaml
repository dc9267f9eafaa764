# crowd_1000: a thousand go-to-goal robots written as three robot groups (a grid, a random
# scatter with a minimum spacing, a circle) instead of a thousand lines. Every robot runs
# go_to_goal on wheel odometry with a 16-ray, 0.5 m ranging ring at 20 Hz on the kinematic
# engine (the scale benchmark's set-up); they steer round each other and the pillars on their
# way to the goal in the far corner. Shows the groups of docs/world_format.md and runs as one
# batch per tick (python -m lfbullet.cli worlds/crowd_1000.yaml).
name: crowd_1000
description: a thousand go-to-goal robots from three robot groups (grid, random, circle)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 60, stop: duration, engine: kinematic}
arena: {size: [30.0, 30.0], walls: true}
goal: {position: [12.0, 12.0], tolerance: 0.3}
obstacles:
  - {shape: cylinder, center: [0.0, 0.0], radius: 0.8}
  - {shape: box, center: [6.0, -3.0], size: [0.5, 4.0]}
  - {shape: box, center: [-3.0, 6.0], size: [4.0, 0.5]}
groups:
  - {name: g, role: solo, count: 600, layout: grid, columns: 30, spacing_m: 0.25,
     center: [-9.0, -11.0]}
  - {name: s, role: solo, count: 300, layout: random, spacing_m: 0.2, center: [-10.0, 4.0],
     region: [8.0, 8.0], seed: 7}
  - {name: c, role: solo, count: 100, layout: circle, radius_m: 2.0, center: [8.0, -10.0],
     yaw: 1.5708}
agents:
  solo: {stack: go_to_goal, estimator: odometry}
sensors:
  solo: {ring: {rays: 16, range_m: 0.5}, ir: null}
