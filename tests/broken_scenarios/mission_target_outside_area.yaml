# expect: mission.targets.0.pos :: lies outside the mission area
name: broken
duration: 5
environment: {seabed_depth: 50.0}
vehicles:
  drone: {model: quadrotor, camera: {}}
mission:
  area: [[0.0, 0.0], [100.0, 100.0]]
  hub: drone
  targets: [{name: raft, kind: surface, pos: [150.0, 50.0]}]
