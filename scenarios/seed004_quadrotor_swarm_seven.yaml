name: seed004_quadrotor_swarm_seven
description: >
  Seed 004, scenario 3: a leader and six followers in another shape (a hexagon around the
  leader, 5 m across) through four pillars along the course; the follower graph is a ring
  f1-f2-f3-f4-f5-f6-f1 with f1 and f4 hearing the leader. Law, sensing and values as in
  seed004_quadrotor_swarm. Results: docs/seed004.md.
seed: 4
duration: 80.0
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
    initial: {pos: [-2.0, 7.5, 9.0], rpy_deg: [-40.0, 10.0, -120.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, leader_gain: 1.0, offset: &o1 [0.0, 5.0, 0.0]}}
  f2:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-7.0, 4.0, 11.0], rpy_deg: [20.0, 45.0, 170.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, offset: &o2 [-4.33, 2.5, 0.0]}}
  f3:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-6.5, -5.5, 10.0], rpy_deg: [-15.0, -35.0, 20.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, offset: &o3 [-4.33, -2.5, 0.0]}}
  f4:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-2.5, -8.0, 10.0], rpy_deg: [45.0, 30.0, -60.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, leader_gain: 1.0, offset: &o4 [-0.0, -5.0, 0.0]}}
  f5:
    model: quadrotor
    keyframe: hover
    initial: {pos: [1.5, -5.5, 10.0], rpy_deg: [10.0, -45.0, 90.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, offset: &o5 [4.33, -2.5, 0.0]}}
  f6:
    model: quadrotor
    keyframe: hover
    initial: {pos: [1.5, 5.0, 10.5], rpy_deg: [-30.0, 25.0, 0.0]}
    radius: 0.3
    proximity: {range: 6.0}
    controller: {type: pigeon_swarm, rate: 250, params: {leader: leader, offset: &o6 [4.33, 2.5, 0.0]}}

formation:
  leader: leader
  frame: world
  tolerance: 0.5
  evaluate_after: 70.0
  offsets: {f1: *o1, f2: *o2, f3: *o3, f4: *o4, f5: *o5, f6: *o6}

obstacles:
  - {name: pillar1, type: cylinder, pos: [40.0, 1.0, 0.0], radius: 1.5, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}
  - {name: pillar2, type: cylinder, pos: [58.0, -2.0, 0.0], radius: 1.2, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}
  - {name: pillar3, type: cylinder, pos: [74.0, 3.0, 0.0], radius: 1.5, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}
  - {name: pillar4, type: cylinder, pos: [90.0, -0.5, 0.0], radius: 1.0, height: 30.0,
     detection_radius: 4.0, safety_radius: 0.5}

communication:
  topology: edges
  edges: [[leader, f1], [leader, f4],
          [f1, f2], [f2, f1], [f2, f3], [f3, f2], [f3, f4], [f4, f3], [f4, f5], [f5, f4],
          [f5, f6], [f6, f5], [f6, f1], [f1, f6]]

recording: {rate: 20.0}

checks:
  - {name: "paper: attitude errors small within 8 s (below 0.05 rad)", metric: signal,
     signal: attitude_error, vehicles: all, after: 8.0, before: 11.0, statistic: max, below: 0.05}
  - {name: "paper: formation consensus within 4 s (within 0.5 m, before the obstacles)",
     metric: formation_error, vehicles: followers, after: 4.0, before: 15.0, statistic: max, below: 0.5}
  - {name: "paper: the formation re-forms after the obstacles (within 0.5 m from 70 s)",
     metric: formation_error, vehicles: followers, after: 70.0, statistic: max, below: 0.5}
  - {name: "paper: no collision between drones", metric: separation, vehicles: all,
     statistic: min, above: 0.0}
  - {name: "paper: no collision with the obstacles", metric: obstacle_clearance, vehicles: all,
     statistic: min, above: 0.0}
