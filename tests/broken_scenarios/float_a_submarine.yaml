# expect: vehicles.auv.initial.pos :: only for a surface vessel
name: broken
duration: 5
vehicles:
  auv: {model: remus100, initial: {pos: [0, 0, null]}}
