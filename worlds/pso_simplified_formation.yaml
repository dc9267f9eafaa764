# pso_simplified_formation: the simplified formation world the seed paper tunes the followers
# in ("pso_world_simplified_formation", section V-2): a Laplacian wedge of five (complete graph)
# heads 2.7 m east in free space but for two posts on the outer followers' lanes; 30 s (the
# leader does not arrive: the run measures formation keeping on the move); the fitness
# is the formation metric (team.formation.wedge.mean). Parameters to tune:
# agents.follower.gains.k_u, gains.k_omega, avoid_enter, avoid_leave (the leader is fixed).
name: pso_simplified_formation
description: Laplacian wedge of five in near-free space (tuning world for the follower gains)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 30, stop: duration}
arena: {size: [4.0, 1.6], walls: true}
goal: {position: [1.3, 0.0], tolerance: 0.1}
obstacles:
  - {shape: cylinder, center: [-0.5, 0.28], radius: 0.04}
  - {shape: cylinder, center: [0.0, -0.28], radius: 0.04}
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
