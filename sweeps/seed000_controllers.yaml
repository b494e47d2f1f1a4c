name: seed000_controllers
description: >
  Seed 000's comparison over 20 seeds in the disturbed case: the paper's adaptive fixed-time law
  against the LOS guidance + PID baseline, on the same seeds (the seed draws the random hull
  forces, the sensor noise and the link losses). Results: docs/sweeps.md.
scenario: seed000_uav_usv_line_disturbed
seeds: 20
variants:
  adaptive_fixed_time: {}
  los_pid: {scenario: seed000_uav_usv_line_disturbed_baseline}
collect:
  checks: true
  series:
    formation_rms_after_20s: {series: "usv*/formation_error", reduce: rms, after: 20.0, across: mean}
    formation_max_after_20s: {series: "usv*/formation_error", reduce: max, after: 20.0, across: max}
    formation_final: {series: "usv*/formation_error", reduce: final, across: mean}
  metrics:
    usv1_surge_effort: metrics.commands.usv1.force_x.effort_after
    usv1_surge_chattering: metrics.commands.usv1.force_x.chattering_after_per_s
    usv1_yaw_chattering: metrics.commands.usv1.torque_z.chattering_after_per_s
time_limit: 300
