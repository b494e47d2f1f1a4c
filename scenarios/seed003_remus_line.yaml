name: seed003_remus_line
description: >
  Seed 003, case 1 (straight line): a REMUS 100 leader (Prestero's model, 6 DOF, neutrally
  buoyant at 10 m) tracks the reference u = 2 m/s, r = 0, heading pi/4 from (0, 0); two REMUS
  followers keep 5 m abreast of it (a side-by-side queue) from its actual state, heard over an
  acoustic star link (0.1 s plus range / 1500 m/s, 0.5 s modem slots, 5 % loss). Every vehicle
  runs backstepping on the cascade with its nonlinear disturbance observer (the paper's
  equations and gains were lost: the published design its words describe, with an approach
  angle (lookahead 10 m) without which the sway error cannot converge on a straight line;
  controllers/cascade_backstepping.py); the planar law steers with the rudder, a depth hold uses
  the stern planes. The paper's initial states; constant plus sinusoidal surge-force and
  yaw-moment disturbances (values OWN). Prestero's propeller is raised to 3000 rpm (his REMUS
  makes 1.54 m/s at 1500 rpm: 2 m/s needs about 1950 rpm, the followers' catch-up at up to
  3 m/s about 2900 rpm), as seed 002 raises it. Results: docs/seed003.md.
seed: 3
duration: 100.0
physics: {timestep: 0.01}
environment: {water_density: 1030.0}

reference: {type: segments, start: [0.0, 0.0, -10.0], heading_deg: 45.0, segments: [{speed: 2.0}]}

vehicles:
  leader:
    model: remus100
    initial: {pos: [-3.0, 3.0, -10.0], rpy_deg: [0, 0, 0], vel_body: [0.5, 0, 0]}
    overrides: &remus {displaced_volume: 0.029591, prop.ctrlrange: [-314.16, 314.16]}
    radius: 1.0
    controller:
      type: cascade_backstepping
      rate: 20
      params: &gains {depth: 10.0, lookahead: 10.0}
  follower1:
    model: remus100
    initial: {pos: [0.0, -5.0, -10.0]}
    overrides: *remus
    radius: 1.0
    controller:
      type: cascade_backstepping
      rate: 20
      params: {<<: *gains, leader: leader, offset: [0.0, -5.0]}
  follower2:
    model: remus100
    initial: {pos: [-5.0, 5.0, -10.0]}
    overrides: *remus
    radius: 1.0
    controller:
      type: cascade_backstepping
      rate: 20
      params: {<<: *gains, leader: leader, offset: [0.0, 5.0]}

formation:
  leader: leader
  frame: leader_heading
  tolerance: 0.6
  evaluate_after: 40.0
  offsets: {follower1: [0.0, -5.0, 0.0], follower2: [0.0, 5.0, 0.0]}

communication: {topology: star, hub: leader, directed: true, delay: 0.1, sound_speed: 1500.0,
                interval: 0.5, loss: 0.05}

disturbances:
  - {type: constant, vehicles: all, force: [2.0, 0.0, 0.0], torque: [0.0, 0.0, 0.5]}
  - {type: sinusoidal, vehicles: all, force: [2.0, 0.0, 0.0], torque: [0.0, 0.0, 0.5], period: 12.566}

recording: {rate: 10.0}

checks:
  - {name: "paper: formation errors converge within about 20 s (below 0.6 m from 30 s on)",
     metric: formation_error, vehicles: followers, after: 30.0, statistic: max, below: 0.6}
  - {name: "the leader tracks its reference within 0.5 m from 20 s on", metric: tracking_error,
     vehicles: [leader], after: 20.0, statistic: max, below: 0.5}
  - {name: "paper: no instability (depth held within 1 m of 10 m)", metric: depth, vehicles: all,
     after: 10.0, statistic: max, below: 11.0}
