name: default
description: >
  A quadrotor flies a straight line east at 20 m and 1.5 m/s, flown by the cascaded PID; three
  50 kg USVs keep a wedge behind it with LOS guidance + PID speed/heading, each steering for its
  slot computed from the drone's state as heard over a star link (50 ms delay, 2 % loss). The
  baselines every paper's controller is compared against.
seed: 1
duration: 90.0
physics: {timestep: 0.002, integrator: implicitfast}
environment:
  water_density: 1025.0
  current: {velocity: [0.0, 0.1, 0.0]}
  wind: {velocity: [1.0, 0.0, 0.0]}

reference: {type: line, start: [0.0, 0.0, 20.0], heading_deg: 0.0, speed: 1.5}

vehicles:
  uav:
    model: quadrotor
    keyframe: hover
    initial: {pos: [0.0, 0.0, 20.0]}
    controller: {type: quadrotor_pid, rate: 250}
    sensors: {position_noise: 0.05, velocity_noise: 0.02, attitude_noise_deg: 0.2}
    radius: 0.3
  usv1:
    model: usv
    initial: {pos: [-14.0, 12.0, null], rpy_deg: [0, 0, 10]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.5}
    radius: 1.1
  usv2:
    model: usv
    initial: {pos: [-16.0, -6.0, null], rpy_deg: [0, 0, -15]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.5}
    radius: 1.1
  usv3:
    model: usv
    initial: {pos: [-30.0, 2.0, null]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.1, velocity_noise: 0.05, attitude_noise_deg: 0.5}
    radius: 1.1

formation:
  leader: uav
  frame: leader_heading
  source: state
  tolerance: 1.5
  evaluate_after: 45.0
  offsets:
    usv1: [-10.0, 8.0, 0.0]
    usv2: [-10.0, -8.0, 0.0]
    usv3: [-20.0, 0.0, 0.0]

communication: {topology: star, hub: uav, directed: true, delay: 0.05, loss: 0.02}

recording: {rate: 20.0}

checks:
  - {name: "every USV within 1.5 m of its slot after 45 s", metric: formation_error,
     vehicles: followers, after: 45.0, statistic: max, below: 1.5}
  - {name: "drone tracks its line within 0.5 m after 10 s", metric: tracking_error,
     vehicles: [uav], after: 10.0, statistic: max, below: 0.5}
  - {name: "vehicles keep 2 m apart", metric: separation, vehicles: all, statistic: min,
     above: 2.0}
