# expect: reference :: unknown type
name: broken
duration: 5.0
vehicles:
  usv1:
    model: usv
    initial: {pos: [0, 0, null]}
    controller: {type: usv_los_pid, rate: 10}
reference: {type: spiral, speed: 1}
