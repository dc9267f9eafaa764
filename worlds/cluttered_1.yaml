# cluttered_1: Tutuko et al. 2019 Fig. 3(a)-(c) — a cluttered field of static cylinders and boxes between
# the team and its target (OPSO | GPSO | DPSO in the paper).
name: cluttered_1
description: static clutter of cylinders and boxes (Tutuko et al. 2019 Fig. 3a-c)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 120, stop: leader_at_goal}
arena: {size: [2.0, 2.0], walls: true}
goal: {position: [0.75, 0.75], tolerance: 0.06}
obstacles:
  - {shape: cylinder, center: [-0.45, -0.35], radius: 0.08}
  - {shape: cylinder, center: [0.05, -0.55], radius: 0.07}
  - {shape: box, center: [-0.1, 0.0], size: [0.3, 0.12], yaw: 0.6}
  - {shape: cylinder, center: [0.4, 0.15], radius: 0.09}
  - {shape: box, center: [-0.5, 0.45], size: [0.12, 0.3], yaw: 0.0}
  - {shape: cylinder, center: [0.2, 0.6], radius: 0.07}
  - {shape: box, center: [0.6, -0.4], size: [0.25, 0.1], yaw: -0.4}
robots:
  - {name: leader, role: leader, pose: [-0.75, -0.75, 0.785]}
  - {name: f1, role: follower, pose: [-0.86, -0.86, 0.785]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
