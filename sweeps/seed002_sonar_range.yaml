name: seed002_sonar_range
description: >
  Seed 002's sensitivity to the forward-looking sonar's range: the CI variant of the seamount
  encounter (640 s) with the three AUVs' sonar range at 50, 100 and 150 m (the scenario's), over
  three seeds (the seed draws sonar noise and dropouts, navigation noise, link losses). What the
  range buys: the clearance kept to the seamount and how far the school is pushed off its
  references. Results: docs/sweeps.md.
scenario: seed002_remus_school_seamount_ci
seeds: 3
axes:
  - key: [vehicles.auv1.sonar.range, vehicles.auv2.sonar.range, vehicles.auv3.sonar.range]
    name: sonar_range
    values: [50.0, 100.0, 150.0]
collect:
  checks: false
  series:
    min_clearance: {series: "clearance/seamount", reduce: min, across: min}
    max_distance_error: {series: "auv*/signal/distance_error", absolute: true, reduce: max, across: max}
    final_distance_error: {series: "auv*/signal/distance_error", absolute: true, reduce: final, across: max}
  metrics:
    auv1_thrust_chattering: metrics.commands.auv1.force_x.chattering_per_s
time_limit: 600
