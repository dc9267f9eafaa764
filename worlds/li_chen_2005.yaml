# li_chen_2005: Li & Chen 2005, PSO polynomial path planning, scaled 0.25 to an e-puck
# run: the paper's 4 m problem (obstacles at (1, 0.25), (2, 0.5), (3, -0.3), goal at x = 4) is
# 1 m here, start (-0.5, 0) to goal (0.5, 0). The leader (path_follower) plans on board at its
# first tick (PSO, N = 20, constriction with ring topology, 1200 iterations, in the paper's units
# via scale 0.25, obstacle centres known from its map, as the paper assumes), then tracks a
# reference point moving along the path with the Kanayama law and broadcasts its pose and twist.
# The paper's path clears the obstacle centres by 0.139 m at this scale, so the obstacles here
# are 0.05 m in radius (an e-puck is 0.037 m in radius). The follower (formation_follower) keeps
# a slot 0.15 m behind the leader; its ring avoidance is off (avoid_gain 0) because the planned
# path already clears the known obstacles and the slot passes within the avoidance range.
# Both run on wheel odometry: with the default EKF the 1 Hz GPS corrections jump the estimate by
# centimetres, which the tracker turns into a wobble that matters with 4 cm of clearance.
name: li_chen_2005
description: Li & Chen 2005 leader plans a PSO quintic past three obstacles; a follower keeps its slot
seed: 2
sim: {physics_hz: 240, control_hz: 20, duration_s: 40, stop: leader_at_goal}
arena: {size: [1.6, 1.0], walls: true}
goal: {position: [0.5, 0.0], tolerance: 0.03}
obstacles:
  - {shape: cylinder, center: [-0.25, 0.0625], radius: 0.05}
  - {shape: cylinder, center: [0.0, 0.125], radius: 0.05}
  - {shape: cylinder, center: [0.25, -0.075], radius: 0.05}
robots:
  - {name: leader, role: leader, pose: [-0.5, 0.0, 0.0]}
  - {name: f1, role: follower, pose: [-0.65, 0.0, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader:
    stack: path_follower
    estimator: odometry
    obstacles: [[-0.25, 0.0625], [0.0, 0.125], [0.25, -0.075]]
    scale: 0.25
    speed_mps: 0.06
  follower: {stack: formation_follower, estimator: odometry, avoid_gain: 0.0}
