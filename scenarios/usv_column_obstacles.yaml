name: usv_column_obstacles
description: >
  Three 50 kg USVs in a column (12 m spacing) behind a virtual leader on waypoints that turn
  between two buoys and past a pier, with wave-like sinusoidal surge/sway/yaw forces and random
  gusts on every hull, and a 0.2 m/s cross current. The followers steer for slots on the
  reference path itself (formation frame 'path': 12 and 24 m of arc behind the virtual leader),
  each with the LOS + PID baseline.
seed: 11
duration: 120.0
environment:
  current: {velocity: [0.0, 0.2, 0.0]}

reference:
  type: waypoints
  speed: 1.2
  points: [[0.0, 0.0, 0.0], [60.0, 0.0, 0.0], [90.0, 30.0, 0.0], [160.0, 30.0, 0.0]]

vehicles:
  lead:
    model: usv
    initial: {pos: [0.0, 0.0, null]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.1}
    radius: 1.1
  usv2:
    model: usv
    initial: {pos: [-12.0, 3.0, null]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.1}
    radius: 1.1
  usv3:
    model: usv
    initial: {pos: [-24.0, -3.0, null]}
    controller: {type: usv_los_pid, rate: 20}
    sensors: {position_noise: 0.1}
    radius: 1.1

formation:
  leader: lead
  source: reference
  frame: path
  tolerance: 2.0
  offsets:
    usv2: [-12.0, 0.0, 0.0]
    usv3: [-24.0, 0.0, 0.0]

obstacles:
  - {name: buoy_north, type: cylinder, pos: [68.0, 22.0, -1.0], radius: 0.6, height: 2.0,
     detection_radius: 8.0, safety_radius: 2.0}
  - {name: buoy_south, type: cylinder, pos: [80.0, 8.0, -1.0], radius: 0.6, height: 2.0,
     detection_radius: 8.0, safety_radius: 2.0}
  - {name: pier, type: box, pos: [125.0, 42.0, 0.0], size: [30.0, 4.0, 3.0],
     detection_radius: 10.0, safety_radius: 3.0}

disturbances:
  - {type: sinusoidal, vehicles: all, frame: body, force: [15.0, 25.0, 0.0],
     torque: [0.0, 0.0, 6.0], period: 4.0}
  - {type: random, vehicles: all, frame: world, force: [10.0, 10.0, 0.0], interval: 2.0,
     distribution: normal}

communication: {topology: chain, order: [lead, usv2, usv3], delay: 0.1}

checks:
  - {name: "lead within 5 m of its path after 20 s (corner cutting included)",
     metric: tracking_error, vehicles: [lead], after: 20.0, statistic: max, below: 5.0}
  - {name: "followers within 5 m of their slots after 40 s", metric: formation_error,
     vehicles: followers, after: 40.0, statistic: max, below: 5.0}
  - {name: "no hull closer than 3 m to an obstacle", metric: obstacle_clearance, statistic: min,
     above: 3.0}
  - {name: "hulls keep 4 m apart", metric: separation, statistic: min, above: 4.0}
