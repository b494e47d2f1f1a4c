name: seed002_remus_school_seamount
description: >
  Seed 002 (Li et al. 2022): three REMUS 100 AUVs (Prestero's model), each following its own
  virtual leader in spherical coordinates with the adaptive backstepping law and a smooth
  potential over the occupied cells of its own sonar-built occupancy grid; a USV on the surface
  is the acoustic hub that relays each AUV's reference (star network, 1 s modem slots, 0.2 s
  processing plus range / 1500 m/s, 10 % loss). The school cruises at 1.5 m/s at 200 m depth,
  then turns (0.005 rad/s) and descends (flight-path angle 0.1337 rad) towards a 300 m seamount
  that stands across leader 1's and leader 3's paths. The paper's random disturbances act on
  every AUV with the scenario seed. Frames: the paper's NED coordinates (x north, y east, depth)
  are converted to ENU (x east, y north, z up); docs/seed002.md lists every choice and the
  results. Results and the paper's claims: docs/seed002.md.
seed: 2
duration: 1300.0
physics: {timestep: 0.01}
environment:
  water_density: 1030.0
  seabed_depth: 600.0

vehicles:
  # paper X1(0) = (150, 1130, 220 m, psi 100 deg, u 0.5 m/s) in NED
  auv1: &auv
    model: remus100
    initial: {pos: [1130.0, 150.0, -220.0], rpy_deg: [0, 0, -10], vel_body: [0.5, 0, 0]}
    # neutral trim at 1030 kg/m^3; propeller to 2500 rpm (REMUS 100's 5-knot top speed) so the
    # school can catch its leaders that cruise at Prestero's 1500-rpm speed
    overrides: {displaced_volume: 0.029591, prop.ctrlrange: [-261.8, 261.8]}
    radius: 1.0
    reference_via: usv
    reference:
      type: segments
      start: [1130.72, 180.0, -200.0]   # paper p_d1(0) = (180, 1200 - 40 sqrt(3), 200)
      heading_deg: 0                    # paper psi_ld = 90 deg (east)
      segments:
        - {until: 120, speed: 1.5}
        - {until: 2000, speed: 1.5, pitch: -0.1337, yaw_rate: 0.005}
        - {speed: 1.5}
    controller: &ctrl
      type: remus_virtual_school
      rate: 20
      params: &gains
        # well-posed gains (docs/seed002.md): the paper's k_theta, k_psi, k_r and gamma_q, gamma_r
        # ask for angle loops at 75 and 30 /s and a rate loop at 200 /s, which 0.1-s fin servos
        # saturating at 15 deg cannot follow; with its adaptation rates (Gamma 5, 1, 1) the
        # estimates and the fins limit-cycle (stern saturated 95 % of the time in calm water)
        {k_theta: 100.0, k_psi: 100.0, k_q: 400.0, k_r: 400.0, gamma_q: 200.0, gamma_r: 200.0,
         k_u: 3.0, epsilon: 5.0, Gamma_ul: 500.0, Gamma_q: 100.0, Gamma_r: 100.0}
    # INS/DVL navigation: smooth to a few cm; white noise of 0.2 m at 20 Hz (a GPS-like fix) would
    # make the propeller command chatter end to end (docs/seed002.md)
    sensors: &nav {position_noise: 0.05, velocity_noise: 0.01, attitude_noise_deg: 0.1, rate_noise: 0.001}
    sonar: &sonar
      range: 150.0
      rate: 1.0
      horizontal_fov_deg: 120.0
      vertical_fov_deg: 20.0
      beams_horizontal: 31
      beams_vertical: 5
      range_noise: 0.5
      dropout: 0.05
    occupancy: &grid
      bounds: [[900.0, 0.0, -600.0], [1900.0, 1100.0, -150.0]]
      resolution: 5.0
      query_radius: 200.0
  auv2:
    <<: *auv
    initial: {pos: [1280.0, 60.0, -200.0], rpy_deg: [0, 0, 10], vel_body: [0.5, 0, 0]}
    reference:
      type: segments
      start: [1200.0, 100.0, -200.0]
      heading_deg: 0
      segments:
        - {until: 212, speed: 1.5}
        - {until: 2100, speed: 1.5, pitch: -0.1337, yaw_rate: 0.005}
        - {speed: 1.5}
  auv3:
    <<: *auv
    initial: {pos: [1270.0, 300.0, -180.0], rpy_deg: [0, 0, 20], vel_body: [0.0, 0, 0]}
    reference:
      type: segments
      start: [1200.0, 260.0, -200.0]
      heading_deg: 0
      segments:
        - {until: 212, speed: 1.5}
        - {until: 2100, speed: 1.5, pitch: -0.1337, yaw_rate: 0.005}
        - {speed: 1.5}
  usv:
    model: usv
    initial: {pos: [1400.0, 450.0, null]}
    reference: {type: point, position: [1400.0, 450.0, 0.0]}
    controller: {type: usv_los_pid, rate: 10}

