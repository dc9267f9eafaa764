# swarm/crossing_angle: two Mataric PI wedges of five cross at right angles: red migrates east
# along y = 0, blue comes from the north heading south (its slots turned with it) and reaches the
# crossing point at about the same time. The stacks' defaults do the rest (no rule key is set):
# both leaders apply the rule of the road (detour_to: give_way, lfbullet/control/give_way.py):
# blue, which has red on its right, waits until red's leader is 0.6 m past its line; red stands
# on. The followers' hold rule (hold_margin_m) stops a follower whose friend stopped instead of
# its PI integral carrying it on into the other team; formation feedback slows a leader to 0.3
# of its speed while a mate is 0.15 m off its slot.
# A robustness world of issue 31 (teams meeting at an angle; docs/swarm.md).
name: crossing_angle
description: two Mataric PI wedges cross at right angles; the leader with the other on its right gives way
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal, engine: kinematic}
arena: {size: [4.0, 4.0], walls: true}
robots:
  - {name: r0, role: leader, pose: [-1.3, 0, 0]}
  - {name: r1, role: follower, pose: [-1.4, -0.1, 0]}
  - {name: r2, role: follower, pose: [-1.4, 0.1, 0]}
  - {name: r3, role: follower, pose: [-1.5, -0.2, 0]}
  - {name: r4, role: follower, pose: [-1.5, 0.2, 0]}
  - {name: b0, role: leader_b, pose: [0.3, 1.4, -1.5708]}
  - {name: b1, role: follower, pose: [0.2, 1.5, -1.5708]}
  - {name: b2, role: follower, pose: [0.4, 1.5, -1.5708]}
  - {name: b3, role: follower, pose: [0.1, 1.6, -1.5708]}
  - {name: b4, role: follower, pose: [0.5, 1.6, -1.5708]}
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
      goal: [0.3, -1.5]
      tolerance: 0.1
      slots:
        b1: [-0.1, 0.1]
        b2: [0.1, 0.1]
        b3: [-0.2, 0.2]
        b4: [0.2, 0.2]
      edges: [[b0, b1], [b0, b2], [b0, b3], [b0, b4], [b1, b2], [b1, b3], [b1, b4], [b2, b3], [b2, b4], [b3, b4]]
      friends:
        b1: {friend: b0, range_m: 0.1414, bearing: 0.785398}
        b2: {friend: b0, range_m: 0.1414, bearing: -0.785398}
        b3: {friend: b1, range_m: 0.1414, bearing: 0.785398}
        b4: {friend: b2, range_m: 0.1414, bearing: -0.785398}
agents:
  leader: {stack: swarm_leader}
  leader_b: {stack: swarm_leader}
  follower:  # avoidance: any IR sensor, 2.8 cm (mates pass side by side)
    {stack: mataric_follower, gains: {controller: PI}, avoid_enter: 400,
     avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}
sensors:
  leader: {ring: null, range_bearing: {}}
  leader_b: {ring: null, range_bearing: {}}
  follower: {ring: null, range_bearing: {}}
