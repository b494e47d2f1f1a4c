name: seed004_quadrotor_swarm_baseline
description: >
  Seed 004's baseline on the course of seed004_quadrotor_swarm: every drone flies the cascaded
  PID (rotor speeds from its own mixer) to its slot, taken from the leader's state as heard
  (every follower hears the leader here: a plain slot follower needs it), with a plain potential
  field on top: the same obstacle and neighbour potentials for leader and followers, no
  hierarchy. Same drones, initial states, pillars and checks. Results: docs/seed004.md.
seed: 4
duration: 70.0
physics: {timestep: 0.002}

reference: {type: line, start: [0.0, 0.0, 10.0], heading_deg: 0.0, speed: 2.0}

vehicles:
  leader:
    model: quadrotor
    keyframe: hover
    initial: {pos: [0.0, 0.0, 10.0], rpy_deg: [30.0, -20.0, 60.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: quadrotor_pid_potential, rate: 250}
  f1:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-2.0, 6.0, 9.0], rpy_deg: [-40.0, 10.0, -120.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: quadrotor_pid_potential, rate: 250}
  f2:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-6.0, -2.0, 11.0], rpy_deg: [20.0, 45.0, 170.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: quadrotor_pid_potential, rate: 250}
  f3:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-10.0, 10.0, 10.0], rpy_deg: [-15.0, -35.0, 20.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: quadrotor_pid_potential, rate: 250}
  f4:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-5.0, -9.0, 10.0], rpy_deg: [45.0, 30.0, -60.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: quadrotor_pid_potential, rate: 250}
  f5:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-14.0, 3.0, 10.0], rpy_deg: [10.0, -45.0, 90.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: quadrotor_pid_potential, rate: 250}

formation:
  leader: leader
  frame: world
  tolerance: 0.5
  evaluate_after: 60.0
  offsets: {f1: [-4.0, 4.0, 0.0], f2: [-4.0, -4.0, 0.0], f3: [-8.0, 8.0, 0.0],
            f4: [-8.0, -8.0, 0.0], f5: [-12.0, 0.0, 0.0]}

obstacles:
  - {name: pillar1, type: cylinder, pos: [40.0, 0.5, 0.0], radius: 1.5, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}
  - {name: pillar2, type: cylinder, pos: [70.0, -1.0, 0.0], radius: 1.5, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}

communication:
  topology: edges
  edges: [[leader, f1], [leader, f2], [leader, f3], [leader, f4], [leader, f5],
          [f1, f2], [f2, f1], [f1, f3], [f3, f1], [f2, f4], [f4, f2], [f3, f5], [f5, f3],
          [f4, f5], [f5, f4]]

recording: {rate: 20.0}

checks:
  - {name: "paper: attitude errors small within 8 s (below 0.05 rad)", metric: signal,
     signal: attitude_error, vehicles: all, after: 8.0, before: 11.0, statistic: max, below: 0.05}
  - {name: "paper: formation consensus within 4 s (within 0.5 m, before the obstacles)",
     metric: formation_error, vehicles: followers, after: 4.0, before: 15.0, statistic: max, below: 0.5}
  - {name: "paper: the formation re-forms after the obstacles (within 0.5 m from 60 s)",
     metric: formation_error, vehicles: followers, after: 60.0, statistic: max, below: 0.5}
  - {name: "paper: no collision between drones", metric: separation, vehicles: all,
     statistic: min, above: 0.0}
  - {name: "paper: no collision with the obstacles", metric: obstacle_clearance, vehicles: all,
     statistic: min, above: 0.0}
