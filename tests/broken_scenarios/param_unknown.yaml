# expect: vehicles.usv1.controller.params.k_psii :: unknown parameter
name: broken
duration: 5
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10, params: {k_psii: 1.0}}
