# expect: vehicles.auv.initial.pos.0 :: finite number
name: broken
duration: 5
vehicles:
  auv: {model: remus100, initial: {pos: [.nan, 0, -5]}}
