# pso_simplified_flocking: the simplified flocking world the seed paper tunes the Reynolds
# weights and thresholds and the migration weight in ("pso_world_simplified_flocking", section
# V-3): five e-pucks, no obstacles, 30 s; the fitness is the flocking metric in results.json
# (team.flocking.flock.mean). Parameters to tune: agents.flocker.cohesion_weight,
# cohesion_threshold_m, separation_weight, separation_threshold_m, migration_weight.
name: pso_simplified_flocking
description: five flockers migrate in free space (tuning world for the flocking weights)
seed: 0
sim: {physics_hz: 240, control_hz: 20, duration_s: 30, stop: duration}
arena: {size: [4.0, 1.6], walls: true}
goal: {position: [1.3, 0.0], tolerance: 0.2}
robots:
  - {name: f0, role: flocker, pose: [-1.4, 0.0, 0.0]}
  - {name: f1, role: flocker, pose: [-1.55, -0.15, 0.3]}
  - {name: f2, role: flocker, pose: [-1.55, 0.15, -0.3]}
  - {name: f3, role: flocker, pose: [-1.7, -0.3, 0.5]}
  - {name: f4, role: flocker, pose: [-1.7, 0.3, -0.5]}
formation:
  teams:
    - {name: flock, members: [f0, f1, f2, f3, f4], flock_spacing_m: 0.2}
agents:
  # the paper's plain laws (our robustness rules, on by default, switched off: docs/swarm.md)
  flocker: {stack: flocking, migration_weight: 0.03, boost_radius_m: 2.0, escape_intensity: 0}
sensors:
  flocker: {ring: null, range_bearing: {}}
