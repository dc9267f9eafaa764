# test_obstacles_n5: Mataric PI formation of 5 in the seed group's own scene (Table I).
# Converted from the course group's Final_folder/worlds/test_obstacles.wbt
# (LaviSchlyter/Distributed-Intelligent-Sytems; Webots NUE (x, z) -> our (x, -z), yaw = the
# rotation about the up axis): an open 6.2 x 4 m floor (no walls) with 15 rocks (0.05 m and
# 0.15 m boxes, one 0.15 x 0.37 m block; four of them on the line y ~ 0), and the start pocket
# (a wall at x = -3, two short walls at y = +-0.3). The robots start off their slots, side by
# side at x = -2.9 facing east;
# the leader migrates to the course's target (obstacle_leader.c: origin (-2.91, 0) + (4.4, 0)
# = (1.49, 0)). The paper averages the formation metric over 45 s: the run stops on duration.
# docs/swarm.md lists what differs from the group's world and code.
name: test_obstacles_n5
description: Mataric PI formation of 5 in the seed group's test_obstacles scene (45 s)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 45, stop: duration, engine: kinematic}
arena: {size: [6.2, 4.0], walls: false}
goal: {position: [1.49, 0.0], tolerance: 0.1}
obstacles:
  # the start pocket
  - {shape: box, center: [-3.0, 0.0], size: [0.01, 0.6]}
  - {shape: box, center: [-2.9, 0.3], size: [0.2, 0.01]}
  - {shape: box, center: [-2.9, -0.3], size: [0.2, 0.01]}
  # the rocks
  - {shape: box, center: [0.511727, 0.585387], size: [0.15, 0.15], yaw: 2.67043}
  - {shape: box, center: [-1.38774, 1.06532], size: [0.05, 0.05], yaw: -2.05704}
  - {shape: box, center: [-0.935122, -0.313568], size: [0.05, 0.05], yaw: -2.05704}
  - {shape: box, center: [-0.99921, 0.724088], size: [0.05, 0.05], yaw: -2.05704}
  - {shape: box, center: [-1.34035, -0.776227], size: [0.05, 0.05], yaw: -2.05704}
  - {shape: box, center: [-2.34293, 0.0741107], size: [0.05, 0.05], yaw: -2.05704}
  - {shape: box, center: [-0.536447, 0.278444], size: [0.05, 0.05], yaw: -2.05704}
  - {shape: box, center: [-0.0811376, 0.920838], size: [0.15, 0.15], yaw: 0}
  - {shape: box, center: [0.539915, -0.487087], size: [0.15, 0.15], yaw: -0.325642}
  - {shape: box, center: [-0.0855468, -0.846635], size: [0.15, 0.15], yaw: 0}
  - {shape: box, center: [0.849729, 1.23643], size: [0.15, 0.15], yaw: 0}
  - {shape: box, center: [0.958022, 0.127712], size: [0.15, 0.15], yaw: 0}
  - {shape: box, center: [1.02064, -0.860383], size: [0.15, 0.15], yaw: 0}
  - {shape: box, center: [-1.37537, 0.109118], size: [0.15, 0.37], yaw: 0}
  - {shape: box, center: [-0.0194676, -0.0307214], size: [0.15, 0.15], yaw: -2.05704}
robots:
  - {name: r0, role: leader, pose: [-2.9, 0, 0]}
  - {name: r1, role: follower, pose: [-2.9, -0.1, 0]}
  - {name: r2, role: follower, pose: [-2.9, 0.1, 0]}
  - {name: r3, role: follower, pose: [-2.9, -0.2, 0]}
  - {name: r4, role: follower, pose: [-2.9, 0.2, 0]}
formation:
  teams:
    - name: wedge
      leader: r0
      metric_v_max_mps: 0.1256  # the group's Compute_metrics_formation.m: 6.28 x 0.02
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
  leader:  # enters avoidance at 2.8 cm on any sensor: at the course's 1800 (1 cm, front
    # only) it touched the 0.37 m block on the start line. Top speed: the course leader's
    # (obstacle_leader.c saturates at 800/1000 x 6.28 rad/s x 0.0205 m = 0.103 m/s); at 0.06
    # the 4.39 m to the goal take 73 s, more than the 45 s of the run
    {stack: swarm_leader, avoid_enter: 400, avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7],
     max_speed_mps: 0.103}
  # The stacks' default robustness rules of ours apply (the course code has neither; the
  # study's figure and Table I runs switch them off, laws: paper): formation feedback (the
  # leader slows to 0.3 of its speed while a mate is heard more than 0.15 m off its slot) and
  # the followers' hold rule
  follower:  # avoidance: any IR sensor, 2.8 cm (mates pass side by side)
    {stack: mataric_follower, gains: {controller: PI}, avoid_enter: 400,
     avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}
sensors:
  leader: {ring: null, range_bearing: {}}
  follower: {ring: null, range_bearing: {}}
