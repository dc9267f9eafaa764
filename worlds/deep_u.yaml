# deep_u: a U-shaped trap 0.9 m deep and 0.8 m wide opens towards the team, the target behind it,
# and the leader's ring reaches 0.6 m: the back wall is out of sight until the leader is well inside
# the pocket, so a planner that takes unseen space as free drives in before it turns round (the
# first visit to the dead end). Shows the leader's path against A*'s shortest path (the study's
# path/shortest column) and that neither robot touches the trap.
name: deep_u
description: deep U-shaped trap opening towards the start, target behind it
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 200, stop: leader_at_goal}
arena: {size: [3.0, 2.2], walls: true}
goal: {position: [1.2, 0.0], tolerance: 0.06}
obstacles:
  - {shape: box, center: [0.7, 0.0], size: [0.04, 0.84], yaw: 0.0}
  - {shape: box, center: [0.25, 0.4], size: [0.9, 0.04], yaw: 0.0}
  - {shape: box, center: [0.25, -0.4], size: [0.9, 0.04], yaw: 0.0}
robots:
  - {name: leader, role: leader, pose: [-1.2, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-1.35, 0.0, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader: {stack: route_planner, planner: dpso, particles: 30, iterations_per_tick: 5}
  follower: {stack: formation_follower, trail: true}
sensors:
  leader: {ring: {rays: 24, range_m: 0.6}}
  follower: {ring: {rays: 16, range_m: 0.3}}
