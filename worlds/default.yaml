# default: a leader drives to the goal past two obstacles (go-to-goal on wheel odometry, potential-
# field avoidance with a 16-ray ring) while a second e-puck wanders with Braitenberg IR avoidance.
name: default
description: leader reaches a goal past two obstacles; a wanderer avoids with Braitenberg
seed: 1
sim: {physics_hz: 240, control_hz: 20, duration_s: 60, stop: leader_at_goal}
arena: {size: [2.0, 2.0], walls: true}
goal: {position: [0.7, 0.6], tolerance: 0.06}
obstacles:
  - {shape: box, center: [-0.15, -0.32], size: [0.06, 0.3], yaw: -0.3}
  - {shape: cylinder, center: [0.3, 0.35], radius: 0.08}
robots:
  - {name: leader, role: leader, pose: [-0.7, -0.6, 0.6]}
  - {name: wanderer, role: wanderer, pose: [0.5, -0.6, 2.0]}
agents:
  leader: {stack: go_to_goal, speed_mps: 0.1}
  wanderer: {stack: braitenberg}
