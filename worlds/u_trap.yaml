# u_trap: Tutuko et al. 2019 Fig. 5(j)-(l) — a U-shaped obstacle opens towards the team with the target
# behind it: the local optimum the paper's OPSO cannot leave (GPSO and DPSO get out).
# The leader's ring reaches 0.8 m (0.6 m in the other route worlds): a planner that takes unseen
# space as free learns that the pocket is closed only once it sees the back wall, so with 0.6 m
# it must drive to the mouth first and no such planner comes within about 1.14x of the shortest
# path (about 1.06x at 0.8 m).
name: u_trap
description: U-shaped trap opening towards the start, target behind it (Tutuko et al. 2019 Fig. 5j-l)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 150, stop: leader_at_goal}
arena: {size: [2.4, 2.0], walls: true}
goal: {position: [0.9, 0.0], tolerance: 0.06}
obstacles:
  - {shape: box, center: [0.3, 0.0], size: [0.04, 0.7], yaw: 0.0}
  - {shape: box, center: [0.0, 0.33], size: [0.6, 0.04], yaw: 0.0}
  - {shape: box, center: [0.0, -0.33], size: [0.6, 0.04], yaw: 0.0}
robots:
  - {name: leader, role: leader, pose: [-0.9, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-1.05, 0.0, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.8}}
  follower: {ring: {rays: 16, range_m: 0.3}}
