# expect: vehicles.usv1.overrides.Y_vv :: has no parameter
name: broken
duration: 5
vehicles:
  usv1: {model: usv, initial: {pos: [0, 0, null]}, overrides: {Y_vv: 1.0}}
