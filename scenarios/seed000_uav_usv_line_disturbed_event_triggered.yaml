extends: seed000_uav_usv_line_disturbed.yaml
name: seed000_uav_usv_line_disturbed_event_triggered
description: >
  Seed 000's disturbed case (current, wave-like and random hull forces, wind, GPS-like noise, a
  curved path, a link with 0.1 s delay and 2 % loss) over a 9600 bit/s radio modem with
  event-triggered broadcasting: the drone sends when it has drifted more than 0.5 m from where
  the boats predict it from its last message, no sooner than 0.1 s and no later than 5 s after
  it. docs/communication.md: the study over thresholds and seeds.
communication:
  bit_rate: 9600.0
  broadcast: {policy: event_triggered, threshold: 0.5, min_interval: 0.1, max_interval: 5.0}
