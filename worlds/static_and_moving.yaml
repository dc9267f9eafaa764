# static_and_moving: Tutuko et al. 2019 Table I (second block, static and moving obstacles) — static
# clutter and walls plus two robots crossing the route.
name: static_and_moving
description: static clutter plus two crossing robots (Tutuko et al. 2019 Table I, static and moving)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal}
arena: {size: [2.4, 1.6], walls: true}
goal: {position: [1.0, 0.3], tolerance: 0.06}
obstacles:
  - {shape: box, center: [-0.5, -0.4], size: [0.04, 0.8], yaw: 0.0}
  - {shape: cylinder, center: [-0.1, 0.3], radius: 0.08}
  - {shape: box, center: [0.3, -0.25], size: [0.25, 0.1], yaw: 0.5}
  - {shape: cylinder, center: [0.7, 0.05], radius: 0.07}
  - shape: cylinder
    radius: 0.037
    height: 0.05
    motion: {waypoints: [[0.1, -0.65], [0.1, 0.65]], speed_mps: 0.05, mode: pingpong}
  - shape: cylinder
    radius: 0.037
    height: 0.05
    motion: {waypoints: [[0.9, 0.65], [0.5, -0.65]], speed_mps: 0.04, mode: pingpong}
robots:
  - {name: leader, role: leader, pose: [-1.0, -0.3, 0.0]}
  - {name: f1, role: follower, pose: [-1.15, -0.3, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
