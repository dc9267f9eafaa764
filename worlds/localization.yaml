# localization: Cosson et al. 2021 §II (DIS localization world). One e-puck drives a fixed 60 s route of
# straight runs, in-place turns and arcs with open-loop timed commands (route legs), so every
# estimator sees the same motion. It rests for the first 2 s, where the accelerometer
# estimators measure their bias. The localization_probe stack keeps its observations, so
# scripts/study_localization.py replays the same readings through all five estimators and the
# paper's grid search. The pose the run reports is the EKF's (encoders + 1 Hz GPS).
# Faults model what pybullet's rigid wheel contacts do not produce but a real e-puck has: the
# right wheel slips (reads 4 % too much) on the first turn and the left one (3 % too little) on
# the arc, and the accelerometer bias drifts slowly. Remove `slip` and `bias_drift` to compare.
name: localization
description: one e-puck drives a fixed 60 s route; five localization techniques compared
seed: 3
sim: {physics_hz: 240, control_hz: 20, duration_s: 60, stop: duration}
arena: {size: [2.0, 2.0], walls: true}
robots:
  - {name: epuck, role: solo, pose: [-0.6, -0.6, 0.0]}
agents:
  solo:
    stack: localization_probe
    estimator: ekf_encoders_gps
    legs:
      - {duration_s: 2.0}                                    # rest: accelerometer bias
      - {duration_s: 8.0, v_mps: 0.1}                        # east 0.8 m
      - {duration_s: 2.0, omega_radps: 0.7853981633974483}   # turn left 90° in place
      - {duration_s: 8.0, v_mps: 0.1}                        # north 0.8 m
      - {duration_s: 4.0, v_mps: 0.06, omega_radps: 0.39269908169744}  # arc left 90°
      - {duration_s: 6.0, v_mps: 0.1}                        # west 0.6 m
      - {duration_s: 4.0, omega_radps: -0.7853981633974483}  # turn right 180° in place
      - {duration_s: 6.0, v_mps: 0.08}                       # east 0.48 m
      - {duration_s: 6.0, v_mps: 0.06, omega_radps: -0.35}   # arc right 120°
      - {duration_s: 8.0, v_mps: 0.1}                        # south-west 0.8 m
      - {duration_s: 2.0, omega_radps: 0.7853981633974483}   # turn left 90° in place
      - {duration_s: 4.0, v_mps: 0.1}                        # 0.4 m
sensors:
  solo:
    ring: null
    ir: null
    encoders:
      ticks_per_rev: 1000
      slip:
        - {wheel: right, factor: 1.04, start_s: 10.0, end_s: 12.0}
        - {wheel: left, factor: 0.97, start_s: 20.0, end_s: 24.0}
    accelerometer: {noise_std: 0.01, bias: [0.01, 0.0], bias_drift: [0.0005, 0.0]}
    gps: {rate_hz: 1.0, noise_std: 0.01}
