# expect: vehicles.usv1.controller.type :: unknown controller 'mpc'
name: broken
duration: 5
vehicles:
  usv1: {model: usv, controller: {type: mpc}}
