name: quadrotor_circle_wind
description: >
  Two 1.5 kg quadrotors with the cascaded PID: the leader flies a 15 m circle at 3 m/s and 10 m
  altitude in a 3 m/s wind with 1.5 m/s sinusoidal gusts; the wingman holds a slot 4 m behind
  and a breathing 3 +- 1 m to the left (an expression of t), from the leader's state over a
  complete graph with 20 ms delay. A mast stands inside the circle; passing it is logged as an
  encounter.
seed: 7
duration: 60.0
environment:
  wind: {velocity: [3.0, 0.0, 0.0], gust_amplitude: [1.5, 0.5, 0.0], gust_period: 6.0}

reference: {type: circle, center: [0.0, 0.0, 10.0], radius: 15.0, speed: 3.0}

vehicles:
  lead:
    model: quadrotor
    keyframe: hover
    initial: {pos: [15.0, 0.0, 10.0], rpy_deg: [0, 0, 90]}
    controller: {type: quadrotor_pid, rate: 250}
    sensors: {position_noise: 0.03, velocity_noise: 0.02}
    radius: 0.3
  wing:
    model: quadrotor
    keyframe: hover
    initial: {pos: [12.0, -6.0, 10.0], rpy_deg: [0, 0, 90]}
    controller: {type: quadrotor_pid, rate: 250}
    sensors: {position_noise: 0.03, velocity_noise: 0.02}
    radius: 0.3

formation:
  leader: lead
  frame: leader_heading
  tolerance: 1.0
  offsets:
    wing: [-4.0, "3.0 + 1.0*sin(0.5*t)", 0.0]

obstacles:
  - {name: mast, type: cylinder, pos: [0.0, 8.0, 0.0], radius: 0.5, height: 14.0,
     detection_radius: 6.0, safety_radius: 1.0}

communication: {topology: complete, delay: 0.02}

checks:
  - {name: "leader on its circle within 0.8 m after 10 s", metric: tracking_error,
     vehicles: [lead], after: 10.0, statistic: max, below: 0.8}
  - {name: "wingman within 1.5 m of its moving slot after 15 s", metric: formation_error,
     vehicles: followers, after: 15.0, statistic: max, below: 1.5}
  - {name: "the pair keeps 1.5 m apart", metric: separation, statistic: min, above: 1.5}
  - {name: "altitude held above 9 m", metric: altitude, after: 5.0, statistic: min, above: 9.0}
