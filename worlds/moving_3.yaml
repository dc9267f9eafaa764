# moving_3: Tutuko et al. 2019 Fig. 5(g)-(i), second scenario — moving obstacles only: two robots
# cross the route in opposite directions.
name: moving_3
description: two robots crossing the route, no static obstacles (Tutuko et al. 2019 Fig. 5g-i)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal}
arena: {size: [2.4, 1.6], walls: true}
goal: {position: [1.0, 0.3], tolerance: 0.06}
obstacles:
  - shape: cylinder
    radius: 0.037
    height: 0.05
    motion: {waypoints: [[-0.3, -0.65], [-0.3, 0.65]], speed_mps: 0.05, mode: pingpong}
  - shape: cylinder
    radius: 0.037
    height: 0.05
    motion: {waypoints: [[0.4, 0.65], [0.4, -0.65]], speed_mps: 0.06, mode: pingpong}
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
