name: seed000_event_triggered
description: >
  Seed 000's disturbed line over a 9600 bit/s radio modem: periodic broadcasting (the paper's
  link without airtime, and the same 250 Hz broadcasts at 9600 bit/s) against event-triggered
  broadcasting at thresholds from 0.1 to 10 m (min 0.1 s, max 5 s between messages; 10 m also
  with a 30 s heartbeat), over
  three seeds (the seed draws the sensor noise, the random hull forces and the link's 2 %
  losses), and at 0.3 m with a velocity threshold too (the boats take the formation's heading
  from the drone's velocity). Messages and bits per second against the boats' formation errors;
  where does the formation start to fail? Results: docs/communication.md.
scenario: seed000_uav_usv_line_disturbed_event_triggered
seeds: 3
variants:
  periodic_ideal: {scenario: seed000_uav_usv_line_disturbed}
  periodic_9600: {set: {communication.broadcast: {policy: periodic}}}
  event_0.1m: {set: {communication.broadcast.threshold: 0.1}}
  event_0.3m: {set: {communication.broadcast.threshold: 0.3}}
  event_1m: {set: {communication.broadcast.threshold: 1.0}}
  event_3m: {set: {communication.broadcast.threshold: 3.0}}
  event_10m: {set: {communication.broadcast.threshold: 10.0}}
  event_10m_30s: {set: {communication.broadcast.threshold: 10.0,
                        communication.broadcast.max_interval: 30.0}}
  event_0.3m_0.05mps: {set: {communication.broadcast.threshold: 0.3,
                             communication.broadcast.velocity_threshold: 0.05}}
  event_0.3m_0.02mps: {set: {communication.broadcast.threshold: 0.3,
                             communication.broadcast.velocity_threshold: 0.02}}
collect:
  checks: false
  metrics:
    messages_per_s: metrics.messages.networks.comms.messages_per_second
    bits_per_s: metrics.messages.networks.comms.bits_per_second
    late: metrics.messages.networks.comms.late
    superseded: metrics.messages.networks.comms.superseded
  series:
    rms_error_after_20s: {series: "usv*/formation_error", reduce: rms, after: 20.0, across: max}
    max_error_after_20s: {series: "usv*/formation_error", reduce: max, after: 20.0, across: max}
time_limit: 600
