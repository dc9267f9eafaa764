# cluttered_2: Tutuko et al. 2019 Fig. 3(d)-(f) — a denser complex environment: wall segments and
# obstacles leave a few gaps; the paper's OPSO stops in a local minimum here (Fig. 3d, 4a).
name: cluttered_2
description: wall segments and clutter with narrow gaps (Tutuko et al. 2019 Fig. 3d-f, Fig. 4)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal}
arena: {size: [2.2, 2.0], walls: true}
goal: {position: [0.85, 0.7], tolerance: 0.06}
obstacles:
  - {shape: box, center: [-0.45, -0.2], size: [0.04, 0.9], yaw: 0.0}
  - {shape: box, center: [0.0, 0.45], size: [0.7, 0.04], yaw: 0.0}
  - {shape: box, center: [0.35, -0.35], size: [0.04, 0.7], yaw: 0.0}
  - {shape: cylinder, center: [-0.1, -0.45], radius: 0.08}
  - {shape: cylinder, center: [-0.75, 0.45], radius: 0.08}
  - {shape: cylinder, center: [0.7, 0.1], radius: 0.08}
  - {shape: cylinder, center: [0.05, 0.05], radius: 0.06}
robots:
  - {name: leader, role: leader, pose: [-0.85, -0.7, 0.0]}
  - {name: f1, role: follower, pose: [-1.0, -0.7, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
