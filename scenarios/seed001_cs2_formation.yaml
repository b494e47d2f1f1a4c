name: seed001_cs2_formation
description: >
  Seed 001 (Wang): four heterogeneous CyberShip II-class vessels (Table 1: 27, 20, 31, 43 kg)
  keep a time-varying square around a virtual leader kappa_0' = A kappa_0 (a unit circle at
  1 rad/s, the heading kappa_0,3 = integral of x_0 swinging between 0.1 and 2.1 rad). Each vessel
  runs the fully distributed time-varying formation observer (eq. 12) over a directed ring
  cs1 -> cs2 -> cs3 -> cs4 -> cs1 in which only cs1 and cs3 hear the leader (the paper's Fig. 1 is
  lost), its estimate sent to the next vessel as a message, and the ADO-FISMC (eqs. 21-34) on the
  integral sliding surface. The paper's initial states (observers start at the vessels' poses,
  nu_i(0) = [1, 1, 1]) and offsets d_i; the paper's disturbances are not printed: a 0.05 m/s
  current and sinusoidal hull forces (OWN). The printed square is 0.4 m across and the printed
  start has the 1.255 m hulls overlapping: the hulls collide (MuJoCo contacts). The manoeuvre
  needs up to ~90 N sideways, so the thrusters are sized for it (40 N main propellers, 60 N
  tunnel thrusters; a 1:70 model's are ~100 times smaller). Controller gains are OWN (the
  paper's are lost). Results and the claims: docs/seed001.md.
seed: 1
duration: 30.0
physics: {timestep: 0.005}
environment:
  water_density: 1025.0
  current: {velocity: [0.05, 0.0, 0.0]}

# the virtual leader: kappa = [x, y, psi], kappa' = A kappa (eq. 3), kappa_0(0) = [0.1, 1, 0.1]
reference: &leader {type: linear_system, A: [[0, 1, 0], [-1, 0, 0], [1, 0, 0]], initial: [0.1, 1.0, 0.1]}

vehicles:
  cs1:
    model: cybership2
    initial: {pos: [-0.6, 1.2, null], rpy_deg: [0, 0, 5.7296], vel_body: [1.0, 1.0, 0.0],
              omega_body: [0.0, 0.0, 1.0]}
    overrides:
      <<: &paper_vessel
        # the paper's fixed coefficients: CyberShip II's (Skjetne et al. 2005; the printed
        # Y_|r|v = -8.05 read as their -0.805) ...
        {X_uuu: -5.8664, Y_v|v|: -36.2823, Y_|r|v: -0.805, Y_|v|r: -0.845, Y_r|r|: -3.45,
         Y_r: 0.1079, N_v|v|: 5.0437, N_|r|v: 0.13, N_r: -1.9, N_|v|r: 0.08, N_r|r|: -0.75,
         # ... and thrusters sized for the manoeuvre: 40 N ahead / 24 N astern per main
         # propeller, 60 N per tunnel thruster at 209.4 rad/s (T = kT n|n|)
         prop_port.kT_pos: 9.11886e-4, prop_port.kT_neg: 5.47132e-4,
         prop_stbd.kT_pos: 9.11886e-4, prop_stbd.kT_neg: 5.47132e-4,
         bow_thruster.kT_pos: 1.36783e-3, bow_thruster.kT_neg: 1.36783e-3,
         stern_thruster.kT_pos: 1.36783e-3, stern_thruster.kT_neg: 1.36783e-3}
      # Table 1 (mass, CG and inertias about the CG from I_z about the origin: derive.py)
      mass: 27.0
      com: [0.056, 0.0, -0.002223]
      inertia: [0.363312, 1.815328, 1.815328]
      X_udot: -3.0
      Y_vdot: -12.0
      X_u: -0.837
      X_u|u|: -1.539
      Y_v: -0.956
      N_v: 0.1154
    radius: 0.64
    reference: *leader  # cs1 hears the leader
    controller:
      type: ado_fismc
      rate: 100
      params:
        tau_max: [70.0, 100.0, 40.0]  # N, N, N m: within what the thrusters give
        actuator_time_constant: 0.1  # s, the thrusters' lag
        ado_gamma: [25.0, 25.0, 25.0]
        ado_lambda: [7.0, 7.0, 7.0]
        offset: &d1 ["0.2 + 0.1*cos(t)", "0.2 + 0.1*cos(t)", 0.0]
        leader_gain: 1.0
        model: {m: 27.0, I_z: 1.9, x_g: 0.056, X_udot: -3.0, Y_vdot: -12.0, X_u: -0.837,
                X_u|u|: -1.539, Y_v: -0.956, N_v: 0.1154}
  cs2:
    model: cybership2
    initial: {pos: [-0.2, 0.9, null], rpy_deg: [0, 0, 0], vel_body: [1.0, 1.0, 0.0],
              omega_body: [0.0, 0.0, 1.0]}
    overrides:
      <<: *paper_vessel
      mass: 20.0
      com: [0.05, 0.0, -0.002223]
      inertia: [0.26912, 1.45, 1.45]
      X_udot: -1.66
      Y_vdot: -10.0
      X_u: -0.771
      X_u|u|: -1.04
      Y_v: -0.72
      N_v: 0.0856
    radius: 0.64
    controller:
      type: ado_fismc
      rate: 100
      params:
        tau_max: [70.0, 100.0, 40.0]  # N, N, N m: within what the thrusters give
        actuator_time_constant: 0.1  # s, the thrusters' lag
        ado_gamma: [25.0, 25.0, 25.0]
        ado_lambda: [7.0, 7.0, 7.0]
        offset: &d2 ["0.2 + 0.1*cos(t)", "-0.2 + 0.1*cos(t)", 0.0]
        model: {m: 20.0, I_z: 1.5, x_g: 0.05, X_udot: -1.66, Y_vdot: -10.0, X_u: -0.771,
                X_u|u|: -1.04, Y_v: -0.72, N_v: 0.0856}
  cs3:
    model: cybership2
    initial: {pos: [-0.5, 1.3, null], rpy_deg: [0, 0, 8.5944], vel_body: [1.0, 1.0, 0.0],
              omega_body: [0.0, 0.0, 1.0]}
    overrides:
      <<: *paper_vessel
      mass: 31.0
      com: [0.075, 0.0, -0.002223]
      inertia: [0.417136, 2.125625, 2.125625]
      X_udot: -2.3
      Y_vdot: -11.0
      X_u: -1.0
      X_u|u|: -1.8
      Y_v: -1.2371
      N_v: 0.1372
    radius: 0.64
    reference: *leader  # cs3 hears the leader
    controller:
      type: ado_fismc
      rate: 100
      params:
        tau_max: [70.0, 100.0, 40.0]  # N, N, N m: within what the thrusters give
        actuator_time_constant: 0.1  # s, the thrusters' lag
        ado_gamma: [25.0, 25.0, 25.0]
        ado_lambda: [7.0, 7.0, 7.0]
        offset: &d3 ["-0.2 + 0.1*cos(t)", "0.2 + 0.1*cos(t)", 0.0]
        leader_gain: 1.0
        model: {m: 31.0, I_z: 2.3, x_g: 0.075, X_udot: -2.3, Y_vdot: -11.0, X_u: -1.0,
                X_u|u|: -1.8, Y_v: -1.2371, N_v: 0.1372}
  cs4:
    model: cybership2
    initial: {pos: [-0.4, 0.8, null], rpy_deg: [0, 0, 5.7296], vel_body: [1.0, 1.0, 0.0],
              omega_body: [0.0, 0.0, 1.0]}
    overrides:
      <<: *paper_vessel
      mass: 43.0
      com: [0.136, 0.0, -0.002223]
      inertia: [0.578608, 2.504672, 2.504672]
      X_udot: -4.8
      Y_vdot: -24.0
      X_u: -2.2003
      X_u|u|: -3.6619
      Y_v: -2.6133
      N_v: 0.3342
    radius: 0.64
    controller:
      type: ado_fismc
      rate: 100
      params:
        tau_max: [70.0, 100.0, 40.0]  # N, N, N m: within what the thrusters give
        actuator_time_constant: 0.1  # s, the thrusters' lag
        ado_gamma: [25.0, 25.0, 25.0]
        ado_lambda: [7.0, 7.0, 7.0]
        offset: &d4 ["-0.2 + 0.1*cos(t)", "-0.2 + 0.1*cos(t)", 0.0]
        model: {m: 43.0, I_z: 3.3, x_g: 0.136, X_udot: -4.8, Y_vdot: -24.0, X_u: -2.2003,
                X_u|u|: -3.6619, Y_v: -2.6133, N_v: 0.3342}

formation:
  leader: null  # the virtual leader (the top-level reference)
  source: reference
  frame: world
  tolerance: 0.05
  evaluate_after: 10.0
  offsets: {cs1: *d1, cs2: *d2, cs3: *d3, cs4: *d4}

# directed ring; b_ij = 1 on each edge, b_10 = b_30 = 1 (the controllers' leader_gain)
communication:
  topology: edges
  edges: [[cs1, cs2], [cs2, cs3], [cs3, cs4], [cs4, cs1]]

disturbances:
  - {type: sinusoidal, vehicles: all, frame: world, force: [1.0, 1.0, 0.0], period: 10.0}
  - {type: sinusoidal, vehicles: all, frame: body, torque: [0.0, 0.0, 0.3], period: 7.0, phase_deg: 90}

recording: {rate: 20.0}

checks:
  - {name: "paper: position errors near zero (below 5 cm from 10 s on)", metric: formation_error,
     vehicles: followers, after: 10.0, statistic: max, below: 0.05}
  - {name: "paper: heading errors near zero (below 0.05 rad from 10 s on)", metric: heading_error,
     vehicles: followers, absolute: true, after: 10.0, statistic: max, below: 0.05}
  - {name: "the coupling gains s_i stay bounded", metric: signal, signal: s, vehicles: followers,
     statistic: max, below: 10.0}
