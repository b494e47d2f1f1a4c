extends: seed002_remus_school_seamount.yaml
name: seed002_remus_school_seamount_event_triggered
description: >
  Seed 002 over an acoustic modem you can count: 1200 bit/s (a phase-coded acoustic modem's
  rate), compact encoding (the hub's message with the three AUVs' references: 94 bytes, 0.63 s
  on the air; an AUV's own: 23 bytes, 0.15 s), half duplex, arrivals that overlap at a receiver
  lost, 0.2 s latency, 10 % loss and travel at 1500 m/s; no TDMA (each modem at most once a
  second, when it has something to say). Broadcasting is event-triggered: a vehicle sends when
  it, or a reference it relays, has drifted more than 2 m from what its receivers predict from
  its last message, no sooner than 1 s and no later than 30 s after it. docs/communication.md:
  the study over thresholds and seeds, against periodic broadcasting at the same rate.
communication:
  bit_rate: 1200.0
  encoding: compact
  broadcast: {policy: event_triggered, threshold: 2.0, min_interval: 1.0, max_interval: 30.0}
