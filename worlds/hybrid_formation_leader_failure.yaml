# hybrid_formation_leader_failure: the hybrid_formation scene (docs/hybrid.md) with the elected
# leader r1 failing mid-way: its motors stop at 15 s while its firmware and radio go on, so its
# followers must notice from the radio alone (commanded but not moving), put a virtual leader in
# its place and elect a new leader. Plain leader-following stays with the stopped leader.
name: hybrid_formation_leader_failure
description: the hybrid_formation scene with the leader's motors failing at 15 s (hybrid formation)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 100, stop: any_at_goal}
arena: {size: [3.0, 1.8], walls: true}
goal: {position: [1.15, 0.0], tolerance: 0.1}
obstacles:
  - {shape: box, center: [-0.4, 0.1], size: [0.2, 0.6], yaw: 0.0}
  - {shape: cylinder, center: [0.2, -0.45], radius: 0.12}
  - {shape: box, center: [0.65, 0.35], size: [0.2, 0.5], yaw: 0.3}
  - {shape: box, center: [0.85, -0.45], size: [0.4, 0.08], yaw: 0.0}
  - shape: cylinder                # the moving obstacle, crossing the team's way
    radius: 0.05
    motion: {waypoints: [[0.15, 0.8], [0.15, -0.8]], speed_mps: 0.06, mode: pingpong}
robots:
  - {name: r1, role: member, pose: [-1.05, 0.0, 0.0]}
  - {name: r2, role: member, pose: [-1.25, 0.15, 0.0]}
  - {name: r3, role: member, pose: [-1.25, -0.15, 0.0]}
  - {name: r4, role: member, pose: [-1.45, 0.0, 0.0]}
formation:
  offsets: {r1: [0.0, 0.0], r2: [-0.2, 0.15], r3: [-0.2, -0.15], r4: [-0.4, 0.0]}
agents:
  member: {stack: hybrid_formation}
sensors:
  member: {ring: {rays: 16, range_m: 0.3}}
faults:
  - {kind: motor_failure, robot: r1, start_s: 15.0}