obstacles:
  # the paper's cosine bump, raised to 300 m on its 600 m seabed and centred on leader 1's path
  # (docs/seed002.md: as printed, its top would pass 160 m under the school); 81 x 81 height
  # samples, 10 m apart: facets within 0.3 m of the cosine (ray casts cost ~ n^2)
  - {name: seamount, type: seamount, center: [1214.2, 758.5], height: 300.0, radius: 250.0,
     base_depth: 600.0, extent: 400.0, resolution: 81, detection_radius: 150.0, safety_radius: 10.0}

communication: {topology: star, hub: usv, delay: 0.2, sound_speed: 1500.0, interval: 1.0, loss: 0.1}

disturbances:
  # the paper's d_u = 1.5 (1 - 2 rand), d_v = d_w = 0.5 (1 - 2 rand), d_q = d_r = 0.3 (1 - 2 rand)
  # (m/s^2, rad/s^2) times the REMUS's masses m - X_udot = 31.4 kg, m - Y_vdot = 66.0 kg,
  # I - M_qdot = 8.33 kg m^2, drawn anew every physics step
  - {type: random, vehicles: [auv1, auv2, auv3], force: [47.1, 33.0, 33.0], torque: [0.0, 2.5, 2.5],
     interval: 0.01}

recording: {rate: 2.0, chunk_seconds: 50.0}

checks:
  # the paper's claims (its text gives no numbers; the bounds are mine): the obstacle is avoided;
  # each AUV follows its leader (p_e -> c = 15 m) with bounded errors outside the avoidance and
  # re-converges after it; the adaptive weights stay bounded (here: below five times their start,
  # W_0 = 0.5 W; a first version that also learned while the fins saturated, with the paper's
  # gains, grew |W_q| past 1e4 within 200 s)
  - {name: "no AUV comes within 10 m of the seamount", metric: obstacle_clearance, obstacle: seamount,
     vehicles: [auv1, auv2, auv3], statistic: min, above: 10.0}
  - {name: "|p_e - c| < 3 m before the encounters (300-670 s)", metric: signal, signal: distance_error,
     absolute: true, vehicles: [auv1, auv2, auv3], after: 300.0, before: 670.0, statistic: max, below: 3.0}
  - {name: "|p_e - c| < 3 m again after the encounters (from 1250 s)", metric: signal,
     signal: distance_error, absolute: true, vehicles: [auv1, auv2, auv3], after: 1250.0, statistic: max,
     below: 3.0}
  - {name: "surge weights bounded", metric: signal, signal: W_ul_norm, vehicles: [auv1, auv2, auv3],
     statistic: max, below: 50.5}
  - {name: "pitch weights bounded", metric: signal, signal: W_q_norm, vehicles: [auv1, auv2, auv3],
     statistic: max, below: 56.9}
  - {name: "yaw weights bounded", metric: signal, signal: W_r_norm, vehicles: [auv1, auv2, auv3],
     statistic: max, below: 28.3}
