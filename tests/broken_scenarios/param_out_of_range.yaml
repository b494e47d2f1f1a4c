# expect: vehicles.usv1.controller.params.beta :: outside the allowed range
name: broken
duration: 5
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: adaptive_fixed_time, rate: 10, params: {beta: 2.5}}
