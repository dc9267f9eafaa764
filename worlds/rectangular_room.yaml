# rectangular_room: Tutuko et al. 2019 Fig. 2(c)-(d) — a rectangular room whose two inner walls force an
# S-shaped route along the walls from one corner to the opposite one.
name: rectangular_room
description: S-shaped route between two inner walls of a rectangular room (Tutuko et al. 2019 Fig. 2c-d)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 120, stop: leader_at_goal}
arena: {size: [2.0, 1.6], walls: true}
goal: {position: [0.8, 0.55], tolerance: 0.06}
obstacles:
  - {shape: box, center: [-0.3, -0.3], size: [0.04, 1.0], yaw: 0.0}
  - {shape: box, center: [0.35, 0.3], size: [0.04, 1.0], yaw: 0.0}
robots:
  - {name: leader, role: leader, pose: [-0.8, -0.55, 1.57]}
  - {name: f1, role: follower, pose: [-0.8, -0.7, 1.57]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
