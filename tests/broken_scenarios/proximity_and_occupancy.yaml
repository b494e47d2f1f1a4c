# expect: vehicles.auv :: 'proximity' and 'occupancy' both fill obs.obstacles
name: broken
duration: 5
vehicles:
  auv:
    model: remus100
    sonar: {range: 50}
    occupancy: {bounds: [[-100, -100, -100], [100, 100, 0]], resolution: 5}
    proximity: {range: 6}
