# swarm_crossing: two formations of five cross head-on (the seed paper's "test_crossing" world).
# Team red (r0..r4) starts west and migrates east, team blue (b0..b4) starts east and migrates
# west with the mirrored wedge; each follower hears every robot's pings but uses only its own
# team's (Mataric PI: the paper's best controller for this world). The paper's displacement
# rule had red's leader shift its goal by 0.8 m while blue's leader is heard ahead within 2 m;
# here both leaders apply the stacks' default rule of the road (head-on: both detour away). The edges let the study swap in the
# Laplacian follower (Mataric vs Laplacian on crossing).
name: swarm_crossing
description: two Mataric PI wedges of five cross head-on; both leaders detour away (rule of the road)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal}
arena: {size: [4.0, 2.0], walls: true}
robots:
  - {name: r0, role: leader, pose: [-1.3, 0, 0]}
  - {name: r1, role: follower, pose: [-1.4, -0.1, 0]}
  - {name: r2, role: follower, pose: [-1.4, 0.1, 0]}
  - {name: r3, role: follower, pose: [-1.5, -0.2, 0]}
  - {name: r4, role: follower, pose: [-1.5, 0.2, 0]}
  - {name: b0, role: leader_b, pose: [1.3, 0, 3.14159]}
  - {name: b1, role: follower, pose: [1.4, -0.1, 3.14159]}
  - {name: b2, role: follower, pose: [1.4, 0.1, 3.14159]}
  - {name: b3, role: follower, pose: [1.5, -0.2, 3.14159]}
  - {name: b4, role: follower, pose: [1.5, 0.2, 3.14159]}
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
      goal: [-1.5, 0.0]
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
  # the stacks' default rules (docs/swarm.md): both leaders the rule of the road (head-on:
  # each detours 0.8 m away while the other is heard ahead within 2 m), formation feedback,
  # the followers' hold rule. The paper's rule (red detours, blue keeps on, no feedback, no hold
  # rule; leader: {detour_to: away, feedback: {slack_m: 0}}, leader_b: {detour_m: 0, feedback:
  # {slack_m: 0}}, follower gains: {hold_margin_m: 0}) left followers behind on seed 7.
  leader: {stack: swarm_leader}
  leader_b: {stack: swarm_leader}
  follower:  # avoidance: any IR sensor, 2.8 cm (mates pass side by side)
    {stack: mataric_follower, gains: {controller: PI}, avoid_enter: 400,
     avoid_sensors: [0, 1, 2, 3, 4, 5, 6, 7]}
sensors:
  leader: {ring: null, range_bearing: {}}
  leader_b: {ring: null, range_bearing: {}}
  follower: {ring: null, range_bearing: {}}
