# flock_gap: a flock of five passes a 0.3 m gap in a wall across its way (robustness, issue
# 31); its front, five robots 0.2 m apart, is wider than the gap, so the flock must funnel.
# Reynolds flocking with migration and motor-schema Braitenberg avoidance as swarm_flocking;
# kinematic engine.
name: flock_gap
description: a flock of five passes a wall gap narrower than its front
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 70, stop: duration, engine: kinematic}
arena: {size: [4.0, 1.6], walls: true}
goal: {position: [1.3, 0.0], tolerance: 0.2}
obstacles:  # the wall across x = 0, open between y = -0.15 and 0.15
  - {shape: box, center: [0.0, 0.475], size: [0.05, 0.65]}
  - {shape: box, center: [0.0, -0.475], size: [0.05, 0.65]}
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
