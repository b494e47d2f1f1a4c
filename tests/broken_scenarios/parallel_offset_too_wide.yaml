# expect: vehicles.auv.reference.lateral :: reaches past the centre of the path's tightest turn
name: broken
duration: 5
reference: {type: survey, pattern: lawnmower, area: [[0.0, 0.0], [400.0, 300.0]], spacing: 100.0, speed: 1.5}
vehicles:
  auv: {model: remus100, initial: {pos: [0, 0, -20]}, reference: {type: parallel, lateral: 60.0, z: -20.0}}
