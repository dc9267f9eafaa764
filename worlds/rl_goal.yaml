# rl_goal: the bundled reinforcement-learning world — one e-puck learns to drive to a goal past a
# post in a small walled arena (scripts/train_ppo.py trains PPO on it; docs/envs.md).
name: rl_goal
description: one robot learns to reach a goal past a post (the RL example, docs/envs.md)
seed: 0
sim: {engine: kinematic, physics_hz: 20, control_hz: 20, duration_s: 15, stop: leader_at_goal}
arena: {size: [1.2, 1.0], walls: true}
goal: {position: [0.4, 0.2], tolerance: 0.06}
obstacles:
  - {shape: cylinder, center: [0.0, 0.05], radius: 0.07}
robots:
  - {name: solo, role: leader, pose: [-0.4, -0.1, 0.0]}
agents:
  leader: {stack: go_to_goal, estimator: odometry}
sensors:
  leader: {ring: {rays: 8, range_m: 0.3}, ir: null, accelerometer: null, gps: null}
rl:
  reward: {progress: 10.0, goal: 10.0, time: 0.1, collision: 5.0}
  terminate_on_goal: true
  terminate_on_collision: true
