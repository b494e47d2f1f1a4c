name: mission_search
description: >
  A cross-domain search of a 900 m x 900 m area (docs/mission.md): a drone at 60 m leads three
  USVs along a survey pattern (a lawnmower of 150 m legs, reached from the launch point), looking
  with a downward camera for targets on the water; the middle USV is the acoustic hub of three
  REMUS 100 sweeping the seabed 25 m above it in a school abreast (50 m apart) with downward
  multibeams, over a seamount that rises above their depth on the fourth leg (the forward-looking
  sonar and the virtual-school potential lift them over it, to the surface: docs/mission.md).
  Four targets float and four lie on the seabed, drawn from the seed. Contacts go to the hub over
  a radio star (the drone and the boats) and an acoustic star (the hub and the AUVs: 2-s modem
  slots, 10 % loss); a 0.15 m/s current, 4 m/s wind with gusts, navigation noise. Checks: every
  target found, coverage, no collision, the formations' errors bounded outside the seamount's legs.
seed: 17
duration: 4060.0

environment:
  water_density: 1025.0
  seabed_depth: 70.0
  current: {velocity: [0.12, 0.09, 0.0]}
  wind: {velocity: [4.0, 1.0, 0.0], gust_amplitude: [1.5, 1.0, 0.0], gust_period: 9.0}

# the drone's path, which the boats follow in formation and the AUVs in parallel below
reference: {type: survey, pattern: lawnmower, area: [[-450.0, -450.0], [450.0, 450.0]], spacing: 150.0,
            speed: 1.5, z: 60.0, launch: [-560.0, -520.0], hold: 20.0}

vehicles:
  uav:
    model: quadrotor
    keyframe: hover
    initial: {pos: [-560.0, -520.0, 60.0], rpy_deg: [0, 0, 51]}
    controller: {type: quadrotor_pid, rate: 250, params: {output: rotor_speeds}}
    sensors: {position_noise: 0.3, velocity_noise: 0.05, attitude_noise_deg: 0.2}
    radius: 0.3
    camera: {fov_deg: [100.0, 80.0], rate: 1.0, p_max: 0.9, range_50: 70.0, exponent: 4.0,
             false_alarms: 0.05, position_noise: 1.0, confirm_detections: 3, confirm_radius: 6.0,
             confirm_window: 30.0}
  usv1:
    model: usv
    initial: {pos: [-594.4, -530.7, null], rpy_deg: [0, 0, 51]}  # in its slot
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.3, velocity_noise: 0.05, attitude_noise_deg: 0.3}
    radius: 1.1
  usv2:
    model: usv
    initial: {pos: [-569.4, -531.7, null], rpy_deg: [0, 0, 51]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.3, velocity_noise: 0.05, attitude_noise_deg: 0.3}
    radius: 1.1
  usv3:
    model: usv
    initial: {pos: [-563.4, -555.9, null], rpy_deg: [0, 0, 51]}
    controller: {type: usv_los_pid, rate: 10}
    sensors: {position_noise: 0.3, velocity_noise: 0.05, attitude_noise_deg: 0.3}
    radius: 1.1
  auv1: &auv
    model: remus100
    initial: {pos: [-580.0, -490.0, -45.0], rpy_deg: [0, 0, 51], vel_body: [1.0, 0, 0]}
    # neutral trim in 1025 kg/m^3; propeller to 2500 rpm (REMUS 100's top speed): the outer AUV
    # of the school runs at 2.5 m/s in the U-turns
    overrides: {displaced_volume: 0.029735, prop.ctrlrange: [-261.8, 261.8]}
    radius: 1.0
    reference_via: usv2
    reference: {type: parallel, lateral: 50.0, z: -45.0}
    controller: &school
      type: remus_virtual_school
      rate: 20
      params: {k_theta: 100.0, k_psi: 100.0, k_q: 400.0, k_r: 400.0, gamma_q: 200.0, gamma_r: 200.0,
               k_u: 3.0, epsilon: 5.0, Gamma_ul: 500.0, Gamma_q: 100.0, Gamma_r: 100.0}
    sensors: &ins {position_noise: 0.05, velocity_noise: 0.01, attitude_noise_deg: 0.1, rate_noise: 0.001}
    # forward-looking sonar for the obstacle map, looking 0-10 degrees up: the flat seabed stays
    # out of it, a seamount rising above the school's depth does not
    sonar: &fls {range: 120.0, rate: 1.0, horizontal_fov_deg: 90.0, vertical_fov_deg: 10.0,
                 tilt_deg: 5.0, beams_horizontal: 31, beams_vertical: 3, range_noise: 0.3, dropout: 0.05}
    occupancy: &grid {bounds: [[-650.0, -650.0, -75.0], [650.0, 650.0, 0.0]], resolution: 5.0,
                      query_radius: 200.0}
    survey_sonar: &mbes {swath_deg: 120.0, beams: 256, rate: 10.0, range: 80.0, range_noise: 0.05,
                         dropout: 0.02, min_height: 0.4, cluster_radius: 2.0, min_returns: 4, min_pings: 2}
  auv2:
    <<: *auv
    initial: {pos: [-540.0, -525.0, -45.0], rpy_deg: [0, 0, 51], vel_body: [1.0, 0, 0]}
    reference: {type: parallel, lateral: 0.0, z: -45.0}
  auv3:
    <<: *auv
    initial: {pos: [-500.0, -560.0, -45.0], rpy_deg: [0, 0, 51], vel_body: [1.0, 0, 0]}
    reference: {type: parallel, lateral: -50.0, z: -45.0}

