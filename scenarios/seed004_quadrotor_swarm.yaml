name: seed004_quadrotor_swarm
description: >
  Seed 004, scenarios 1-2: a leader and five follower quadrotors (1.5 kg PX4 Iris, rotor speeds
  with the motors' lag and limits) from arbitrary attitudes (roll and pitch within +-45 deg, any
  yaw) and scattered positions; the leader flies a reference line at 10 m and 2 m/s through two
  vertical cylinders that block it; the followers keep a wedge around it. Every drone runs the
  reconstructed ACSL (quaternion tracking through an adaptive command rate and an auxiliary rate
  error), the followers the terminal sliding-mode formation law on lumped errors over an
  undirected graph f1-f2, f1-f3, f2-f4, f3-f5, f4-f5 with f1 and f2 hearing the leader, and the
  pigeon-hierarchy avoidance (the leader pushed by obstacles only, followers by obstacles and
  neighbours) from a proximity sensor (6 m). The paper's numbers were lost: every value is OWN
  (controllers/pigeon_swarm.py). Results: docs/seed004.md.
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
    controller: {type: pigeon_swarm, rate: 250, params: {role: leader}}
  f1:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-2.0, 6.0, 9.0], rpy_deg: [-40.0, 10.0, -120.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, leader_gain: 1.0, offset: &o1 [-4.0, 4.0, 0.0]}}
  f2:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-6.0, -2.0, 11.0], rpy_deg: [20.0, 45.0, 170.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, leader_gain: 1.0, offset: &o2 [-4.0, -4.0, 0.0]}}
  f3:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-10.0, 10.0, 10.0], rpy_deg: [-15.0, -35.0, 20.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, offset: &o3 [-8.0, 8.0, 0.0]}}
  f4:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-5.0, -9.0, 10.0], rpy_deg: [45.0, 30.0, -60.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, offset: &o4 [-8.0, -8.0, 0.0]}}
  f5:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-14.0, 3.0, 10.0], rpy_deg: [10.0, -45.0, 90.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, offset: &o5 [-12.0, 0.0, 0.0]}}

formation:
  leader: leader
  frame: world
  tolerance: 0.5
  evaluate_after: 60.0
  offsets: {f1: *o1, f2: *o2, f3: *o3, f4: *o4, f5: *o5}

obstacles:
  - {name: pillar1, type: cylinder, pos: [40.0, 0.5, 0.0], radius: 1.5, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}
  - {name: pillar2, type: cylinder, pos: [70.0, -1.0, 0.0], radius: 1.5, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}

communication:
  topology: edges
  edges: [[leader, f1], [leader, f2],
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
