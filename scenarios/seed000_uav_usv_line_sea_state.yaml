name: seed000_uav_usv_line_sea_state
description: >
  Seed 000 in MuJoCo, sea-state variant of the disturbed case (the paper's adaptive fixed-time
  controller): the synthetic "wave-like" sinusoidal hull forces and random normal forces are
  replaced by a real sea and wind: a JONSWAP sea (Hs 0.5 m, Tp 4 s, travelling north-east,
  cos-2s spreading s = 4, 24 components; waves pressure on the hull meshes, orbital velocity,
  diffraction), a 6 m/s wind with 2 m/s gusts on the drone and on the hulls (Fossen's wind
  loads), the same 0.2/0.1 m/s current, GPS-like sensor noise, a star link with 0.1 s delay and
  2 % loss, and the 200 m radius arc. Results: docs/seed000.md.
seed: 0
duration: 150.0
environment:
  water_density: 1025.0
  current: {velocity: [0.2, 0.1, 0.0]}
  wind: {velocity: [6.0, 0.0, 0.0], gust_amplitude: [2.0, 1.5, 0.0], gust_period: 7.0}
  waves: {spectrum: jonswap, significant_height: 0.5, peak_period: 4.0, heading_deg: 45.0,
          spreading: 4.0}

effects: {waves: true, hull_wind: true}

reference: {type: circle, center: [0.0, 200.0, 20.0], radius: 200.0, speed: 1.5,
            phase_deg: -90.0}

vehicles:
  uav:
    model: quadrotor
    keyframe: hover
    initial: {pos: [0.0, 0.0, 20.0]}
    controller: {type: quadrotor_pid, rate: 250, params: {output: rotor_speeds}}
    radius: 0.3
  usv1:
    model: usv
    initial: {pos: [-17.0, 4.0, null]}
    controller:
      type: adaptive_fixed_time
      rate: 10
      params: {leader: uav, d: 10.0, beta_i_deg: 90.0}
    sensors: {position_noise: 0.1, velocity_noise: 0.03, attitude_noise_deg: 0.3}
    radius: 1.1
  usv2:
    model: usv
    initial: {pos: [-31.0, -3.0, null]}
    controller:
      type: adaptive_fixed_time
      rate: 10
      params: {leader: uav, d: 20.0, beta_i_deg: 90.0}
    sensors: {position_noise: 0.1, velocity_noise: 0.03, attitude_noise_deg: 0.3}
    radius: 1.1
  usv3:
    model: usv
    initial: {pos: [-38.0, 5.0, null]}
    controller:
      type: adaptive_fixed_time
      rate: 10
      params: {leader: uav, d: 30.0, beta_i_deg: 90.0}
    sensors: {position_noise: 0.1, velocity_noise: 0.03, attitude_noise_deg: 0.3}
    radius: 1.1
  usv4:
    model: usv
    initial: {pos: [-52.0, -4.0, null]}
    controller:
      type: adaptive_fixed_time
      rate: 10
      params: {leader: uav, d: 40.0, beta_i_deg: 90.0}
    sensors: {position_noise: 0.1, velocity_noise: 0.03, attitude_noise_deg: 0.3}
    radius: 1.1

formation:
  leader: uav
  frame: leader_heading
  tolerance: 1.0
  evaluate_after: 20.0
  offsets:
    usv1: [-10.0, 0.0, 0.0]
    usv2: [-20.0, 0.0, 0.0]
    usv3: [-30.0, 0.0, 0.0]
    usv4: [-40.0, 0.0, 0.0]

communication: {topology: star, hub: uav, directed: true, delay: 0.1, loss: 0.02}

recording: {rate: 10.0}

checks:
  - {name: "paper: every USV within 1 m of its virtual leader from 20 s on", metric: formation_error,
     vehicles: followers, after: 20.0, statistic: max, below: 1.0}
  - {name: "the drone holds 20 m", metric: altitude, vehicles: [uav], after: 5.0, statistic: min,
     above: 19.5}
  - {name: "no two vehicles closer than 3 m", metric: separation, statistic: min, above: 3.0}
