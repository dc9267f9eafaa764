# static_simple: Tutuko et al. 2019 Fig. 2(a)-(b) — a leader and a follower reach a target past one static
# obstacle that comes from the right of the straight line (OPSO | DPSO in the paper).
name: static_simple
description: leader-follower pair past one static obstacle (Tutuko et al. 2019 Fig. 2a-b)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 120, stop: leader_at_goal}
arena: {size: [2.0, 1.4], walls: true}
goal: {position: [0.8, 0.1], tolerance: 0.06}
obstacles:
  - {shape: box, center: [0.0, -0.12], size: [0.2, 0.45], yaw: 0.0}
robots:
  - {name: leader, role: leader, pose: [-0.8, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-0.95, 0.0, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
