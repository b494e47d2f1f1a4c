extends: mission_search.yaml
name: mission_search_event_triggered
description: >
  The cross-domain search over links you can count: the radio at 64 kbit/s (a telemetry radio's
  air rate), the acoustic network at 1200 bit/s with the compact encoding (half duplex,
  collisions, travel at 1500 m/s), and event-triggered broadcasting: a vehicle sends when it, or
  a reference it relays, has drifted more than 2 m from what its receivers predict, or when its
  contact book holds contacts its last message did not carry; no sooner than 0.5 s and no later
  than 20 s after its last message (each network's interval still applies). A contact book of
  n contacts adds 17 n bytes. docs/communication.md: the study against periodic broadcasting.
communication:
  networks:
    - {name: radio, topology: star, hub: uav, members: [uav, usv1, usv2, usv3], delay: 0.05, loss: 0.02,
       interval: 0.1, bit_rate: 64000.0}
    - {name: acoustic, topology: star, hub: usv2, members: [usv2, auv1, auv2, auv3], delay: 0.2,
       sound_speed: 1500.0, interval: 2.0, loss: 0.1, bit_rate: 1200.0, encoding: compact}
  broadcast: {policy: event_triggered, threshold: 2.0, min_interval: 0.5, max_interval: 20.0}