formation:
  leader: uav
  frame: leader_heading
  tolerance: 3.0
  evaluate_after: 200.0
  offsets:
    usv1: [-30.0, 20.0, 0.0]
    usv2: [-15.0, 0.0, 0.0]
    usv3: [-30.0, -20.0, 0.0]

obstacles:
  # rises to 20 m depth, 25 m above the school's, on its fourth leg (y = 75 m)
  - {name: seamount, type: seamount, center: [60.0, 60.0], height: 50.0, radius: 120.0, base_depth: 70.0,
     extent: 150.0, resolution: 61, safety_radius: 5.0}

communication:
  networks:
    - {name: radio, topology: star, hub: uav, members: [uav, usv1, usv2, usv3], delay: 0.05, loss: 0.02,
       interval: 0.1}
    - {name: acoustic, topology: star, hub: usv2, members: [usv2, auv1, auv2, auv3], delay: 0.2,
       sound_speed: 1500.0, interval: 2.0, loss: 0.1}

mission:
  area: [[-450.0, -450.0], [450.0, 450.0]]
  cell: 10.0
  hub: usv2
  association_radius: 10.0
  random_targets: {surface: 4, seabed: 4, min_separation: 40.0}

disturbances:
  - {type: random, vehicles: [usv1, usv2, usv3], frame: world, force: [10.0, 10.0, 0.0], interval: 2.0,
     distribution: normal}

recording: {rate: 1.0, chunk_seconds: 100.0}

checks:
  - {name: "every target found (reported to the hub)", metric: mission, signal: targets_found_fraction,
     statistic: final, above: 0.999}
  - {name: "surface coverage at the end > 95 %", metric: mission, signal: coverage_surface, statistic: final,
     above: 0.95}
  - {name: "seabed coverage at the end > 90 %", metric: mission, signal: coverage_seabed, statistic: final,
     above: 0.90}
  - {name: "no two vehicles closer than 3 m", metric: separation, statistic: min, above: 3.0}
  - {name: "no AUV within 5 m of the seamount", metric: obstacle_clearance, obstacle: seamount,
     vehicles: [auv1, auv2, auv3], statistic: min, above: 5.0}
  # the outer boat lags its slot by up to ~12 m in the U-turns (docs/mission.md), 2-4 m on the legs
  # the school keeps |p_e - c| (seed 002's distance error to the virtual leader) within 14 m on and
  # off the U-turns (the outer AUV at its top speed) until the seamount's legs (1650-3250 s), where
  # the potential lifts it to the surface (docs/mission.md), and again after them
  - {name: "AUVs |p_e - c| < 20 m before the seamount's legs", metric: signal, signal: distance_error,
     absolute: true, vehicles: [auv1, auv2, auv3], after: 200.0, before: 1650.0, statistic: max, below: 20.0}
  - {name: "AUVs |p_e - c| < 20 m after them", metric: signal, signal: distance_error, absolute: true,
     vehicles: [auv1, auv2, auv3], after: 3250.0, before: 4000.0, statistic: max, below: 20.0}
  # (the pattern ends at 4009 s: the drone stops and the boats with it, which is no formation keeping)
  - {name: "boats within 15 m of their slots from 200 s to the pattern's end", metric: formation_error,
     vehicles: followers, after: 200.0, before: 4000.0, statistic: max, below: 15.0}
