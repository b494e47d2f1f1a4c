extends: seed000_uav_usv_line.yaml
name: seed000_uav_usv_line_event_triggered
description: >
  Seed 000 over a link you can count: the drone's broadcasts go over a 9600 bit/s radio modem
  (a long-range telemetry radio's data rate; 34-byte messages under the float32 encoding, 28 ms
  on the air each) and only on events: when the drone has drifted more than 0.25 m from where
  the boats predict it from its last message (dead-reckoned at that message's velocity), no
  sooner than 0.1 s and no later than 5 s after it. The paper's link (every 4 ms control tick,
  no airtime) would need 68 kbit/s. docs/communication.md: messages and bits per second against
  formation error over thresholds, against periodic broadcasting at the same rate.
communication:
  bit_rate: 9600.0
  broadcast: {policy: event_triggered, threshold: 0.25, min_interval: 0.1, max_interval: 5.0}
