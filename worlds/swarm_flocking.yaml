# swarm_flocking: five e-pucks flock through the corridor of swarm_obstacles (the seed paper's
# flocking in "test_obstacles", Fig. 5). Reynolds cohesion and separation on range-and-bearing
# pings (alignment off, as in the paper), a migration urge to the goal on each robot's EKF
# estimate, and Braitenberg IR avoidance, summed as Arkin motor schemas. The course weights are
# the defaults; the migration weight is the paper's MW = 0.03, doubled within 2 m of the goal
# and again within 1 m. results.json reports the flocking metric (target spacing 0.2 m).
name: swarm_flocking
description: a flock of five migrates through a corridor (Reynolds + motor-schema avoidance)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 60, stop: duration}
arena: {size: [4.0, 1.6], walls: true}
goal: {position: [1.3, 0.0], tolerance: 0.2}
obstacles:  # the corridor: two walls and a post inside it on each side of the wedge
  - {shape: box, center: [0.0, 0.5], size: [1.2, 0.1]}
  - {shape: box, center: [0.0, -0.5], size: [1.2, 0.1]}
  - {shape: cylinder, center: [-0.2, 0.28], radius: 0.04}
  - {shape: cylinder, center: [0.35, -0.28], radius: 0.04}
robots:
  - {name: f0, role: flocker, pose: [-1.4, 0.0, 0.0]}
  - {name: f1, role: flocker, pose: [-1.55, -0.15, 0.3]}
  - {name: f2, role: flocker, pose: [-1.55, 0.15, -0.3]}
  - {name: f3, role: flocker, pose: [-1.7, -0.3, 0.5]}
  - {name: f4, role: flocker, pose: [-1.7, 0.3, -0.5]}
formation:
  teams:
    - {name: flock, members: [f0, f1, f2, f3, f4], flock_spacing_m: 0.2}
agents:
  # the paper's plain laws (our robustness rules, on by default, switched off: docs/swarm.md)
  flocker: {stack: flocking, migration_weight: 0.03, boost_radius_m: 2.0, escape_intensity: 0}
sensors:
  flocker: {ring: null, range_bearing: {}}
