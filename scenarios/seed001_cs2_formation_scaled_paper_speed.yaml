extends: seed001_cs2_formation_scaled.yaml
name: seed001_cs2_formation_scaled_paper_speed
description: >
  The scaled case at the paper's own speeds: lengths x5 and times x5 (A_s = A / 5 in x and y,
  the heading coupling 1/25), so the vessels crab at up to 1 m/s as in the paper. Shipped to
  show why the scaled case halves the speeds: the thrusters saturate, the hulls heel and the
  formation is not kept (docs/seed001.md).
duration: 100.0
reference: &leader {type: linear_system, A: [[0, 0.2, 0], [-0.2, 0, 0], [0.04, 0, 0]], initial: [0.5, 5.0, 0.1]}
vehicles:
  cs1:
    initial: {omega_body: [0.0, 0.0, 0.2]}
    reference: *leader
    controller: {params: {A: [[0, 0.2, 0], [-0.2, 0, 0], [0.04, 0, 0]], offset: &d1 ["1.0 + 0.5*cos(0.2*t)", "1.0 + 0.5*cos(0.2*t)", 0.0]}}
  cs2:
    initial: {omega_body: [0.0, 0.0, 0.2]}
    controller: {params: {A: [[0, 0.2, 0], [-0.2, 0, 0], [0.04, 0, 0]], offset: &d2 ["1.0 + 0.5*cos(0.2*t)", "-1.0 + 0.5*cos(0.2*t)", 0.0]}}
  cs3:
    initial: {omega_body: [0.0, 0.0, 0.2]}
    reference: *leader
    controller: {params: {A: [[0, 0.2, 0], [-0.2, 0, 0], [0.04, 0, 0]], offset: &d3 ["-1.0 + 0.5*cos(0.2*t)", "1.0 + 0.5*cos(0.2*t)", 0.0]}}
  cs4:
    initial: {omega_body: [0.0, 0.0, 0.2]}
    controller: {params: {A: [[0, 0.2, 0], [-0.2, 0, 0], [0.04, 0, 0]], offset: &d4 ["-1.0 + 0.5*cos(0.2*t)", "-1.0 + 0.5*cos(0.2*t)", 0.0]}}
formation:
  evaluate_after: 50.0
  offsets: {cs1: *d1, cs2: *d2, cs3: *d3, cs4: *d4}
checks:
  - {name: "paper: position errors near zero (below 5 cm from 50 s on)", metric: formation_error,
     vehicles: followers, after: 50.0, statistic: max, below: 0.05}
  - {name: "paper: heading errors near zero (below 0.05 rad from 50 s on)", metric: heading_error,
     vehicles: followers, absolute: true, after: 50.0, statistic: max, below: 0.05}
  - {name: "no hull touches another", metric: hull_contacts, vehicles: all, statistic: max, below: 0.5}
