# swarm/crossing_offset: two Mataric PI wedges of five meet head-on with their lines 0.3 m apart
# (less than a wedge's 0.4 m width), both leaders applying the crossing rule: each detours away
# from the other's leader (red, seeing blue on its left, passes right; blue likewise), so the
# wedges pass side by side. A robustness world of issue 31 (teams meeting offset).
name: crossing_offset
description: two Mataric PI wedges meet head-on 0.3 m off each other's line; both leaders detour away
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 90, stop: leader_at_goal, engine: kinematic}
arena: {size: [4.0, 2.0], walls: true}
robots:
  - {name: r0, role: leader, pose: [-1.3, 0, 0]}
  - {name: r1, role: follower, pose: [-1.4, -0.1, 0]}
  - {name: r2, role: follower, pose: [-1.4, 0.1, 0]}
  - {name: r3, role: follower, pose: [-1.5, -0.2, 0]}
  - {name: r4, role: follower, pose: [-1.5, 0.2, 0]}
  - {name: b0, role: leader_b, pose: [1.3, 0.3, 3.14159]}
  - {name: b1, role: follower, pose: [1.4, 0.2, 3.14159]}
  - {name: b2, role: follower, pose: [1.4, 0.4, 3.14159]}
  - {name: b3, role: follower, pose: [1.5, 0.1, 3.14159]}
  - {name: b4, role: follower, pose: [1.5, 0.5, 3.14159]}
formation:
  teams:
    - name: red
      leader: r0
      goal: [1.5, 0.0]
      tolerance: 0.1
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
    - name: blue
      leader: b0
      goal: [-1.5, 0.3]
      tolerance: 0.1
      slots:
        b1: [0.1, -0.1]
        b2: [0.1, 0.1]
        b3: [0.2, -0.2]
        b4: [0.2, 0.2]
      edges: [[b0, b1], [b0, b2], [b0, b3], [b0, b4], [b1, b2], [b1, b3], [b1, b4], [b2, b3], [b2, b4], [b3, b4]]
      friends:
        b1: {friend: b0, range_m: 0.1414, bearing: -0.785398}
        b2: {friend: b0, range_m: 0.1414, bearing: 0.785398}
        b3: {friend: b1, range_m: 0.1414, bearing: -0.785398}
        b4: {friend: b2, range_m: 0.1414, bearing: 0.785398}
agents:
  leader: {stack: swarm_leader, detour_m: 0.8, detour_range_m: 2.0}
  leader_b: {stack: swarm_leader, detour_m: 0.8, detour_range_m: 2.0}
  follower:  # avoidance: any IR sensor, 2.8 cm (mates pass side by side)
    {stack: mataric_follower, gains: {controller: PI}, avoid_enter: 400,
     avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}
sensors:
  leader: {ring: null, range_bearing: {}}
  leader_b: {ring: null, range_bearing: {}}
  follower: {ring: null, range_bearing: {}}
