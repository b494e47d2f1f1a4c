extends: mission_search.yaml
name: mission_search_ci
description: >
  The CI variant of mission_search: the same fleet, sensors, links and disturbances over a
  300 m x 300 m corner of the area (two 300-m legs and one U-turn, 700 s), with two floating and
  two seabed targets placed where the drone's camera and the AUVs' multibeams pass (and the
  seamount out of the way). Its checks are the real detections: every placed target confirmed by
  a sensor and reported to the hub, no false contact reaching it.
duration: 720.0
reference: {type: survey, pattern: lawnmower, area: [[-450.0, -450.0], [-150.0, -150.0]], spacing: 150.0,
            speed: 1.5, z: 60.0, launch: [-560.0, -520.0], hold: 20.0}
mission:
  area: [[-450.0, -450.0], [-150.0, -150.0]]
  cell: 10.0
  hub: usv2
  association_radius: 10.0
  random_targets: null  # only the placed targets
  targets:
    - {name: raft, kind: surface, pos: [-380.0, -350.0]}
    - {name: debris, kind: surface, pos: [-230.0, -250.0]}
    - {name: crate, kind: seabed, pos: [-320.0, -400.0]}
    - {name: wreck, kind: seabed, pos: [-260.0, -200.0]}
recording: {rate: 1.0, chunk_seconds: 100.0}
checks:
  - {name: "every placed target found (reported to the hub)", metric: mission, signal: targets_found_fraction,
     statistic: final, above: 0.999}
  - {name: "no false contact at the hub", metric: mission, signal: false_contacts, statistic: final, below: 0.5}
  - {name: "surface coverage at the end > 90 %", metric: mission, signal: coverage_surface, statistic: final,
     above: 0.9}
  - {name: "seabed coverage at the end > 85 %", metric: mission, signal: coverage_seabed, statistic: final,
     above: 0.85}
  - {name: "no two vehicles closer than 3 m", metric: separation, statistic: min, above: 3.0}
  # the outer boat lags its slot by up to ~12 m in the U-turns (docs/mission.md), 2-4 m on the legs
  - {name: "boats within 15 m of their slots from 200 s", metric: formation_error, vehicles: followers,
     after: 200.0, statistic: max, below: 15.0}
