extends: seed002_remus_school_seamount.yaml
name: seed002_remus_school_seamount_ci
description: >
  The CI variant of seed002_remus_school_seamount: the same school, seamount, hub, disturbances
  and controller, started at t = 640 s of the full run's references with each AUV on its own
  slot (15 m behind its virtual leader, on its course), so the 640 s horizon covers both
  encounters (auv1 near 700-1050 s, auv3 near 910-1230 s of reference time) and the re-convergence
  after them. Times in the checks are this run's (reference time minus 640 s).
duration: 640.0
vehicles:
  auv1:
    initial: {pos: [1476.73, 724.43, -301.98], rpy_deg: [0, 7.66, 148.97], vel_body: [1.5, 0, 0]}
    reference: {time_offset: 640.0}
  auv2:
    initial: {pos: [1776.46, 545.05, -283.58], rpy_deg: [0, 7.66, 122.61], vel_body: [1.5, 0, 0]}
    reference: {time_offset: 640.0}
  auv3:
    initial: {pos: [1776.46, 705.05, -283.58], rpy_deg: [0, 7.66, 122.61], vel_body: [1.5, 0, 0]}
    reference: {time_offset: 640.0}
checks:
  - {name: "no AUV comes within 10 m of the seamount", metric: obstacle_clearance, obstacle: seamount,
     vehicles: [auv1, auv2, auv3], statistic: min, above: 10.0}
  - {name: "|p_e - c| < 3 m before the first encounter (0-35 s)", metric: signal, signal: distance_error,
     absolute: true, vehicles: [auv1, auv2, auv3], before: 35.0, statistic: max, below: 3.0}
  - {name: "|p_e - c| < 3 m again after the encounters (from 610 s)", metric: signal,
     signal: distance_error, absolute: true, vehicles: [auv1, auv2, auv3], after: 610.0, statistic: max,
     below: 3.0}
  - {name: "surge weights bounded", metric: signal, signal: W_ul_norm, vehicles: [auv1, auv2, auv3],
     statistic: max, below: 50.5}
  - {name: "pitch weights bounded", metric: signal, signal: W_q_norm, vehicles: [auv1, auv2, auv3],
     statistic: max, below: 56.9}
  - {name: "yaw weights bounded", metric: signal, signal: W_r_norm, vehicles: [auv1, auv2, auv3],
     statistic: max, below: 28.3}
