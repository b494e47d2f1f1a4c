# expect: vehicles.auv :: give 'sonar' too
name: broken
duration: 5.0
vehicles:
  auv:
    model: remus100
    initial: {pos: [0, 0, -20]}
    occupancy: {bounds: [[0, 0, -50], [100, 100, 0]]}
