# dense_clutter: a leader and two followers in a wedge cross a field of 33 cylinders whose gaps are
# about two robot widths (0.15 m between surfaces; an e-puck is 0.074 m wide). The slots beside
# the leader's track do not fit between the cylinders: near obstacles the followers queue on the
# leader's track in a fixed order (f1 first, 0.15 m behind the leader, then f2) and rejoin their
# slots in the open. Shows: no follower touches a cylinder, a wall or a team mate.
name: dense_clutter
description: wedge of three robots through 33 cylinders with gaps of two robot widths
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal}
arena: {size: [2.4, 1.6], walls: true}
goal: {position: [1.0, 0.0], tolerance: 0.06}
obstacles:
  - {shape: cylinder, center: [-0.5, -0.575], radius: 0.04}
  - {shape: cylinder, center: [-0.5, -0.345], radius: 0.04}
  - {shape: cylinder, center: [-0.5, -0.115], radius: 0.04}
  - {shape: cylinder, center: [-0.5, 0.115], radius: 0.04}
  - {shape: cylinder, center: [-0.5, 0.345], radius: 0.04}
  - {shape: cylinder, center: [-0.5, 0.575], radius: 0.04}
  - {shape: cylinder, center: [-0.3, -0.46], radius: 0.04}
  - {shape: cylinder, center: [-0.3, -0.23], radius: 0.04}
  - {shape: cylinder, center: [-0.3, 0.0], radius: 0.04}
  - {shape: cylinder, center: [-0.3, 0.23], radius: 0.04}
  - {shape: cylinder, center: [-0.3, 0.46], radius: 0.04}
  - {shape: cylinder, center: [-0.1, -0.575], radius: 0.04}
  - {shape: cylinder, center: [-0.1, -0.345], radius: 0.04}
  - {shape: cylinder, center: [-0.1, -0.115], radius: 0.04}
  - {shape: cylinder, center: [-0.1, 0.115], radius: 0.04}
  - {shape: cylinder, center: [-0.1, 0.345], radius: 0.04}
  - {shape: cylinder, center: [-0.1, 0.575], radius: 0.04}
  - {shape: cylinder, center: [0.1, -0.46], radius: 0.04}
  - {shape: cylinder, center: [0.1, -0.23], radius: 0.04}
  - {shape: cylinder, center: [0.1, 0.0], radius: 0.04}
  - {shape: cylinder, center: [0.1, 0.23], radius: 0.04}
  - {shape: cylinder, center: [0.1, 0.46], radius: 0.04}
  - {shape: cylinder, center: [0.3, -0.575], radius: 0.04}
  - {shape: cylinder, center: [0.3, -0.345], radius: 0.04}
  - {shape: cylinder, center: [0.3, -0.115], radius: 0.04}
  - {shape: cylinder, center: [0.3, 0.115], radius: 0.04}
  - {shape: cylinder, center: [0.3, 0.345], radius: 0.04}
  - {shape: cylinder, center: [0.3, 0.575], radius: 0.04}
  - {shape: cylinder, center: [0.5, -0.46], radius: 0.04}
  - {shape: cylinder, center: [0.5, -0.23], radius: 0.04}
  - {shape: cylinder, center: [0.5, 0.0], radius: 0.04}
  - {shape: cylinder, center: [0.5, 0.23], radius: 0.04}
  - {shape: cylinder, center: [0.5, 0.46], radius: 0.04}
robots:
  - {name: leader, role: leader, pose: [-0.95, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-1.1, 0.12, 0.0]}
  - {name: f2, role: follower, pose: [-1.1, -0.12, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.12], f2: [-0.15, -0.12]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
