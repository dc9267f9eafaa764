# moving_obstacle: a cylinder ping-pongs across the leader's straight route to the goal; shows
# moving obstacles and reactive avoidance of them with the ranging ring.
name: moving_obstacle
description: a cylinder crosses the leader's route back and forth
seed: 3
sim: {duration_s: 60}
arena: {size: [2.0, 1.5]}
goal: {position: [0.8, 0.0], tolerance: 0.06}
obstacles:
  - shape: cylinder
    radius: 0.05
    motion: {waypoints: [[0.0, -0.6], [0.0, 0.6]], speed_mps: 0.06, mode: pingpong}
robots:
  - {name: leader, role: leader, pose: [-0.8, 0.0, 0.0]}
