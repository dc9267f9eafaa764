# moving_1: Tutuko et al. 2019 Fig. 5(a)-(c), first scenario — a static wall cuts the path and an
# e-puck-sized robot crosses the route back and forth.
name: moving_1
description: a wall cutting the path plus a crossing robot (Tutuko et al. 2019 Fig. 5a-c)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal}
arena: {size: [2.4, 1.6], walls: true}
goal: {position: [1.0, 0.3], tolerance: 0.06}
obstacles:
  - {shape: box, center: [-0.3, -0.35], size: [0.04, 0.9], yaw: 0.0}
  - shape: cylinder
    radius: 0.037
    height: 0.05
    motion: {waypoints: [[0.45, -0.6], [0.45, 0.6]], speed_mps: 0.05, mode: pingpong}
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
