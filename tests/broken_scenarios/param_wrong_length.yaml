# expect: vehicles.usv1.controller.params.K1 :: expected 2 values
name: broken
duration: 5
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: adaptive_fixed_time, rate: 10, params: {K1: [1.0]}}
