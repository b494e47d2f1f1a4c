extends: seed004_quadrotor_swarm.yaml
name: seed004_quadrotor_swarm_ci
description: >
  The CI variant of seed004_quadrotor_swarm: the same swarm, law and values past the first
  pillar only, 45 s (tests/test_seed004.py). Results of the full runs: docs/seed004.md.
duration: 45.0
obstacles:
  - {name: pillar1, type: cylinder, pos: [40.0, 0.5, 0.0], radius: 1.5, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}
formation: {evaluate_after: 40.0}
checks:
  - {name: "paper: attitude errors small within 8 s (below 0.05 rad)", metric: signal,
     signal: attitude_error, vehicles: all, after: 8.0, before: 11.0, statistic: max, below: 0.05}
  - {name: "paper: formation consensus within 4 s (within 0.5 m, before the obstacle)",
     metric: formation_error, vehicles: followers, after: 4.0, before: 15.0, statistic: max, below: 0.5}
  - {name: "paper: the formation re-forms after the obstacle (within 0.5 m from 40 s)",
     metric: formation_error, vehicles: followers, after: 40.0, statistic: max, below: 0.5}
  - {name: "paper: no collision between drones", metric: separation, vehicles: all,
     statistic: min, above: 0.0}
  - {name: "paper: no collision with the obstacle", metric: obstacle_clearance, vehicles: all,
     statistic: min, above: 0.0}
