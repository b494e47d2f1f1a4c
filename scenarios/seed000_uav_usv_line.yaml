name: seed000_uav_usv_line
description: >
  Seed 000 (one drone leading four boats) in MuJoCo. A 1.5 kg quadrotor flies its own cascaded
  PID (position, attitude and rate loops; rotor-speed outputs from its own mixer) along a line
  at 20 m altitude and 1.5 m/s (the 50 kg USVs reach 3 m/s; 1.5 m/s leaves them margin to catch
  up). Four USVs with the full hydrodynamics follow in a line, 10 m apart, each tracking its own
  virtual leader eta_id = eta_l - J1 rho_i (d_i = 10 i m, beta_i = 90 deg: behind the drone's
  projection) with the adaptive fixed-time backstepping law at 0.1 s sampling. The printed law
  inverts a singular P = diag(1, 0, 0); implemented is its nearest well-posed version, the same
  laws on the hull's hand position (3 m ahead), where P = diag(1, 3) is invertible
  (controllers/adaptive_fixed_time.py). The paper's beta = 1.5, gamma_i = 0.1, kappa_i1 =
  kappa_i2 = 0.01; its K1..K4 were lost and are OWN choices (K1 = 1.0 m/s and K2 = 0.2, so the
  catch-up speed closes the 7-12 m initial errors in the paper's 10-20 s; K3 = [60 N, 15 N m],
  K4 = [250, 40]). Ideal sensing and comms, as in the paper. Results and the paper's claims:
  docs/seed000.md.
seed: 0
duration: 150.0
environment: {water_density: 1025.0}

reference: {type: line, start: [0.0, 0.0, 20.0], heading_deg: 0.0, speed: 1.5}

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
    radius: 1.1
  usv2:
    model: usv
    initial: {pos: [-31.0, -3.0, null]}
    controller:
      type: adaptive_fixed_time
      rate: 10
      params: {leader: uav, d: 20.0, beta_i_deg: 90.0}
    radius: 1.1
  usv3:
    model: usv
    initial: {pos: [-38.0, 5.0, null]}
    controller:
      type: adaptive_fixed_time
      rate: 10
      params: {leader: uav, d: 30.0, beta_i_deg: 90.0}
    radius: 1.1
  usv4:
    model: usv
    initial: {pos: [-52.0, -4.0, null]}
    controller:
      type: adaptive_fixed_time
      rate: 10
      params: {leader: uav, d: 40.0, beta_i_deg: 90.0}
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

communication: {topology: star, hub: uav, directed: true}

recording: {rate: 10.0}

checks:
  - {name: "paper: every USV within 1 m of its virtual leader from 20 s on", metric: formation_error,
     vehicles: followers, after: 20.0, statistic: max, below: 1.0}
  - {name: "the drone holds 20 m", metric: altitude, vehicles: [uav], after: 5.0, statistic: min,
     above: 19.5}
  - {name: "no two vehicles closer than 3 m", metric: separation, statistic: min, above: 3.0}
