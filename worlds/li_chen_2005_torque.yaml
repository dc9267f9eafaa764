# li_chen_2005_torque: Li & Chen 2005 with the paper's own tracking controller. Same
# problem as li_chen_2005.yaml (the paper's 4 m run at scale 0.25: obstacles at (1, 0.25),
# (2, 0.5), (3, -0.3), goal at x = 4), but the leader's wheels take torques (drive: torque,
# velocity motors off) and it tracks the PSO quintic with the adaptive two-layer NN controller
# of the paper's eqs. (1)-(2) (stack path_follower_nn; docs/torque_nn.md). It carries a payload
# (+50 % mass and yaw inertia) and a bounded wheel-torque disturbance (a constant drag plus
# seeded noise) that the controller does not know about. The follower keeps its slot 0.15 m
# behind on ordinary velocity motors. Both run on wheel odometry. Swap the leader's stack for
# path_follower_pd to see the no-learning baseline lag behind its reference.
name: li_chen_2005_torque
description: Li & Chen 2005 leader tracks the PSO quintic with the adaptive NN on torque-driven wheels
seed: 2
sim: {physics_hz: 240, control_hz: 20, duration_s: 40, stop: leader_at_goal}
arena: {size: [1.6, 1.0], walls: true}
goal: {position: [0.5, 0.0], tolerance: 0.03}
obstacles:
  - {shape: cylinder, center: [-0.25, 0.0625], radius: 0.05}
  - {shape: cylinder, center: [0.0, 0.125], radius: 0.05}
  - {shape: cylinder, center: [0.25, -0.075], radius: 0.05}
robots:
  - name: leader
    role: leader
    pose: [-0.5, 0.0, 0.0]
    drive: torque
    payload: {mass_kg: 0.075, inertia_kgm2: 5.2e-5}
    disturbance:
      - {kind: constant, left_nm: 0.0006, right_nm: 0.0002}
      - {kind: noise, left_nm: 0.0003, right_nm: 0.0003, hold_s: 0.25}
  - {name: f1, role: follower, pose: [-0.65, 0.0, 0.0]}
formation: {type: leader_follower, offsets: {f1: [-0.15, 0.0]}}
agents:
  leader:
    stack: path_follower_nn
    estimator: odometry
    obstacles: [[-0.25, 0.0625], [0.0, 0.125], [0.25, -0.075]]
    scale: 0.25
    speed_mps: 0.06
  follower: {stack: formation_follower, estimator: odometry, avoid_gain: 0.0}
