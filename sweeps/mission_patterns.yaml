name: mission_patterns
description: >
  The search mission's two survey patterns over the same 900 m x 900 m area, launched from the
  same point with the same fleet: a lawnmower (150 m legs from the south-west corner) against an
  expanding square (from the centre, legs growing by 150 m), over six seeds: 17 (the scenario's)
  and 1 to 5 (the seed draws the four floating and four seabed targets, the sensors' noise and
  false alarms, link losses). Each variant runs to the end of its pattern. Results:
  docs/mission.md.
scenario: mission_search
seeds: [17, 1, 2, 3, 4, 5]
variants:
  lawnmower: {set: {reference.pattern: lawnmower, duration: 4060.0}}
  expanding_square: {set: {reference.pattern: expanding_square, duration: 5150.0}}
collect:
  checks: false
  metrics:
    targets_found: mission.targets_found
    time_all_found: mission.time_all_found
    surface_coverage: mission.coverage.surface
    seabed_coverage: mission.coverage.seabed
    false_contacts: mission.false_contacts_at_hub
    radio_sent: metrics.messages.networks.radio.sent
    radio_lost: metrics.messages.networks.radio.dropped
    acoustic_sent: metrics.messages.networks.acoustic.sent
    acoustic_lost: metrics.messages.networks.acoustic.dropped
time_limit: 1500
