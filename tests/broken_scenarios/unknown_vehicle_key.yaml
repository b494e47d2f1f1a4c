# expect: vehicles.usv1.speeed :: unknown key
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
    speeed: 3
