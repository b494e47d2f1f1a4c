# expect: effects.wave :: unknown key
name: broken
duration: 5
effects: {wave: true}
vehicles:
  boat: {model: usv, initial: {pos: [0, 0, null]}}
