extends: seed001_cs2_formation.yaml
name: seed001_cs2_formation_scaled
description: >
  Seed 001 scaled so real hulls can keep the formation: lengths x5 and times x10 (half the
  speeds, a twentieth of the accelerations, a tenth of the turn rates). The leader
  kappa_0' = A_s kappa_0 with A_s = [[0, 0.1, 0], [-0.1, 0, 0], [0.02, 0, 0]] from
  kappa_0(0) = [0.5, 5, 0.1] is the paper's leader at that scale (a 5 m circle at 0.1 rad/s,
  0.5 m/s, the heading swinging between 0.1 and 2.1 rad as before); the offsets are
  5 d_i(t / 10) (a 2 m square: two parallel 1.255 x 0.29 m hulls need 1.29 m between centres at
  the worst bearing), the initial yaw rates 0.1 rad/s. Each vessel starts off its slot by the
  paper's printed initial error eta_i(0) - kappa_0(0) - d_i(0), unscaled (scaled, it would send
  vessel 1 across vessel 3's path: the printed start has 1 left of 3 and its slot right of 3's).
  At the paper's own speeds (x5 in time) the thrusters saturate and the hulls heel 20-40
  degrees (docs/seed001.md). Graph, controllers, disturbances and thrusters as in
  seed001_cs2_formation. Results and the claims: docs/seed001.md.
duration: 200.0

reference: &leader {type: linear_system, A: [[0, 0.1, 0], [-0.1, 0, 0], [0.02, 0, 0]], initial: [0.5, 5.0, 0.1]}

vehicles:
  cs1:
    initial: {pos: [1.0, 6.4, null], omega_body: [0.0, 0.0, 0.1]}
    reference: *leader
    controller: {params: {A: [[0, 0.1, 0], [-0.1, 0, 0], [0.02, 0, 0]],
                          offset: &d1 ["1.0 + 0.5*cos(0.1*t)", "1.0 + 0.5*cos(0.1*t)", 0.0]}}
  cs2:
    initial: {pos: [1.4, 4.5, null], omega_body: [0.0, 0.0, 0.1]}
    controller: {params: {A: [[0, 0.1, 0], [-0.1, 0, 0], [0.02, 0, 0]],
                          offset: &d2 ["1.0 + 0.5*cos(0.1*t)", "-1.0 + 0.5*cos(0.1*t)", 0.0]}}
  cs3:
    initial: {pos: [-0.5, 6.5, null], omega_body: [0.0, 0.0, 0.1]}
    reference: *leader
    controller: {params: {A: [[0, 0.1, 0], [-0.1, 0, 0], [0.02, 0, 0]],
                          offset: &d3 ["-1.0 + 0.5*cos(0.1*t)", "1.0 + 0.5*cos(0.1*t)", 0.0]}}
  cs4:
    initial: {pos: [-0.4, 4.4, null], omega_body: [0.0, 0.0, 0.1]}
    controller: {params: {A: [[0, 0.1, 0], [-0.1, 0, 0], [0.02, 0, 0]],
                          offset: &d4 ["-1.0 + 0.5*cos(0.1*t)", "-1.0 + 0.5*cos(0.1*t)", 0.0]}}

formation:
  evaluate_after: 100.0
  offsets: {cs1: *d1, cs2: *d2, cs3: *d3, cs4: *d4}

checks:
  - {name: "paper: position errors near zero (below 5 cm from 100 s on)", metric: formation_error,
     vehicles: followers, after: 100.0, statistic: max, below: 0.05}
  - {name: "paper: heading errors near zero (below 0.05 rad from 100 s on)", metric: heading_error,
     vehicles: followers, absolute: true, after: 100.0, statistic: max, below: 0.05}
  - {name: "the coupling gains s_i stay bounded", metric: signal, signal: s, vehicles: followers,
     statistic: max, below: 10.0}
  - {name: "no hull touches another", metric: hull_contacts, vehicles: all, statistic: max, below: 0.5}
