# expect: vehicles.auv.reference :: must increase
name: broken
duration: 5.0
vehicles:
  auv:
    model: remus100
    initial: {pos: [0, 0, -20]}
    reference:
      type: segments
      start: [0, 0, -20]
      segments: [{until: 100, speed: 1.5}, {until: 50, speed: 1.5}, {speed: 1.0}]
