# swarm_obstacles: Laplacian formation of five (complete graph, E = 10) through a corridor.
# Our corridor stand-in for the seed paper's "test_obstacles" world (its converted scene is
# worlds/swarm/test_obstacles_n*.yaml), at e-puck scale: a wedge formation (leader r0 at the
# tip, followers 0.1414 m apart diagonally, slots g = (-0.1, -0.1), (-0.1, 0.1), (-0.2, -0.2),
# (-0.2, 0.2), (-0.3, -0.1), (-0.3, 0.1) m) migrates 2.7 m east through a corridor of two walls
# with a post inside it on each side, which the outer followers must avoid (Braitenberg
# subsumption). The leader steers on its encoder + 1 Hz GPS EKF estimate; followers see only
# range-and-bearing pings.
# The friends block lets the study swap in the Mataric follower (the paper's comparison).
name: swarm_obstacles
description: Laplacian wedge of five (E = 10) migrates through a corridor
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 70, stop: leader_at_goal}
arena: {size: [4.0, 1.6], walls: true}
goal: {position: [1.3, 0.0], tolerance: 0.1}
obstacles:  # the corridor: two walls and a post inside it on each side of the wedge
  - {shape: box, center: [0.0, 0.5], size: [1.2, 0.1]}
  - {shape: box, center: [0.0, -0.5], size: [1.2, 0.1]}
  - {shape: cylinder, center: [-0.2, 0.28], radius: 0.04}
  - {shape: cylinder, center: [0.35, -0.28], radius: 0.04}
robots:
  - {name: r0, role: leader, pose: [-1.4, 0, 0]}
  - {name: r1, role: follower, pose: [-1.5, -0.1, 0]}
  - {name: r2, role: follower, pose: [-1.5, 0.1, 0]}
  - {name: r3, role: follower, pose: [-1.6, -0.2, 0]}
  - {name: r4, role: follower, pose: [-1.6, 0.2, 0]}
formation:
  teams:
    - name: wedge
      leader: r0
      slots:
        r1: [-0.1, -0.1]
        r2: [-0.1, 0.1]
        r3: [-0.2, -0.2]
        r4: [-0.2, 0.2]
      edges: [[r0, r1], [r0, r2], [r0, r3], [r0, r4], [r1, r2], [r1, r3], [r1, r4], [r2, r3], [r2, r4], [r3, r4]]
      friends:
        r1: {friend: r0, range_m: 0.1414, bearing: 0.785398}
        r2: {friend: r0, range_m: 0.1414, bearing: -0.785398}
        r3: {friend: r1, range_m: 0.1414, bearing: 0.785398}
        r4: {friend: r2, range_m: 0.1414, bearing: -0.785398}
agents:
  # the paper's plain laws (our robustness rules, on by default, switched off: docs/swarm.md)
  leader: {stack: swarm_leader, feedback: {slack_m: 0}}
  follower:  # avoidance: any IR sensor, 2.8 cm (mates pass side by side)
    {stack: laplacian_follower, avoid_enter: 400, avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}
sensors:
  leader: {ring: null, range_bearing: {}}
  follower: {ring: null, range_bearing: {}}
