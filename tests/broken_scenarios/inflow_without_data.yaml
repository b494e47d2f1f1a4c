# expect: vehicles.ship.effects.propeller_inflow :: prop_port.diameter
name: broken
duration: 5
effects: {propeller_inflow: true}
vehicles:
  ship: {model: cybership2, initial: {pos: [0, 0, null]}}
