# empty: one e-puck drives to a goal across an empty walled arena; the smallest useful world
# (the leader runs go_to_goal, the simplest stack).
name: empty
description: one robot, no obstacles, a goal across the arena
seed: 0
sim: {duration_s: 30}
arena: {size: [1.5, 1.5]}
goal: {position: [0.5, 0.4]}
robots:
  - {name: solo, role: leader, pose: [-0.5, -0.4, 0.0]}
agents:
  leader: {stack: go_to_goal}
