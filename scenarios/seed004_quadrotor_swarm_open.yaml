extends: seed004_quadrotor_swarm.yaml
name: seed004_quadrotor_swarm_open
description: >
  Seed 004, scenario 1: seed004_quadrotor_swarm without the pillars (formation tracking from
  arbitrary attitudes and positions, no obstacle). Results: docs/seed004.md.
duration: 40.0
obstacles: []
formation: {evaluate_after: 10.0}
checks:
  - {name: "paper: attitude errors small within 8 s (below 0.05 rad)", metric: signal,
     signal: attitude_error, vehicles: all, after: 8.0, statistic: max, below: 0.05}
  - {name: "paper: formation consensus within 4 s (within 0.5 m)", metric: formation_error,
     vehicles: followers, after: 4.0, statistic: max, below: 0.5}
  - {name: "paper: no collision between drones", metric: separation, vehicles: all,
     statistic: min, above: 0.0}
