name: remus_pair_seamount
description: >
  Two REMUS 100 AUVs (Prestero's model) at 40 m depth in a depth-varying current: the leader
  follows waypoints past a seamount at 1.5 m/s with the LOS + PID baseline (speed, heading,
  depth); the follower keeps a slot 12 m behind and 8 m to starboard, with its offset slowly
  breathing, heard over an acoustic link with 0.5 s delay and 5 % loss. The baseline does not
  avoid obstacles: the path passes the seamount's flank, and the run logs the encounter.
seed: 3
duration: 200.0
environment:
  water_density: 1030.0
  seabed_depth: 120.0
  current:
    depths: [0.0, 60.0, 120.0]
    velocities: [[0.15, 0.05, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.0]]

reference:
  type: waypoints
  speed: 1.5
  points: [[0.0, 0.0, -40.0], [150.0, 0.0, -40.0], [250.0, 80.0, -35.0], [300.0, 80.0, -35.0]]

vehicles:
  leader:
    model: remus100
    initial: {pos: [0.0, 0.0, -40.0], vel_body: [1.5, 0.0, 0.0]}
    overrides: {displaced_volume: 0.029591}   # neutral: B = W = 299 N at 1030 kg/m^3
    controller: {type: auv_los_pid, rate: 10}
    sensors: {position_noise: 0.5, velocity_noise: 0.05, attitude_noise_deg: 0.5}
  follower:
    model: remus100
    initial: {pos: [-15.0, -10.0, -42.0], vel_body: [1.5, 0.0, 0.0]}
    overrides: {displaced_volume: 0.029591}
    controller: {type: auv_los_pid, rate: 10, params: {u_max: 2.0}}
    sensors: {position_noise: 0.5, velocity_noise: 0.05, attitude_noise_deg: 0.5}

formation:
  leader: leader
  frame: leader_heading
  tolerance: 3.0
  offsets:
    follower: [-12.0, "-8.0 - 2.0*sin(0.02*t)", 0.0]

obstacles:
  - {name: seamount, type: seamount, center: [175.0, -30.0], height: 95.0, radius: 60.0,
     base_depth: 120.0, detection_radius: 30.0, safety_radius: 5.0}

communication: {topology: edges, edges: [[leader, follower]], delay: 0.5, loss: 0.05}

recording: {rate: 10.0}

checks:
  - {name: "leader within 5 m of its path after 20 s", metric: tracking_error, vehicles: [leader],
     after: 20.0, statistic: max, below: 5.0}
  - {name: "follower within 3 m of its slot on the first straight leg", metric: formation_error,
     vehicles: followers, after: 60.0, before: 100.0, statistic: max, below: 3.0}
  - {name: "follower within 12 m of its slot through the turns", metric: formation_error,
     vehicles: followers, after: 40.0, statistic: max, below: 12.0}
  - {name: "both keep 10 m off the seamount", metric: obstacle_clearance, obstacle: seamount,
     statistic: min, above: 10.0}
  - {name: "never deeper than 50 m", metric: depth, statistic: max, below: 50.0}
