name: mission_event_triggered
description: >
  The search mission's CI horizon (720 s, the first 300 m x 300 m) over links you can count:
  the shipped links (radio every 0.1 s, acoustic every 2 s, no airtime); the same periodic
  broadcasts over a 64 kbit/s radio and a 1200 bit/s acoustic modem (compact encoding, half
  duplex, collisions); event-triggered broadcasting over those modems at 2 m (and on
  every new contact; min 0.5 s, max 20 s between messages), over two seeds (the seed draws
  the sensors' noise and false alarms and the links' losses; the CI scenario places its targets). Messages and bits per
  second against what the hub learns. Results: docs/communication.md.
scenario: mission_search_ci
seeds: [17, 1]
variants:
  periodic_ideal: {}
  periodic_modems:
    set:
      communication.networks: &modems
        - {name: radio, topology: star, hub: uav, members: [uav, usv1, usv2, usv3], delay: 0.05,
           loss: 0.02, interval: 0.1, bit_rate: 64000.0}
        - {name: acoustic, topology: star, hub: usv2, members: [usv2, auv1, auv2, auv3], delay: 0.2,
           sound_speed: 1500.0, interval: 2.0, loss: 0.1, bit_rate: 1200.0, encoding: compact}
  event_2m:
    set:
      communication.networks: *modems
      communication.broadcast: {policy: event_triggered, threshold: 2.0, min_interval: 0.5, max_interval: 20.0}
collect:
  checks: false
  metrics:
    radio_bits_per_s: metrics.messages.networks.radio.bits_per_second
    acoustic_bits_per_s: metrics.messages.networks.acoustic.bits_per_second
    acoustic_delivered: metrics.messages.networks.acoustic.delivered
    acoustic_late: metrics.messages.networks.acoustic.late
    targets_found: mission.targets_found
    hub_contacts: mission.contacts_at_hub
  series:
    rms_formation_error: {series: "*/formation_error", reduce: rms, across: max}
    auv_held_fraction: {series: "auv*/signal/holding", reduce: finite, across: max}
time_limit: 900
