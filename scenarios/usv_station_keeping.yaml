name: usv_station_keeping
description: >
  One Otter-class USV holds station at the origin, heading east, in a 0.3 m/s current setting
  north-east; it starts 8 m south-west of the point, at rest. The learning task of
  swarm_sim/UsvStation-v0 (docs/learning.md); with its LOS/PID controller it is the baseline.
seed: 0
duration: 60.0
environment:
  current: {velocity: [0.2, 0.2, 0.0]}
vehicles:
  usv1:
    model: usv
    initial: {pos: [-6.0, -5.0, null], rpy_deg: [0, 0, 30]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.05, velocity_noise: 0.02, attitude_noise_deg: 0.2}
    radius: 1.1
    reference: {type: point, position: [0.0, 0.0, 0.0], heading_deg: 0.0}
checks:
  - {name: "within 2 m of the point after 40 s", metric: tracking_error, vehicles: [usv1],
     after: 40.0, statistic: max, below: 2.0}
