# expect: vehicles.boat.effects.fin_stall :: has no Y_u|u|dr
name: broken
duration: 5
vehicles:
  boat: {model: usv, initial: {pos: [0, 0, null]}, effects: {fin_stall: true}}
