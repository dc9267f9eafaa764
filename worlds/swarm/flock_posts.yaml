# flock_posts: a flock of five crosses a field of posts (robustness, issue 31): eleven posts of
# 3 cm radius on a staggered 0.35 m grid, one of them on the straight line from the start to
# the goal, where a flocker could pin itself. Reynolds flocking with migration and motor-schema
# Braitenberg avoidance as swarm_flocking; kinematic engine.
name: flock_posts
description: a flock of five crosses a field of posts, one on the line to the goal
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 60, stop: duration, engine: kinematic}
arena: {size: [4.0, 1.6], walls: true}
goal: {position: [1.3, 0.0], tolerance: 0.2}
obstacles:
  - {shape: cylinder, center: [-0.5, 0.0], radius: 0.03}
  - {shape: cylinder, center: [-0.5, 0.35], radius: 0.03}
  - {shape: cylinder, center: [-0.5, -0.35], radius: 0.03}
  - {shape: cylinder, center: [-0.15, 0.175], radius: 0.03}
  - {shape: cylinder, center: [-0.15, -0.175], radius: 0.03}
  - {shape: cylinder, center: [-0.15, 0.525], radius: 0.03}
  - {shape: cylinder, center: [-0.15, -0.525], radius: 0.03}
  - {shape: cylinder, center: [0.2, 0.0], radius: 0.03}
  - {shape: cylinder, center: [0.2, 0.35], radius: 0.03}
  - {shape: cylinder, center: [0.2, -0.35], radius: 0.03}
  - {shape: cylinder, center: [0.55, 0.175], radius: 0.03}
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
  # the stack's default tangent escape: a flocker pressing on an obstacle (IR sum above 200,
  # about 3.5 cm) turns its desired velocity along it (lfbullet/control/tangent_escape.py)
  flocker: {stack: flocking, migration_weight: 0.03, boost_radius_m: 2.0}
sensors:
  flocker: {ring: null, range_bearing: {}}
